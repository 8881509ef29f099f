//! `--fit`: scale and place a scene, uniformly and keeping its shape, to fill the design's
//! viewing volume.
//!
//! The scene's world-frame bounding box is centred on the optical axis (x = y = 0) at the
//! middle of the depth range, and scaled about its centre by the largest factor for which the
//! whole box lies inside the viewing volume shrunk by [`FIT_MARGIN`]
//! ([`crate::scene::ViewingVolume::shrunk`]). Under a plane wave that volume is a box over the
//! SLM's area, so the binding axis fills it edge to edge. Under a converging wave it is the
//! frustum seen from the focus through the SLM; the box's near face is then the one that
//! touches the sides.
//! Keeping the centre at mid-depth (rather than pushing the box to the far plane, where the
//! frustum is widest) is deliberate: seen from the focus a flat scene subtends the same angle
//! at any depth, so moving it gains nothing, and mid-depth is where a user expects it.

use nalgebra::{Matrix4, Point3, Vector3};

use super::Scene;
use super::params::SceneParams;

/// The margin kept from every side of the viewing volume, as a fraction (see
/// [`crate::scene::ViewingVolume::shrunk`]).
pub const FIT_MARGIN: f64 = 0.02;

/// The scene scaled and placed to fill the viewing volume of `params` (see the module docs).
/// A scene without triangles comes back unchanged; one whose box is a single point is moved to
/// the volume's centre without scaling.
pub fn fit(scene: &Scene, params: &SceneParams) -> Scene {
    let Some(transform) = fit_transform(scene, params) else {
        return scene.clone();
    };
    let mut out = scene.clone();
    for mesh in &mut out.meshes {
        mesh.transform = transform * mesh.transform;
    }
    out
}

/// The world-frame similarity (uniform scale, then translation) that [`fit`] applies, or
/// `None` for a scene without triangles.
pub fn fit_transform(scene: &Scene, params: &SceneParams) -> Option<Matrix4<f64>> {
    let bounds = scene.bounds()?;
    let volume = params.viewing_volume().shrunk(FIT_MARGIN);
    let target = Point3::new(0.0, 0.0, -(volume.near_m + volume.far_m) / 2.0);
    let half = bounds.size() / 2.0;
    let corners: Vec<Vector3<f64>> = [-1.0, 1.0]
        .iter()
        .flat_map(|&sx| {
            [-1.0, 1.0].iter().flat_map(move |&sy| {
                [-1.0, 1.0]
                    .iter()
                    .map(move |&sz| Vector3::new(sx * half.x, sy * half.y, sz * half.z))
            })
        })
        .collect();
    let s = volume.largest_scale(&target, &corners);
    let s = if s.is_finite() { s } else { 1.0 };
    // p ↦ s·(p − c) + target
    let translation = target.coords - s * bounds.centre().coords;
    Some(Matrix4::new_translation(&translation) * Matrix4::new_scaling(s))
}
