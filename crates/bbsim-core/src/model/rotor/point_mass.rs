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

impl PointMass {
    /// A lumped mass (a point mass, a pedestal, a coupling's hub): up to 10⁷ kg (a generator
    /// stator's frame); above 10⁵ kg is unusual. 1e300 kg is a typing slip.
    pub const MASS: crate::plausible::Plausible = crate::plausible::Plausible {
        what: "a lumped mass",
        unit: ("kg", 1.0),
        min: 0.0,
        max: 1e7,
        typical: (0.0, 1e5),
    };
}
