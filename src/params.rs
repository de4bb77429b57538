//! Parameter validation errors and the small checks every parameter struct shares.

use std::fmt;

/// A rejected parameter: which one, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's name as the FMUs and the CLI spell it (e.g. `gamma_f`).
    pub name: String,
    pub message: String,
}

impl ParamError {
    pub fn new(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self { name: name.into(), message: message.into() }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid parameter `{}`: {}", self.name, self.message)
    }
}

impl std::error::Error for ParamError {}

/// `value` must be finite.
pub fn finite(name: &str, value: f64) -> Result<(), ParamError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ParamError::new(name, format!("must be finite (got {value})")))
    }
}

/// `value` must be finite and > 0.
pub fn positive(name: &str, value: f64) -> Result<(), ParamError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(name, format!("must be > 0 (got {value})")))
    }
}

/// `value` must be finite and ≥ 0.
pub fn non_negative(name: &str, value: f64) -> Result<(), ParamError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(name, format!("must be >= 0 (got {value})")))
    }
}
