//! Named stations on the rotor.

/// A named node of the rotor (e.g. `amb1`, `bb1`, `sensor1`) that components attach to.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Unique name.
    pub name: String,
    /// Node index.
    pub node: usize,
    /// Axial position of the node, m.
    pub z: f64,
    /// What sits there (free text such as "amb", "backup_bearing", "sensor"; default empty).
    pub kind: String,
}
