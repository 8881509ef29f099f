//! holodesign: design-space exploration for near-eye holographic displays, after Shi et al.,
//! "Near-eye Light Field Holographic Rendering with Spherical Waves" (SIGGRAPH Asia 2017).
//!
//! The core does no I/O: it takes values and returns values. The command line sits in the
//! binary and calls it.

pub mod catalogue;
pub mod cgh;
pub mod display;
pub mod export;
pub mod format;
pub mod lightfield;
pub mod metrics;
pub mod optimize;
pub mod plot;
pub mod propagation;
pub mod reconstruct;
pub mod scene;
pub mod studies;
pub mod sweep;
pub mod validate;
