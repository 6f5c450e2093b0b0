//! Study errors: each diagnostic names the file, line, column and dotted field path and says
//! what was expected.

use std::fmt;
use std::path::PathBuf;

use super::locate::{FieldPath, Position};

/// One problem in a study file.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// The study file.
    pub file: PathBuf,
    /// Where in the file (1-based), when known.
    pub position: Option<Position>,
    /// The dotted field path, e.g. `wing.stiffness_factor`.
    pub path: FieldPath,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(p) = self.position {
            write!(f, ":{}:{}", p.line, p.column)?;
        }
        write!(f, ": {}: {}", self.path, self.message)
    }
}

/// Errors of reading, validating and planning a study.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The study file is invalid; every problem found is listed.
    #[error("{}", render(diagnostics))]
    Invalid {
        /// The problems, in file order.
        diagnostics: Vec<Diagnostic>,
    },
    /// Reading the existing lake failed (plan --explain, resume).
    #[error(transparent)]
    Lake(#[from] crate::lake::LakeError),
}

fn render(diagnostics: &[Diagnostic]) -> String {
    let mut out = String::new();
    for (i, d) in diagnostics.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        out.push_str(&d.to_string());
    }
    out
}
