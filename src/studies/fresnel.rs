//! The Fresnel approximation against the exact distance over off-axis angle: where its error crosses the tolerance.
//!
//! Not built yet.
