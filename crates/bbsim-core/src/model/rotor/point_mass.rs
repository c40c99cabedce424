//! Point masses (translational inertia only).

/// A point mass at a node, possibly different in x and y (ROSS `PointMass`).
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    /// Node index.
    pub node: usize,
    /// Mass acting in x, kg.
    pub mass_x: f64,
    /// Mass acting in y, kg.
    pub mass_y: f64,
}
