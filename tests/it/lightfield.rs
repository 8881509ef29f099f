//! The light field renderer against the hogel layout of the display model: a tiny quad at a
//! known position appears in each elemental image at the pixel its hogel's eq. 14 matrix
//! projects it to, with its 3D position stored; only the hogels whose frustum holds it see it;
//! an empty scene renders empty. Designs are cropped SLMs (a quarter of a 1080p panel) with the
//! paper's 120-pixel hogels, so each hogel keeps the paper's geometry.

use holodesign::display::metrics::layout_wavelength;
use holodesign::display::{Design, DesignSpec, hogel_layout};
use holodesign::lightfield::{self, CameraLayout, HogelRect};
use holodesign::scene::{Colours, Mesh, Scene};
use nalgebra::{Matrix4, Point3, Vector4};

fn design(spherical: bool) -> Design {
    Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("480x360".into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some(if spherical { "spherical" } else { "plane" }.into()),
        hogels: Some("4x3".into()),
        depth_range_mm: Some(vec![10.0, 200.0]),
        ..DesignSpec::default()
    })
    .unwrap()
}

/// A square of side `size` facing the eye, centred at (x, y, −depth).
fn quad(x: f64, y: f64, depth: f64, size: f64) -> Mesh {
    let h = size / 2.0;
    Mesh {
        name: "quad".into(),
        vertices: vec![
            Point3::new(x - h, y - h, -depth),
            Point3::new(x + h, y - h, -depth),
            Point3::new(x + h, y + h, -depth),
            Point3::new(x - h, y + h, -depth),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
        colours: Colours::Uniform([1.0, 0.5, 0.25]),
        transform: Matrix4::identity(),
    }
}

fn check_point_projection(spherical: bool) {
    let d = design(spherical);
    let layout = hogel_layout(&d, layout_wavelength(&d));
    let (x, y, depth) = (0.3e-3, -0.2e-3, 25e-3);
    let views = lightfield::views(&d, CameraLayout::Offset, None).unwrap();
    // The quad covers a few pixels: its side is three pixel footprints at that depth.
    let footprint = layout.hogel_size_m.x * (depth + layout.camera_distance_m)
        / layout.camera_distance_m
        / layout.elemental_px.x as f64;
    let size = 3.0 * footprint;
    let scene = Scene {
        points: Vec::new(),
        name: "point".into(),
        meshes: vec![quad(x, y, depth, size)],
    };
    let lf = lightfield::render(&scene, views);
    let (w, h) = (lf.views.elemental_px.x, lf.views.elemental_px.y);
    let mut seen = 0;
    for (v, hogel) in layout.hogels().enumerate() {
        let rel = Point3::new(x, y, -depth) - hogel.camera;
        let clip = hogel.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0);
        let (nx, ny) = (clip.x / clip.w, clip.y / clip.w);
        let hits: Vec<usize> = (0..(w * h) as usize).filter(|&k| lf.hit(v, k)).collect();
        if nx.abs() > 1.05 || ny.abs() > 1.05 {
            assert!(
                hits.is_empty(),
                "hogel {:?} cannot see the point but drew {} px",
                hogel.index,
                hits.len()
            );
            continue;
        }
        if nx.abs() > 0.95 || ny.abs() > 0.95 {
            continue; // at the frustum's edge the quad may be cut
        }
        let i = ((nx + 1.0) / 2.0 * w as f64).floor() as usize;
        let j = ((1.0 - ny) / 2.0 * h as f64).floor() as usize;
        let k = j * w as usize + i;
        assert!(
            lf.hit(v, k),
            "hogel {:?}: pixel ({i}, {j}) predicted by eq. 14 is empty",
            hogel.index
        );
        let p = lf.position[v * (w * h) as usize + k];
        // The stored position is on the quad, within its half-diagonal of the centre.
        assert!((p.z + depth).abs() < 1e-12, "depth {}", -p.z);
        assert!(
            (p.x - x).hypot(p.y - y) <= size / std::f64::consts::SQRT_2,
            "{p:?}"
        );
        assert_eq!(lf.colour[v * (w * h) as usize + k], [1.0, 0.5, 0.25]);
        // And the quad covers about 3×3 pixels, no more than 4×4.
        assert!(
            (4..=16).contains(&hits.len()),
            "hogel {:?}: {} px",
            hogel.index,
            hits.len()
        );
        seen += 1;
    }
    assert!(seen >= 4, "the point was checked in only {seen} hogels");
}

#[test]
fn a_point_appears_where_each_hogels_projection_puts_it_plane_wave() {
    check_point_projection(false);
}

#[test]
fn a_point_appears_where_each_hogels_projection_puts_it_spherical_wave() {
    check_point_projection(true);
}

#[test]
fn an_empty_scene_renders_empty_images() {
    let d = design(true);
    for layout in [
        CameraLayout::Offset,
        CameraLayout::CenterCamera,
        CameraLayout::SingleHogel,
    ] {
        let lf = lightfield::render(
            &Scene::default(),
            lightfield::views(&d, layout, None).unwrap(),
        );
        assert!(!lf.is_empty());
        assert!(lf.depth.iter().all(|z| z.is_infinite()));
        assert!(lf.triangle.iter().all(|&t| t == u32::MAX));
    }
}

/// A tile of hogels renders exactly the same elemental images as the same hogels of the whole.
#[test]
fn a_tile_matches_the_same_hogels_of_the_whole() {
    let d = design(false);
    let scene = Scene {
        points: Vec::new(),
        name: "q".into(),
        meshes: vec![
            quad(0.5e-3, 0.1e-3, 20e-3, 2e-3),
            quad(-1e-3, 0.0, 60e-3, 3e-3),
        ],
    };
    let whole = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::Offset, None).unwrap(),
    );
    let rect = HogelRect {
        x0: 1,
        y0: 1,
        width: 2,
        height: 2,
    };
    let tile = lightfield::render(
        &scene,
        lightfield::views(&d, CameraLayout::Offset, Some(rect)).unwrap(),
    );
    let per = whole.view_px();
    for (t, &(i, j)) in tile.views.hogels.iter().enumerate() {
        let w = (j * 4 + i) as usize;
        assert_eq!(
            &tile.depth[t * per..(t + 1) * per],
            &whole.depth[w * per..(w + 1) * per]
        );
        assert_eq!(
            &tile.position[t * per..(t + 1) * per],
            &whole.position[w * per..(w + 1) * per]
        );
    }
    assert!(
        lightfield::views(
            &d,
            CameraLayout::Offset,
            Some(HogelRect {
                x0: 3,
                y0: 0,
                width: 2,
                height: 1
            })
        )
        .is_err()
    );
}

/// The comparison layouts have the geometry the paper gives them.
#[test]
fn comparison_layouts() {
    let d = design(false);
    let centre = lightfield::views(&d, CameraLayout::CenterCamera, None).unwrap();
    assert_eq!(centre.camera_distance_m, 0.0);
    assert!(centre.views.iter().all(|v| v.camera.z == 0.0));
    let single = lightfield::views(&d, CameraLayout::SingleHogel, None).unwrap();
    assert_eq!(single.views.len(), 1);
    // Eq. 10 with the whole SLM as the hogel, on its narrower side (2.88 mm tall), so that
    // the frustum holds every pixel's cone on both axes: d_cz = h_s / (2·tan(asin(λ/2Δp))).
    let t = (0.532f64 / 16.0).asin().tan();
    assert!((single.camera_distance_m - 2.88e-3 / (2.0 * t)).abs() < 1e-12);
    let pixels = lightfield::views(
        &d,
        CameraLayout::PixelHogels,
        Some(HogelRect {
            x0: 0,
            y0: 0,
            width: 8,
            height: 4,
        }),
    )
    .unwrap();
    assert_eq!((pixels.grid.x, pixels.grid.y), (480, 360));
    assert!((pixels.camera_distance_m - 8e-6 / (2.0 * t)).abs() < 1e-15);
}

fn cropped_plane_design() -> Design {
    Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some("480x360".into()),
        wavelength_nm: Some(vec![532.0]),
        hogels: Some("4x3".into()),
        depth_range_mm: Some(vec![5.0, 60.0]),
        ..DesignSpec::default()
    })
    .unwrap()
}

/// The spring of Fig. 11, 0.9·d_min to 2.1·d_min from the SLM: the fraction of its surface
/// that the layout's elemental images capture, nearer and farther than d_min. The surface is
/// sampled (a barycentric grid on every triangle, weighted by area); a sample is captured by a
/// view when it projects inside that view's frustum onto a pixel that holds the spring. The
/// tube's own near side may be what that pixel holds: self-occlusion is the same for every
/// layout and is not what eq. 10 is about; clipping is, and a clipped sample projects outside
/// every frustum or onto an empty pixel.
fn spring_coverage(layout: CameraLayout) -> (f64, f64) {
    let d = cropped_plane_design();
    let params = holodesign::scene::SceneParams::for_design(&d);
    let scene = holodesign::scene::builtin("spring", &params).unwrap();
    let triangles = scene.triangles();
    let lf = lightfield::render_triangles(&triangles, lightfield::views(&d, layout, None).unwrap());
    let (w, h) = (
        lf.views.elemental_px.x as usize,
        lf.views.elemental_px.y as usize,
    );
    let d_min = params.d_min_m;
    let (mut near, mut near_seen, mut far, mut far_seen) = (0.0, 0.0, 0.0, 0.0);
    const N: usize = 6;
    for t in &triangles {
        let [a, b, c] = t.positions;
        let weight = (b - a).cross(&(c - a)).norm() / 2.0;
        for u in 0..N {
            for v in 0..N - u {
                let (fu, fv) = (
                    (u as f64 + 1.0 / 3.0) / N as f64,
                    (v as f64 + 1.0 / 3.0) / N as f64,
                );
                let p = a + (b - a) * fu + (c - a) * fv;
                let seen = lf.views.views.iter().enumerate().any(|(k, view)| {
                    let rel = p - view.camera;
                    let clip = view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0);
                    let ndc = clip.xyz() / clip.w;
                    if clip.w <= 0.0
                        || ndc.x.abs() >= 1.0
                        || ndc.y.abs() >= 1.0
                        || ndc.z.abs() > 1.0
                    {
                        return false;
                    }
                    let i = ((ndc.x + 1.0) / 2.0 * w as f64) as usize;
                    let j = ((1.0 - ndc.y) / 2.0 * h as f64) as usize;
                    let px = k * w * h + j * w + i;
                    lf.depth[px].is_finite()
                });
                let (total, hit) = if -p.z < d_min {
                    (&mut near, &mut near_seen)
                } else {
                    (&mut far, &mut far_seen)
                };
                *total += weight;
                if seen {
                    *hit += weight;
                }
            }
        }
    }
    (near_seen / near, far_seen / far)
}

/// Fig. 11 and eq. 10: cameras on the SLM (Zhang et al. 2015) leave gaps between their frusta
/// nearer than d_min (at 0.9·d_min a tenth of each hogel's width), so they lose part of the
/// spring's nearest turn, while the offset cameras capture all of it; beyond d_min both
/// capture the whole spring.
#[test]
fn centre_cameras_clip_the_spring_nearer_than_d_min_and_offset_cameras_do_not() {
    let (offset_near, offset_far) = spring_coverage(CameraLayout::Offset);
    let (centre_near, centre_far) = spring_coverage(CameraLayout::CenterCamera);
    eprintln!(
        "surface seen nearer than d_min: offset {offset_near:.4}, centre {centre_near:.4}; \
         farther: offset {offset_far:.4}, centre {centre_far:.4}"
    );
    // Samples at the tube's silhouette can fall between pixel centres: 1 % is that margin.
    assert!(
        offset_near > 0.99,
        "offset cameras must capture the near turn ({offset_near})"
    );
    assert!(
        offset_far > 0.99 && centre_far > 0.99,
        "beyond d_min both capture everything"
    );
    assert!(
        centre_near < offset_near - 0.05,
        "centre cameras must lose geometry nearer than d_min"
    );
}

/// Eq. 10 directly: a small quad halfway between two hogel centres at half of d_min lies in
/// the gap between the centre cameras' frusta, so no centre camera sees it; offset cameras do.
#[test]
fn a_quad_in_the_gap_between_centre_camera_frusta_is_lost() {
    let d = cropped_plane_design();
    let d_min = hogel_layout(&d, layout_wavelength(&d)).camera_distance_m;
    // Hogel columns are 0.96 mm wide; the boundary between columns 1 and 2 is at x = 0.
    let scene = Scene {
        points: Vec::new(),
        name: "gap".into(),
        meshes: vec![quad(0.0, 0.0, 0.5 * d_min, 20e-6)],
    };
    let seen = |layout| {
        let lf = lightfield::render(&scene, lightfield::views(&d, layout, None).unwrap());
        lf.depth.iter().filter(|z| z.is_finite()).count()
    };
    assert_eq!(seen(CameraLayout::CenterCamera), 0);
    assert!(seen(CameraLayout::Offset) > 0);
}

/// Rendering into a light field's buffers again gives what a fresh render gives: after views
/// of another size (the buffers reallocated) and after another scene (every pixel redrawn,
/// none left from before).
#[test]
fn rendering_into_reused_buffers_matches_a_fresh_render() {
    let d = design(true);
    let views = lightfield::views(&d, CameraLayout::Offset, None).unwrap();
    let rect = HogelRect {
        x0: 1,
        y0: 1,
        width: 2,
        height: 1,
    };
    let small = lightfield::views(&d, CameraLayout::Offset, Some(rect)).unwrap();
    let scene = |meshes: Vec<Mesh>| Scene {
        points: Vec::new(),
        name: "q".into(),
        meshes,
    };
    let before = scene(vec![
        quad(0.5e-3, 0.1e-3, 20e-3, 2e-3),
        quad(-1e-3, 0.0, 60e-3, 3e-3),
    ]);
    let after = scene(vec![quad(-0.2e-3, 0.3e-3, 30e-3, 1e-3)]);
    let fresh = lightfield::render(&after, views.clone());
    let mut lf = lightfield::render(&before, small);
    for scenes in [vec![&after], vec![&before, &after]] {
        for s in scenes {
            lf.render_into(&s.triangles(), &s.points, views.clone());
        }
        assert_eq!(lf.views, fresh.views);
        assert_eq!(lf.depth, fresh.depth);
        assert_eq!(lf.colour, fresh.colour);
        assert_eq!(lf.position, fresh.position);
        assert_eq!(lf.triangle, fresh.triangle);
    }
}

/// The renderer (culled, windowed rows, buffers reused) gives bit for bit what the plain twin
/// of the rasterizer gives view by view, on the bunny fitted to the scene volume of a design
/// under a converging wave, where some hogels see all of it and some part.
#[test]
fn the_fast_renderer_matches_the_plain_twin_on_the_bunny() {
    use holodesign::lightfield::raster::{self, Target};
    use holodesign::scene::{self, SceneParams};
    let d = design(true);
    let params = SceneParams::for_design(&d);
    let bunny = scene::fit(&scene::builtin("bunny", &params).unwrap(), &params);
    let triangles = bunny.triangles();
    let views = lightfield::views(&d, CameraLayout::Offset, None).unwrap();
    let mut lf = lightfield::render_triangles(&[], views.clone());
    lf.render_into(&triangles, &[], views);
    let per = lf.view_px();
    assert!(lf.triangle.iter().any(|&t| t != u32::MAX));
    for (v, view) in lf.views.views.iter().enumerate() {
        let (mut depth, mut colour) = (vec![f64::INFINITY; per], vec![[0.0f32; 3]; per]);
        let (mut position, mut triangle) = (vec![Point3::origin(); per], vec![u32::MAX; per]);
        let mut target = Target {
            depth: &mut depth,
            colour: &mut colour,
            position: &mut position,
            triangle: &mut triangle,
        };
        raster::draw_unculled(&triangles, view, &mut target);
        let s = v * per..(v + 1) * per;
        let bits = |x: &[f64]| x.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&lf.depth[s.clone()]), bits(&depth), "view {v}: depth");
        assert_eq!(&lf.triangle[s.clone()], &triangle[..], "view {v}: triangle");
        let xyz = |p: &[Point3<f64>]| {
            p.iter()
                .flat_map(|p| bits(p.coords.as_slice()))
                .collect::<Vec<_>>()
        };
        assert_eq!(
            xyz(&lf.position[s.clone()]),
            xyz(&position),
            "view {v}: position"
        );
        let rgb = |c: &[[f32; 3]]| c.iter().flatten().map(|c| c.to_bits()).collect::<Vec<_>>();
        assert_eq!(rgb(&lf.colour[s]), rgb(&colour), "view {v}: colour");
    }
}
