//! The slow f64 kernels against each other and against eq. 19 evaluated directly: with a
//! one-point scene and no window limit, the light-field kernel (offset cameras), the reference
//! kernel (one camera per SLM pixel) and the direct sum agree to 1e-9; the cone test keeps
//! exactly the points inside the diffraction cone. Designs are small crops (64×48 pixels of
//! 8 um) with a coarse elemental sampling, so that the one-pixel-hogel light field stays small;
//! the geometry per pixel is the paper's.

use crate::util::{CONVERGING, Rng, check_twin, crop_design, peak_error};
use holodesign::cgh::{self, Emitter, KernelOptions, PhaseModel, SlmGrid};
use holodesign::display::{Design, Illumination};
use holodesign::lightfield::{self, CameraLayout, HogelRect};
use holodesign::scene::{PointSource, Scene};
use nalgebra::Point3;

/// The crop every test here runs on: 64×48 pixels in 4×3 hogels of 16×16.
fn design(illumination: Illumination) -> Design {
    crop_design("64x48", "4x3", illumination)
}

fn one_point(illumination: Illumination) {
    let d = design(illumination);
    let grid = SlmGrid::of(&d);
    let q = Point3::new(30e-6, -20e-6, -20e-3);
    let scene = Scene {
        name: "one point".into(),
        meshes: Vec::new(),
        points: vec![PointSource {
            position: q,
            colour: [0.7; 3],
        }],
    };
    let phases = PhaseModel::Random { seed: 7 };
    let all = KernelOptions {
        window: false,
        angle_test: false,
        ..KernelOptions::default()
    };
    let l = 532e-9;
    let offset = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::Offset, None).unwrap(),
    );
    let pixels = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::PixelHogels, None).unwrap(),
    );
    // The point source's id in the light field is the number of triangles (none) + 0.
    let emitter = Emitter {
        position: q,
        amplitude: 0.7f32 as f64,
        phase: phases.phase(0, &q),
    };
    let rect = HogelRect {
        x0: 0,
        y0: 0,
        width: 64,
        height: 48,
    };
    // Every pixel's view saw the point exactly once.
    assert_eq!(
        pixels.depth.iter().filter(|z| z.is_finite()).count(),
        64 * 48
    );
    // The light-field kernel (offset cameras) and the reference kernel (one camera per pixel)
    // against the direct sum.
    check_twin(
        |&layout| {
            let lf = match layout {
                CameraLayout::PixelHogels => &pixels,
                _ => &offset,
            };
            cgh::light_field(lf, &grid, l, phases, all).field
        },
        |_| cgh::direct(&[emitter], &grid, rect, l, false).field,
        [CameraLayout::Offset, CameraLayout::PixelHogels],
        1e-9,
    );
}

#[test]
fn one_point_light_field_reference_and_direct_agree_plane_wave() {
    one_point(Illumination::Plane);
}

#[test]
fn one_point_light_field_reference_and_direct_agree_spherical_wave() {
    one_point(CONVERGING);
}

/// The cone test keeps a point 0.1 % inside the maximum deflection angle and drops one 0.1 %
/// outside, for a pixel on the axis (central ray −z) and, under a converging wave, for an
/// off-axis pixel whose central ray points away from the focus.
#[test]
fn the_angle_test_keeps_exactly_the_points_inside_the_cone() {
    for illumination in [Illumination::Plane, CONVERGING] {
        let grid = SlmGrid::of(&design(illumination));
        let l = 532e-9;
        let theta = (l / (2.0 * grid.pitch_m)).asin();
        for (i, j) in [(32, 24), (3, 40)] {
            let p = grid.pixel_center(i, j);
            let axis = grid.central_ray(&p);
            // A direction at angle `a` from the axis, in the plane of the axis and x.
            let side = axis.cross(&nalgebra::Vector3::y()).normalize();
            let at = |a: f64| Emitter {
                position: p + (axis * a.cos() + side * a.sin()) * 20e-3,
                amplitude: 1.0,
                phase: 0.0,
            };
            let rect = HogelRect {
                x0: i,
                y0: j,
                width: 1,
                height: 1,
            };
            let inside = cgh::direct(&[at(theta * 0.999)], &grid, rect, l, true);
            let outside = cgh::direct(&[at(theta * 1.001)], &grid, rect, l, true);
            assert!(
                inside.field[0].norm() > 0.0,
                "pixel ({i}, {j}) dropped a point inside its cone"
            );
            assert_eq!(
                outside.field[0].norm(),
                0.0,
                "pixel ({i}, {j}) kept a point outside its cone"
            );
        }
    }
}

/// With the cone test and the sliding window on, a tile of hogels gives exactly (bit for bit)
/// the same field as the same pixels of the whole SLM.
#[test]
fn a_tile_equals_the_same_region_of_the_whole() {
    let d = design(CONVERGING);
    let grid = SlmGrid::of(&d);
    let points = (0..40)
        .map(|k| {
            let t = k as f64 / 40.0;
            PointSource {
                position: Point3::new((t - 0.5) * 0.4e-3, (0.5 - t) * 0.3e-3, -(10e-3 + 60e-3 * t)),
                colour: [1.0; 3],
            }
        })
        .collect();
    let scene = Scene {
        name: "cloud".into(),
        meshes: Vec::new(),
        points,
    };
    let options = KernelOptions::default();
    let phases = PhaseModel::Random { seed: 3 };
    let whole = cgh::light_field(
        &lightfield::render(
            &scene,
            lightfield::views(&d, CameraLayout::Offset, None).unwrap(),
        ),
        &grid,
        532e-9,
        phases,
        options,
    );
    let rect = HogelRect {
        x0: 1,
        y0: 1,
        width: 2,
        height: 1,
    };
    let tile = cgh::light_field(
        &lightfield::render(
            &scene,
            lightfield::views(&d, CameraLayout::Offset, Some(rect)).unwrap(),
        ),
        &grid,
        532e-9,
        phases,
        options,
    );
    assert_eq!(
        (tile.x0, tile.y0, tile.width, tile.height),
        (16, 16, 32, 16)
    );
    for j in 0..tile.height {
        for i in 0..tile.width {
            let a = tile.field[(j * tile.width + i) as usize];
            let b = whole.field[((j + tile.y0) * whole.width + i + tile.x0) as usize];
            assert_eq!(a, b, "pixel ({}, {})", i + tile.x0, j + tile.y0);
        }
    }
    assert!(whole.field.iter().any(|z| z.norm() > 0.0));
}

/// A cloud of points filling the diffraction cone of a 16×16 tile at one depth, as the NumPy
/// peer builds it (`shared/peers/numpy_pointsum.py`): depth `z`, seeded amplitudes and phases.
fn cone_cloud(grid: &SlmGrid, z: f64, n: usize) -> Vec<Emitter> {
    let t = (532e-9 / (2.0 * grid.pitch_m)).asin().tan();
    let mut rng = Rng(12345);
    (0..n * n)
        .map(|k| {
            let (u, v) = (
                ((k % n) as f64 + 0.5) / n as f64 * 2.0 - 1.0,
                ((k / n) as f64 + 0.5) / n as f64 * 2.0 - 1.0,
            );
            Emitter {
                position: Point3::new(u * t * z * 0.7, v * t * z * 0.7, -z),
                amplitude: 0.2 + 0.8 * rng.next(),
                phase: std::f64::consts::TAU * rng.next(),
            }
        })
        .collect()
}

/// NOTES.md, "f32 phase": the f32 kernel, which takes each point's distance to the tile centre
/// in f64 turns and adds the small per-pixel difference in f32, stays within 5e-6 (relative to
/// the field's peak; about 1e-6 measured) of f64 at 10 mm and at 500 mm; the naive f32 phase
/// 2π·r/λ loses the field at 500 mm (an error of order one; 5e-3 already at 10 mm).
#[test]
fn f32_with_reduced_phase_holds_and_naive_f32_fails() {
    let grid = SlmGrid::of(&design(Illumination::Plane));
    let rect = HogelRect {
        x0: 24,
        y0: 16,
        width: 16,
        height: 16,
    };
    let field = |z: f64, precision| {
        let cloud = cone_cloud(&grid, z, 12);
        cgh::direct_with(&cloud, &grid, rect, 532e-9, cgh::Distance::Exact, precision).field
    };
    let good = check_twin(
        |&z| field(z, cgh::Precision::F32),
        |&z| field(z, cgh::Precision::F64),
        [10e-3, 500e-3],
        5e-6,
    );
    eprintln!("reduced-phase f32: {good:.2e}");
    for (z, naive_fails) in [(10e-3, false), (500e-3, true)] {
        let bad = peak_error(
            &field(z, cgh::Precision::F32Naive),
            &field(z, cgh::Precision::F64),
        );
        eprintln!("z = {} mm: naive f32 {bad:.2e}", z * 1e3);
        if naive_fails {
            assert!(bad > 0.1, "naive f32 should lose the field at {z} m: {bad}");
        }
    }
}

/// The Fresnel (paraxial) distance agrees with the exact one near the axis and fails off axis:
/// its phase error ρ⁴/(8z³)·2π/λ grows as the fourth power of the lateral distance ρ.
#[test]
fn the_fresnel_distance_fails_off_axis() {
    let grid = SlmGrid::of(&design(Illumination::Plane));
    let rect = HogelRect {
        x0: 32,
        y0: 24,
        width: 1,
        height: 1,
    };
    let p = grid.pixel_center(32, 24);
    let z: f64 = 20e-3;
    let error = |rho: f64| {
        let e = [Emitter {
            position: Point3::new(p.x + rho, p.y, -z),
            amplitude: 1.0,
            phase: 0.0,
        }];
        let exact = cgh::direct_with(
            &e,
            &grid,
            rect,
            532e-9,
            cgh::Distance::Exact,
            cgh::Precision::F64,
        );
        let fresnel = cgh::direct_with(
            &e,
            &grid,
            rect,
            532e-9,
            cgh::Distance::Fresnel,
            cgh::Precision::F64,
        );
        (fresnel.field[0] / exact.field[0]).arg().abs()
    };
    for rho in [0.1e-3f64, 0.5e-3, 2e-3] {
        let predicted = rho.powi(4) / (8.0 * z.powi(3)) * std::f64::consts::TAU / 532e-9;
        assert!(
            (error(rho) - predicted).abs() < 0.05 * predicted + 1e-9,
            "rho {rho}: {} vs {predicted}",
            error(rho)
        );
    }
    assert!(
        error(0.1e-3) < 0.01,
        "paraxial: well inside a hundredth of a radian"
    );
    assert!(error(2e-3) > 1.0, "off axis: more than a radian");
}

/// The light-field kernel in f32 (phase from the difference to each hogel's centre pixel)
/// against itself in f64, on a point cloud through windows and the cone test: within 5e-6 of
/// the field's peak, as the direct sum above.
#[test]
fn the_light_field_kernel_in_f32_matches_f64() {
    let d = design(CONVERGING);
    let grid = SlmGrid::of(&d);
    let points = (0..60)
        .map(|k| {
            let t = k as f64 / 60.0;
            PointSource {
                position: Point3::new(
                    (t - 0.5) * 0.5e-3,
                    (t * 7.0).sin() * 0.2e-3,
                    -(8e-3 + 80e-3 * t),
                ),
                colour: [0.9; 3],
            }
        })
        .collect();
    let scene = Scene {
        name: "cloud".into(),
        meshes: Vec::new(),
        points,
    };
    let lf = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::Offset, None).unwrap(),
    );
    let phases = PhaseModel::Random { seed: 11 };
    let kernel = |precision| {
        let options = KernelOptions {
            precision,
            ..KernelOptions::default()
        };
        cgh::light_field(&lf, &grid, 532e-9, phases, options).field
    };
    check_twin(
        |_| kernel(cgh::Precision::F32),
        |_| kernel(cgh::Precision::F64),
        ["light field, offset cameras, window and cone test"],
        5e-6,
    );
}

/// The fast kernel (f32, SoA, the CPU's widest SIMD, and every narrower one) against the slow
/// scalar kernel in f64, through the shared checker (`util::check_twin`), on seeded random
/// point clouds, plane and spherical, with the window and the cone test on and off. The
/// stated error is 2e-5 of the field's peak at every pixel: f32's reduced phase and the
/// series (the kernel's budget is 3e-6 turns, about 2e-5 rad, at the worst pair), the
/// polynomial sin/cos (7e-7 per term), summed over up to a few thousand terms with random
/// phases. The cone test must decide as f64 does: the fast kernel settles pairs within f32's
/// rounding of a cone boundary in f64, so no pixel may differ by a whole term.
#[test]
fn the_fast_kernel_matches_the_slow_one_on_seeded_scenes() {
    use holodesign::cgh::fast::{self, Simd};
    let simds: Vec<Simd> = [Simd::Baseline, Simd::Avx2, Simd::Avx512]
        .into_iter()
        .filter(|&s| {
            s == Simd::Baseline
                || s == fast::simd()
                || (s == Simd::Avx2 && fast::simd() == Simd::Avx512)
        })
        .collect();
    let mut worst = 0.0f64;
    for (seed, illumination) in [
        (1u64, Illumination::Plane),
        (2, CONVERGING),
        (3, CONVERGING),
    ] {
        let d = design(illumination);
        let grid = SlmGrid::of(&d);
        let mut rng = Rng(seed);
        let points = (0..300)
            .map(|_| PointSource {
                position: Point3::new(
                    (rng.next() - 0.5) * 1.5e-3,
                    (rng.next() - 0.5) * 1.2e-3,
                    -(6e-3 + 90e-3 * rng.next()),
                ),
                colour: [rng.next() as f32; 3],
            })
            .collect();
        let scene = Scene {
            name: "cloud".into(),
            meshes: Vec::new(),
            points,
        };
        // The centre camera without the window sums whole elemental images through the cone
        // test: the exact (not the series) form, at the hogel-centre pixel too.
        for (layout, window, angle_test) in [
            (CameraLayout::Offset, false, false),
            (CameraLayout::Offset, true, false),
            (CameraLayout::Offset, true, true),
            (CameraLayout::CenterCamera, false, true),
        ] {
            let whole = lightfield::render(&scene, lightfield::views(&d, layout, None).unwrap());
            // Also every third column and second row of each elemental image alone, as a
            // validation's sparse classes run the kernel: the packed points must skip the gaps.
            let mut thinned = whole.clone();
            let ex = whole.views.elemental_px.x as usize;
            for s in 0..thinned.len() {
                let k = s % whole.view_px();
                if k % ex % 3 != 1 || !(k / ex).is_multiple_of(2) {
                    thinned.depth[s] = f64::INFINITY;
                }
            }
            for (lf, thin) in [(whole, false), (thinned, true)] {
                let phases = PhaseModel::Random { seed };
                let options = KernelOptions {
                    window,
                    angle_test,
                    ..KernelOptions::default()
                };
                // The slow kernel once per light field, against every instruction set.
                let slow = cgh::light_field(&lf, &grid, 532e-9, phases, options).field;
                let what = format!(
                    "seed {seed}, {layout:?}, window {window}, angle test {angle_test}, thinned {thin}"
                );
                let cases = simds.iter().map(|&simd| (what.as_str(), simd));
                worst = worst.max(check_twin(
                    |&(_, simd)| {
                        fast::light_field_fast(&lf, &grid, 532e-9, phases, options, simd).field
                    },
                    |_| slow.clone(),
                    cases,
                    2e-5,
                ));
            }
        }
    }
    // The fast kernel rounds as f32 does: were it the slow one, this would be zero.
    eprintln!("worst {worst:.2e} of the peak");
    assert!(worst > 0.0, "the fast kernel is the slow one");
}
