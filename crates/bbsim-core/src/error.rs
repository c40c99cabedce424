//! Errors of model loading and of the analyses.

use std::fmt;

/// One problem in a model file: where it is, what was found and what was expected.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    /// Key path, e.g. `shaft[3].outer_diameter` (`""` for the whole file).
    pub path: String,
    /// The offending value as written, if there is one.
    pub value: Option<String>,
    /// What was expected, or what is wrong.
    pub expected: String,
    /// 1-based line and column in the file, when known.
    pub line: Option<(usize, usize)>,
}

impl ModelError {
    /// The message without the location: `path = value: expected`.
    pub fn body(&self) -> String {
        let mut s = self.path.clone();
        match &self.value {
            Some(v) => s += &format!(" = {v}: "),
            None if !self.path.is_empty() => s += ": ",
            None => {}
        }
        s + &self.expected
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((l, c)) = self.line {
            write!(f, "line {l}, column {c}: ")?;
        }
        write!(f, "{}", self.body())
    }
}

/// All the problems found in one model file (loading reports every problem, not just the first).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelErrors {
    /// The file the errors are in, if the model came from a file.
    pub file: Option<String>,
    pub errors: Vec<ModelError>,
}

impl fmt::Display for ModelErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.errors.len();
        match &self.file {
            Some(file) => writeln!(f, "{file}: {n} error{} in the model", if n == 1 { "" } else { "s" })?,
            None => writeln!(f, "{n} error{} in the model", if n == 1 { "" } else { "s" })?,
        }
        for e in &self.errors {
            match (&self.file, e.line) {
                (Some(file), Some((l, c))) => writeln!(f, "  {file}:{l}:{c}: {}", e.body())?,
                (Some(file), None) => writeln!(f, "  {file}: {}", e.body())?,
                (None, _) => writeln!(f, "  {e}")?,
            }
        }
        Ok(())
    }
}

impl std::error::Error for ModelErrors {}

/// Failure of a numerical analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The mass matrix is not positive definite (a massless DOF).
    #[error("the mass matrix is not positive definite at DOF {dof} (node {node}): every node needs mass and inertia")]
    SingularMass { dof: usize, node: usize },
    /// An eigenvalue solver did not converge.
    #[error("the eigenvalue solver did not converge ({what})")]
    EigenNoConvergence { what: &'static str },
    /// A setting is out of range.
    #[error("{0}")]
    Invalid(String),
    /// The rotor's dense matrices need more memory than can be allocated
    /// ([`SetupCost::reserve`](crate::model::rotor::SetupCost::reserve)).
    #[error(
        "the rotor's {elements} shaft elements ({dof} degrees of freedom) need about {:.1} GB at once for their \
         dense matrices (∝ DOF²), more than can be allocated here; use fewer [[shaft]] `elements`",
        bytes / 1e9
    )]
    TooLarge { dof: usize, elements: usize, bytes: f64 },
}
