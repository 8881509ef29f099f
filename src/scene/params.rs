//! What the scenes need from a design: the depth range, the (effective) SLM's size, the eq. 10
//! clipping depth d_min, and the focus of a converging wave; and the viewing volume they span.
//!
//! The viewing volume is the part of the world the display can show: depths [d1, d2] from the
//! SLM, and laterally the SLM's field. Under a plane wave the field is the SLM's area at every
//! depth (a box). Under a converging wave the eye sits at the focus, d_F in front of the SLM,
//! and sees the scene through the SLM: the field at depth d is the frustum from the focus
//! through the SLM's edges, w_s·(1 + d/d_F) wide.

use nalgebra::{Point3, Vector2};

use crate::display::metrics::{hogel_layout, layout_wavelength};
use crate::display::{Design, optics};

/// What the built-in scenes and [`crate::scene::fit`] take from a design. SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneParams {
    /// d1: near end of the scene's depth range, metres from the (virtual) SLM.
    pub depth_near_m: f64,
    /// d2: far end of the depth range, metres from the SLM.
    pub depth_far_m: f64,
    /// Width w_s of the effective SLM, metres.
    pub slm_width_m: f64,
    /// Height of the effective SLM, metres.
    pub slm_height_m: f64,
    /// Eq. 10: d_min = w_h / (2·tan(asin(λ/2Δp))), the depth nearer than which a centre
    /// camera clips geometry, for the hogel width at the longest wavelength, metres.
    pub d_min_m: f64,
    /// d_F of the converging wave lighting the effective SLM (the eye is at the focus); `None`
    /// for a plane wave.
    pub focal_length_m: Option<f64>,
}

impl SceneParams {
    /// The parameters of a design: its depth range, its effective SLM (the virtual SLM behind
    /// an eyepiece), and eq. 10 for the hogel width of the layout at the longest wavelength.
    pub fn for_design(design: &Design) -> SceneParams {
        let eff = design.effective_slm();
        let wavelength_m = layout_wavelength(design);
        let layout = hogel_layout(design, wavelength_m);
        SceneParams {
            depth_near_m: design.depth_near_m,
            depth_far_m: design.depth_far_m,
            slm_width_m: eff.width_m(),
            slm_height_m: eff.height_m(),
            d_min_m: optics::cone_crossing_distance(
                layout.hogel_size_m.x,
                wavelength_m,
                eff.pitch_m,
            ),
            focal_length_m: eff.focal_length_m,
        }
    }

    /// The viewing volume: the depth range and the SLM's field (see the module docs).
    pub fn viewing_volume(&self) -> ViewingVolume {
        ViewingVolume {
            near_m: self.depth_near_m,
            far_m: self.depth_far_m,
            half_width_m: self.slm_width_m / 2.0,
            half_height_m: self.slm_height_m / 2.0,
            focal_length_m: self.focal_length_m,
        }
    }

    /// Half-width and half-height of the SLM's field at a depth (see [`ViewingVolume`]).
    pub fn field_half_extent_m(&self, depth_m: f64) -> Vector2<f64> {
        self.viewing_volume().half_extent_at(depth_m)
    }
}

/// A region of the world frame: depths [near, far] from the SLM, laterally
/// |x| ≤ half_width·(1 + d/d_F), |y| ≤ half_height·(1 + d/d_F), centred on the optical axis
/// (d_F = ∞ for a plane wave: a box).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewingVolume {
    /// Nearest depth from the SLM, metres.
    pub near_m: f64,
    /// Farthest depth, metres.
    pub far_m: f64,
    /// Half the field's width at the SLM (depth 0), metres.
    pub half_width_m: f64,
    /// Half the field's height at the SLM, metres.
    pub half_height_m: f64,
    /// The frustum's apex, d_F in front of the SLM; `None`: the field does not widen.
    pub focal_length_m: Option<f64>,
}

impl ViewingVolume {
    /// 1/d_F, 0 for a plane wave: how fast the field widens with depth, relative to its
    /// size at the SLM.
    pub fn widening_per_m(&self) -> f64 {
        self.focal_length_m.map_or(0.0, |f| 1.0 / f)
    }

    /// Half-width and half-height of the field at a depth from the SLM.
    pub fn half_extent_at(&self, depth_m: f64) -> Vector2<f64> {
        let grow = 1.0 + depth_m * self.widening_per_m();
        Vector2::new(self.half_width_m * grow, self.half_height_m * grow)
    }

    /// This volume shrunk by `fraction` on every side: depths [near·(1 + f), far·(1 − f)]
    /// (a relative margin, so a near plane of 10 mm moves by 0.2 mm, not by a share of the
    /// whole range) and the field's half-extents times (1 − f). The margin is dropped along
    /// depth when it would empty the range.
    pub fn shrunk(&self, fraction: f64) -> ViewingVolume {
        let (near, far) = (
            self.near_m * (1.0 + fraction),
            self.far_m * (1.0 - fraction),
        );
        let (near_m, far_m) = if near < far {
            (near, far)
        } else {
            (self.near_m, self.far_m)
        };
        ViewingVolume {
            near_m,
            far_m,
            half_width_m: self.half_width_m * (1.0 - fraction),
            half_height_m: self.half_height_m * (1.0 - fraction),
            focal_length_m: self.focal_length_m,
        }
    }

    /// Whether a world point lies inside, allowing `tolerance` relative to the volume's size
    /// (its far depth) for rounding.
    pub fn contains(&self, p: &Point3<f64>, tolerance: f64) -> bool {
        let tol = tolerance * self.far_m;
        let depth = -p.z;
        let half = self.half_extent_at(depth);
        depth >= self.near_m - tol
            && depth <= self.far_m + tol
            && p.x.abs() <= half.x + tol
            && p.y.abs() <= half.y + tol
    }

    /// The largest s ≥ 0 for which every point `centre + s·offset` lies inside, or infinity if
    /// no offset limits it (all zero). `centre` must lie inside. Every constraint is linear in
    /// s (the frustum's sides are planes), so this is a minimum of ratios.
    pub fn largest_scale(&self, centre: &Point3<f64>, offsets: &[nalgebra::Vector3<f64>]) -> f64 {
        let k = self.widening_per_m();
        let depth = -centre.z;
        let mut s = f64::INFINITY;
        // s·a ≤ b with b ≥ 0: a positive a bounds s.
        let mut bound = |a: f64, b: f64| {
            if a > 0.0 {
                s = s.min(b.max(0.0) / a);
            }
        };
        for o in offsets {
            let od = -o.z; // depth offset
            bound(od, self.far_m - depth);
            bound(-od, depth - self.near_m);
            // |x0 + s·ox| ≤ hw·(1 + k·(d0 + s·od)), for both signs of x.
            for (c, oc, h) in [
                (centre.x, o.x, self.half_width_m),
                (centre.y, o.y, self.half_height_m),
            ] {
                for sign in [1.0, -1.0] {
                    bound(sign * oc - h * k * od, h * (1.0 + k * depth) - sign * c);
                }
            }
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use proptest::prelude::*;

    /// The slow twin of [`ViewingVolume::largest_scale`]: bisection on `contains`.
    fn largest_scale_by_bisection(v: &ViewingVolume, c: &Point3<f64>, o: &[Vector3<f64>]) -> f64 {
        let inside = |s: f64| o.iter().all(|o| v.contains(&(c + s * o), 0.0));
        let (mut lo, mut hi) = (0.0, 1.0);
        while inside(hi) {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if inside(mid) { lo = mid } else { hi = mid }
        }
        lo
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        #[test]
        fn largest_scale_matches_bisection(
            near in 0.01f64..0.5, ratio in 1.1f64..20.0,
            half_width in 0.001f64..0.05, half_height in 0.001f64..0.05,
            focus in prop_oneof![Just(None), (0.02f64..2.0).prop_map(Some)],
            at in (-0.5f64..0.5, -0.5f64..0.5, 0.05f64..0.95),
            offsets in prop::collection::vec((-0.01f64..0.01, -0.01f64..0.01, -0.1f64..0.1), 1..6),
        ) {
            let v = ViewingVolume {
                near_m: near, far_m: near * ratio, half_width_m: half_width,
                half_height_m: half_height, focal_length_m: focus,
            };
            let depth = near + at.2 * (v.far_m - near);
            let half = v.half_extent_at(depth);
            let centre = Point3::new(at.0 * half.x, at.1 * half.y, -depth);
            let offsets: Vec<Vector3<f64>> =
                offsets.iter().map(|&(x, y, z)| Vector3::new(x, y, z)).collect();
            let fast = v.largest_scale(&centre, &offsets);
            let slow = largest_scale_by_bisection(&v, &centre, &offsets);
            prop_assert!((fast - slow).abs() <= 1e-9 * slow.max(1e-12), "{fast} vs {slow}");
        }
    }

    #[test]
    fn the_frustum_widens_from_the_slm_as_seen_from_the_focus() {
        let v = ViewingVolume {
            near_m: 0.01,
            far_m: 1.0,
            half_width_m: 0.01,
            half_height_m: 0.005,
            focal_length_m: Some(0.1),
        };
        // At d = d_F the field is twice the SLM (similar triangles from the focus).
        assert_eq!(v.half_extent_at(0.1), Vector2::new(0.02, 0.01));
        let plane = ViewingVolume {
            focal_length_m: None,
            ..v
        };
        assert_eq!(plane.half_extent_at(0.7), Vector2::new(0.01, 0.005));
        let s = v.shrunk(0.02);
        assert!((s.near_m - 0.0102).abs() < 1e-15 && (s.far_m - 0.98).abs() < 1e-15);
    }
}
