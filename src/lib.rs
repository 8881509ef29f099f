//! holodesign: design-space exploration for near-eye holographic displays, after Shi et al.,
//! "Near-eye Light Field Holographic Rendering with Spherical Waves" (SIGGRAPH Asia 2017).
//!
//! The core does no I/O: it takes values and returns values. The command line sits in the
//! binary and calls it. The modules, in the order data flows through them:

/// The analytic model: a design's parameters, validation, metrics, bounds and hogel layout.
pub mod display;

/// Meshes: the built-in scenes, OBJ loading, fitting to the viewing volume.
pub mod scene;

/// The holographic light field: per-hogel cameras and the z-buffered rasterizer.
pub mod lightfield;

/// Holograms: the one form of a method, the kernels and their slow twins, the reference,
/// encodings, `.npy`.
pub mod cgh;

/// Inputs by name: a design, a scene, the initial phases, as the command line and Python name them.
pub mod inputs;

/// The one path from (design, scene, method, pixels) to holograms.
pub mod pipeline;

/// Propagation of complex fields: angular spectrum, Fresnel, lens and pupil.
pub mod propagation;

/// What the eye sees: pupil, focus, focal stacks.
pub mod reconstruct;

/// Image error: PSNR, SSIM, point-spread width.
pub mod metrics;

/// Validation: sites, the reference, each method through the pipeline, compared.
pub mod validate;

/// The paper's studies and the failure studies, one shape each.
pub mod studies;

/// Search over designs with argmin: objectives, constraints, the Pareto front.
pub mod optimize;

/// SLM catalogues.
pub mod catalogue;

/// Sweep specs, parallel and resumable runs, CSV, shards.
pub mod sweep;

/// Charts.
pub mod plot;

/// The validated renderer configuration.
pub mod export;

/// Numbers as text: significant digits, dB, the one formatter every table and chart uses.
pub mod format;
