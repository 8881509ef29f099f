//! Golden images: the colour and depth mosaics of two built-in scenes on a small design (a
//! quarter of a 1080p, 8 um panel with the paper's 120-pixel hogels; a converging wave for one,
//! a plane wave for the other), compared with the committed images in `tests/golden/` within
//! a tolerance: at most 0.5 % of pixels may differ by more than 8 levels (an edge pixel
//! flipping between two triangles), and the mean difference must stay below 0.5 levels. A
//! mismatch writes the actual image beside the expected one (`NAME.actual.png`) for
//! inspection. `HOLODESIGN_BLESS=1 cargo test --test it golden::` rewrites the expected images
//! after an intended change; look at them before committing.

use std::path::PathBuf;

use holodesign::display::{Design, DesignSpec};
use holodesign::lightfield::{self, CameraLayout, mosaic};
use holodesign::scene::{self, SceneParams};
use image::DynamicImage;

fn design(illumination: &str) -> Design {
    Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("480x360".into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some(illumination.into()),
        hogels: Some("4x3".into()),
        depth_range_mm: Some(vec![10.0, 300.0]),
        ..DesignSpec::default()
    })
    .unwrap()
}

fn compare(name: &str, actual: DynamicImage) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let expected_path = dir.join(format!("{name}.png"));
    let actual_path = dir.join(format!("{name}.actual.png"));
    if std::env::var_os("HOLODESIGN_BLESS").is_some() {
        actual.save(&expected_path).unwrap();
        return;
    }
    let expected = image::open(&expected_path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run with HOLODESIGN_BLESS=1 to create it)",
            expected_path.display()
        )
    });
    let (a, e) = (actual.to_rgb8(), expected.to_rgb8());
    let verdict = if a.dimensions() != e.dimensions() {
        Err(format!(
            "size {:?}, expected {:?}",
            a.dimensions(),
            e.dimensions()
        ))
    } else {
        let diffs: Vec<u8> = a
            .pixels()
            .zip(e.pixels())
            .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap())
            .collect();
        let off = diffs.iter().filter(|&&d| d > 8).count() as f64 / diffs.len() as f64;
        let mean = diffs.iter().map(|&d| d as f64).sum::<f64>() / diffs.len() as f64;
        if off > 0.005 || mean > 0.5 {
            Err(format!(
                "{:.3} % of pixels differ by more than 8 levels, mean difference {mean:.3}",
                100.0 * off
            ))
        } else {
            Ok(())
        }
    };
    match verdict {
        Ok(()) => {
            let _ = std::fs::remove_file(&actual_path);
        }
        Err(why) => {
            actual.save(&actual_path).unwrap();
            panic!(
                "{name}: {why}; the actual image is {}",
                actual_path.display()
            );
        }
    }
}

fn golden(scene_name: &str, illumination: &str) {
    let d = design(illumination);
    let s = scene::builtin(scene_name, &SceneParams::for_design(&d)).unwrap();
    let lf = lightfield::render(
        &s,
        lightfield::views(&d, CameraLayout::Offset, None).unwrap(),
    );
    compare(
        &format!("{scene_name}_{illumination}_colour"),
        mosaic::colour(&lf).into(),
    );
    compare(
        &format!("{scene_name}_{illumination}_depth"),
        mosaic::depth(&lf, d.depth_near_m, d.depth_far_m).into(),
    );
}

#[test]
fn occluders_under_a_converging_wave() {
    golden("occluders", "spherical");
}

#[test]
fn bunny_under_a_plane_wave() {
    golden("bunny", "plane");
}
