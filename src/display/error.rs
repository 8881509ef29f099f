//! Errors of the display model: bad input, named by the field it came from.

/// A design input that cannot be evaluated: the field (as named in design files; the flag is
/// the same with dashes) and the reason, phrased so the user knows what to change.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct InputError {
    /// The design-file key, e.g. `pitch_um`.
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

impl InputError {
    /// An error for `field`.
    pub fn new(field: &'static str, reason: impl Into<String>) -> Self {
        InputError {
            field,
            reason: reason.into(),
        }
    }
}
