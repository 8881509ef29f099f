//! Benchmark workloads shared by `holodesign bench` and the criterion benches.

use nalgebra::Point3;

use super::SlmGrid;
use crate::display::{Design, DesignSpec, evaluate};
use crate::lightfield::{self, CameraLayout, LightField};

/// The peer's workload (`shared/peers/numpy_pointsum.py`): 16×16-pixel tiles at 8.5 um and
/// 515 nm, each pixel summing a 160×160 window of points that fill its diffraction cone, depths
/// uniform in 5–25 mm, with the angle test; pairs counted whether the test keeps them or not.
pub fn peer(seed: u64) -> Result<(LightField, SlmGrid), String> {
    let spec = DesignSpec {
        pitch_um: Some(8.5),
        resolution: Some("16x16".into()),
        wavelength_nm: Some(vec![515.0]),
        hogels: Some("1x1".into()),
        depth_range_mm: Some(vec![5.0, 25.0]),
        ..DesignSpec::default()
    };
    let cone = evaluate(&Design::from_spec(&spec).map_err(|e| e.to_string())?).hogel_cone_deg;
    let design = Design::from_spec(&DesignSpec {
        angular_sampling_ppd: Some(160.0 / cone * (1.0 - 1e-9)),
        ..spec
    })
    .map_err(|e| e.to_string())?;
    let views =
        lightfield::views(&design, CameraLayout::Offset, None).map_err(|e| e.to_string())?;
    if views.elemental_px.x != 160 {
        return Err("the peer workload needs 160x160 windows".into());
    }
    let mut lf = lightfield::render_triangles(&[], views);
    let s: f64 = 515e-9 / (2.0 * 8.5e-6);
    let tan_t = s / (1.0 - s * s).sqrt();
    let mut state = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..160 * 160 {
        let (u, v) = (
            (2.0 * ((k % 160) as f64 + 0.5) / 160.0 - 1.0) * tan_t,
            (1.0 - 2.0 * ((k / 160) as f64 + 0.5) / 160.0) * tan_t,
        );
        let z = 5e-3 + 20e-3 * uniform();
        lf.depth[k] = 0.0;
        lf.position[k] = Point3::new(u * z, v * z, -z);
        lf.colour[k] = [(0.2 + 0.8 * uniform()) as f32; 3];
        lf.triangle[k] = k as u32;
    }
    Ok((lf, SlmGrid::of(&design)))
}
