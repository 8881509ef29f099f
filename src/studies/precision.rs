//! f32 against f64 over distance: the naive single-precision phase against the one computed from a small difference.
//!
//! Not built yet.
