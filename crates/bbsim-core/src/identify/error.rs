//! Why an identification cannot give an estimate.

/// Why an identification cannot give an estimate: what is wrong with the data, with numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// Fewer usable samples than the fit needs.
    #[error("{what}: {got} usable points, at least {needed} needed")]
    TooFewPoints { what: String, needed: usize, got: usize },
    /// The samples do not determine the fit (collinear points, a constant signal, a singular
    /// normal matrix).
    #[error("{what}: the data do not determine the fit ({why})")]
    Degenerate { what: String, why: String },
    /// No part of the record satisfies the fit's condition (a steady deceleration, a slow
    /// roll, a levitated orbit).
    #[error("{what}: {why}")]
    NoValidWindow { what: String, why: String },
    /// An argument is out of its range.
    #[error("{what} = {value}: expected {expected}")]
    Invalid { what: String, value: String, expected: String },
}
