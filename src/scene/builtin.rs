//! The built-in scenes, each sized from a design's [`SceneParams`] and placed in the world
//! frame (SLM at z = 0, scene at z < 0) inside the design's viewing volume:
//!
//! - `points`: five small white squares spread over the depth range and the SLM, for point
//!   spread; [`points_at`] places them anywhere.
//! - `plane`: a checkerboard (or smooth pattern) filling the field at mid-depth, optionally
//!   tilted about y.
//! - `spring`: Fig. 11's helix tube, spanning 0.9·d_min to 2.1·d_min from the SLM (sec. 7.3),
//!   its colour running through the hues along the helix.
//! - `occluders`: a near square covering a quarter of a far one, for intra-pupil occlusion.
//! - `bunny`: the bundled `assets/scenes/bunny.obj`, read like a user's OBJ file and fitted.
//!
//! Every colour has all three channels well above zero, so a single-wavelength design (which
//! takes one channel, [`crate::scene::channel_for`]) still sees every surface.

use std::f64::consts::TAU;

use nalgebra::{Matrix4, Point3, Rotation3, Vector2, Vector3};

use super::fit::fit;
use super::obj::parse_obj;
use super::params::SceneParams;
use super::{Colours, Mesh, Rgb, Scene, SceneError};

/// Names accepted by [`builtin`].
pub const BUILTIN_NAMES: &[&str] = &["points", "plane", "spring", "occluders", "bunny"];

/// The built-in scene `name` with its default settings for a design.
pub fn builtin(name: &str, params: &SceneParams) -> Result<Scene, SceneError> {
    match name {
        "points" => Ok(points(params)),
        "plane" => Ok(plane(params, &PlaneSpec::default())),
        "spring" => Ok(spring(params, &SpringSpec::default())),
        "occluders" => Ok(occluders(params)),
        "bunny" => Ok(bunny(params)),
        _ => Err(SceneError::UnknownScene {
            name: name.to_string(),
        }),
    }
}

/// One small square facing the eye, standing for a point: centre (x, y) at a depth, side
/// `size_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointQuad {
    /// Lateral x of the centre, metres.
    pub x_m: f64,
    /// Lateral y of the centre, metres.
    pub y_m: f64,
    /// Depth from the SLM, metres (the square lies at z = −depth).
    pub depth_m: f64,
    /// Side length, metres.
    pub size_m: f64,
}

/// `(x, y, depth, size)` in metres.
impl From<(f64, f64, f64, f64)> for PointQuad {
    fn from((x_m, y_m, depth_m, size_m): (f64, f64, f64, f64)) -> Self {
        PointQuad {
            x_m,
            y_m,
            depth_m,
            size_m,
        }
    }
}

/// The colour of the point quads.
pub const POINT_COLOUR: Rgb = [1.0, 1.0, 1.0];

/// Squares standing for points, one mesh ("point k") of two triangles each, white, facing the
/// eye. Takes [`PointQuad`]s or `(x, y, depth, size)` tuples in metres.
pub fn points_at<P: Copy + Into<PointQuad>>(points: &[P]) -> Scene {
    let meshes = points
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            let p: PointQuad = p.into();
            let h = p.size_m / 2.0;
            Mesh {
                name: format!("point {k}"),
                vertices: vec![
                    Point3::new(-h, -h, 0.0),
                    Point3::new(h, -h, 0.0),
                    Point3::new(h, h, 0.0),
                    Point3::new(-h, h, 0.0),
                ],
                triangles: vec![[0, 1, 2], [0, 2, 3]],
                colours: Colours::Uniform(POINT_COLOUR),
                transform: Matrix4::new_translation(&Vector3::new(p.x_m, p.y_m, -p.depth_m)),
            }
        })
        .collect();
    Scene {
        points: Vec::new(),
        name: "points".into(),
        meshes,
    }
}

/// The depth a fraction `f` of the way from d1 to d2 on a logarithmic scale, d1·(d2/d1)^f:
/// a range of 10–1000 mm gets points at 16, 40, 100, 251 and 631 mm rather than crowding the
/// far end.
fn depth_at(params: &SceneParams, f: f64) -> f64 {
    params.depth_near_m * (params.depth_far_m / params.depth_near_m).powf(f)
}

/// Five points of side w_s/1000: one on the axis at the logarithmic middle of the depth range,
/// four at (±0.3·w_s, ±0.3·h_s) at 10, 30, 70 and 90 % of it (logarithmically).
pub fn points(params: &SceneParams) -> Scene {
    let (w, h) = (params.slm_width_m, params.slm_height_m);
    let size = w / 1000.0;
    let layout = [
        (0.0, 0.0, 0.5),
        (-0.3, 0.3, 0.1),
        (0.3, 0.3, 0.3),
        (-0.3, -0.3, 0.7),
        (0.3, -0.3, 0.9),
    ];
    let quads: Vec<PointQuad> = layout
        .iter()
        .map(|&(fx, fy, fd)| PointQuad {
            x_m: fx * w,
            y_m: fy * h,
            depth_m: depth_at(params, fd),
            size_m: size,
        })
        .collect();
    points_at(&quads)
}

/// The texture of the `plane` scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pattern {
    /// Light and dark squares, this many across the width (per-face colours, sharp edges);
    /// each square is two by two quads.
    Checker {
        /// Squares across the width.
        squares_across: u32,
    },
    /// Sinusoidal colour bands, phase-shifted between channels (per-vertex colours on a
    /// 48-quad-wide grid).
    Smooth {
        /// Periods across the width.
        periods_across: f64,
    },
}

/// Settings of the `plane` scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSpec {
    /// Depth of the plane's centre from the SLM; `None`: the middle of the depth range,
    /// (d1 + d2)/2.
    pub depth_m: Option<f64>,
    /// Rotation about the y axis through the centre; a positive angle turns the +x edge away
    /// from the eye.
    pub tilt_rad: f64,
    /// Width and height; `None`: the field at that depth (the SLM's area under a plane wave,
    /// the frustum's cross-section under a converging one), shrunk about the centre only as
    /// far as a tilt needs to keep it inside the viewing volume. A given size is kept as is.
    pub size_m: Option<Vector2<f64>>,
    /// The texture.
    pub pattern: Pattern,
}

impl Default for PlaneSpec {
    /// Untilted, at mid-depth, filling the field, a checkerboard 16 squares across.
    fn default() -> Self {
        PlaneSpec {
            depth_m: None,
            tilt_rad: 0.0,
            size_m: None,
            pattern: Pattern::Checker { squares_across: 16 },
        }
    }
}

/// The checkerboard's light and dark squares.
pub const CHECKER_COLOURS: [Rgb; 2] = [[0.9, 0.85, 0.75], [0.15, 0.2, 0.3]];

/// A textured plane (see [`PlaneSpec`]). The default 16:9 checkerboard is 32×18 quads, 1152
/// triangles; the smooth pattern 48 quads across.
pub fn plane(params: &SceneParams, spec: &PlaneSpec) -> Scene {
    let depth = spec
        .depth_m
        .unwrap_or((params.depth_near_m + params.depth_far_m) / 2.0);
    let rotation = Rotation3::from_axis_angle(&Vector3::y_axis(), spec.tilt_rad);
    let size = match spec.size_m {
        Some(s) => s,
        None => {
            let full = params.field_half_extent_m(depth) * 2.0;
            let centre = Point3::new(0.0, 0.0, -depth);
            let volume = params.viewing_volume();
            let corners: Vec<Vector3<f64>> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(sx, sy)| rotation * Vector3::new(sx * full.x / 2.0, sy * full.y / 2.0, 0.0))
                .collect();
            let shrink = if volume.contains(&centre, 0.0) {
                volume.largest_scale(&centre, &corners).min(1.0)
            } else {
                1.0
            };
            full * shrink
        }
    };
    let aspect = size.y / size.x;
    let (nx, ny) = match spec.pattern {
        Pattern::Checker { squares_across } => {
            let across = squares_across.max(1);
            let down = ((across as f64 * aspect).round() as u32).max(1);
            (2 * across, 2 * down)
        }
        Pattern::Smooth { .. } => (48, ((48.0 * aspect).round() as u32).max(2)),
    };
    let (vertices, triangles) = grid(nx, ny, size);
    let colours = match spec.pattern {
        Pattern::Checker { .. } => Colours::PerFace(
            (0..triangles.len())
                .map(|t| {
                    let quad = (t / 2) as u32;
                    let (i, j) = (quad % nx, quad / nx);
                    CHECKER_COLOURS[((i / 2 + j / 2) % 2) as usize]
                })
                .collect(),
        ),
        Pattern::Smooth { periods_across } => Colours::PerVertex(
            vertices
                .iter()
                .map(|v| {
                    let u = v.x / size.x * periods_across;
                    let w = v.y / size.x * periods_across;
                    std::array::from_fn(|k| {
                        let phase = TAU * (u + k as f64 / 3.0);
                        (0.5 + 0.4 * phase.sin() * (TAU * w).cos()) as f32
                    })
                })
                .collect(),
        ),
    };
    let transform =
        Matrix4::new_translation(&Vector3::new(0.0, 0.0, -depth)) * rotation.to_homogeneous();
    Scene::single(
        "plane",
        Mesh {
            name: "plane".into(),
            vertices,
            triangles,
            colours,
            transform,
        },
    )
}

/// A flat grid of nx × ny quads (two triangles each, quad k = j·nx + i has triangles 2k and
/// 2k + 1) in the plane z = 0, centred on the origin, of the given width and height,
/// counter-clockwise seen from +z.
fn grid(nx: u32, ny: u32, size: Vector2<f64>) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let vertices = (0..=ny)
        .flat_map(|j| {
            (0..=nx).map(move |i| {
                Point3::new(
                    (i as f64 / nx as f64 - 0.5) * size.x,
                    (j as f64 / ny as f64 - 0.5) * size.y,
                    0.0,
                )
            })
        })
        .collect();
    let at = |i: u32, j: u32| j * (nx + 1) + i;
    let triangles = (0..ny)
        .flat_map(|j| {
            (0..nx).flat_map(move |i| {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                [[a, b, c], [a, c, d]]
            })
        })
        .collect();
    (vertices, triangles)
}

/// Settings of the `spring` scene; lengths relative to the SLM's shorter side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringSpec {
    /// Turns of the helix.
    pub turns: f64,
    /// Helix radius (axis to tube centre) over the SLM's shorter side.
    pub helix_radius: f64,
    /// Tube radius over the SLM's shorter side (capped at 0.15 of the helix's pitch, so turns
    /// stay apart). The spring stays inside the SLM's area while the two sum to at most 0.5.
    pub tube_radius: f64,
}

impl Default for SpringSpec {
    /// Four turns of radius 0.3, tube 0.05, of the SLM's shorter side.
    fn default() -> Self {
        SpringSpec {
            turns: 4.0,
            helix_radius: 0.3,
            tube_radius: 0.05,
        }
    }
}

/// Sec. 7.3, Fig. 11: the spring spans 0.9·d_min to 2.1·d_min from the SLM.
pub const SPRING_DEPTHS_IN_D_MIN: [f64; 2] = [0.9, 2.1];
/// Tube segments per turn of the helix.
const SPRING_SEGMENTS_PER_TURN: f64 = 48.0;
/// Vertices around the tube; a multiple of 4, so that the ring points at the tube's nearest and
/// farthest depth (φ = π/2, 3π/2) exist and the spring spans exactly its depths.
const SPRING_AROUND: u32 = 12;

/// A colour running through the hues from red (s = 0) over green to blue (s = 1), every
/// channel in [0.25, 1].
fn hue(s: f64) -> Rgb {
    let s = 2.0 / 3.0 * s;
    std::array::from_fn(|k| (0.25 + 0.75 * (0.5 + 0.5 * (TAU * (s - k as f64 / 3.0)).cos())) as f32)
}

/// Fig. 11's spring: a tube of circular cross-section swept along a helix whose axis is the
/// optical axis, its nearest and farthest surface points exactly 0.9·d_min and 2.1·d_min from
/// the SLM (whatever the design's depth range: Fig. 11 is about geometry nearer than d_min),
/// closed by flat caps, coloured from red at the near end through green to blue at the far
/// end. Defaults: 4 turns, 192 segments of 12 around: 4632 triangles. Under a design whose d1
/// exceeds 0.9·d_min (the prototype: d_min = 47 mm, d1 = 100 mm) the near clipping plane cuts
/// it; widen the depth range to see it whole.
pub fn spring(params: &SceneParams, spec: &SpringSpec) -> Scene {
    let [near_f, far_f] = SPRING_DEPTHS_IN_D_MIN;
    let near = near_f * params.d_min_m;
    let length = (far_f - near_f) * params.d_min_m;
    let short_side = params.slm_width_m.min(params.slm_height_m);
    let turns = spec.turns.max(0.25);
    let radius = spec.helix_radius * short_side;
    let tube = (spec.tube_radius * short_side).min(0.15 * length / turns);
    let sweep = TAU * turns;

    // A ring point r·(cos φ N + sin φ B) sits r·sin φ·R/L off the centre line in depth
    // (B_z = R/L for a helix of radius R and depth rate c per radian, L = √(R² + c²)). The
    // centre line therefore runs from near + u to near + length − u with u = r·R/L, and L
    // depends on u through c = (length − 2u)/sweep: iterate to the fixed point (a strong
    // contraction; a few steps reach rounding).
    let mut u = 0.0;
    for _ in 0..64 {
        let c = (length - 2.0 * u) / sweep;
        let next = tube * radius / radius.hypot(c);
        if (next - u).abs() <= 1e-17 * length {
            u = next;
            break;
        }
        u = next;
    }
    let rate = (length - 2.0 * u) / sweep;

    let segments = (turns * SPRING_SEGMENTS_PER_TURN).ceil() as u32;
    let around = SPRING_AROUND;
    let mut vertices = Vec::with_capacity(((segments + 1) * around + 2) as usize);
    let mut colours = Vec::with_capacity(vertices.capacity());
    let centre_at =
        |t: f64| Point3::new(radius * t.cos(), radius * t.sin(), -(near + u + rate * t));
    for k in 0..=segments {
        let s = k as f64 / segments as f64;
        let t = s * sweep;
        let tangent = Vector3::new(-radius * t.sin(), radius * t.cos(), -rate).normalize();
        let normal = Vector3::new(-t.cos(), -t.sin(), 0.0);
        let binormal = tangent.cross(&normal);
        let c = centre_at(t);
        for j in 0..around {
            let phi = TAU * j as f64 / around as f64;
            vertices.push(c + tube * (phi.cos() * normal + phi.sin() * binormal));
            colours.push(hue(s));
        }
    }
    let mut triangles = Vec::with_capacity((2 * segments * around + 2 * around) as usize);
    let at = |k: u32, j: u32| k * around + j % around;
    for k in 0..segments {
        for j in 0..around {
            let (a, b, c, d) = (at(k, j), at(k, j + 1), at(k + 1, j + 1), at(k + 1, j));
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    for (k, s) in [(0, 0.0), (segments, 1.0)] {
        let centre = vertices.len() as u32;
        vertices.push(centre_at(s * sweep));
        colours.push(hue(s));
        for j in 0..around {
            triangles.push(if k == 0 {
                [centre, at(k, j + 1), at(k, j)]
            } else {
                [centre, at(k, j), at(k, j + 1)]
            });
        }
    }
    Scene::single(
        "spring",
        Mesh {
            name: "spring".into(),
            vertices,
            triangles,
            colours: Colours::PerVertex(colours),
            transform: Matrix4::identity(),
        },
    )
}

/// The far square's colour (blue) and the near one's (yellow): they differ in every channel.
pub const OCCLUDER_COLOURS: [Rgb; 2] = [[0.25, 0.3, 0.9], [0.95, 0.85, 0.2]];

/// Two squares facing the eye, each an 8×8 grid (128 triangles): a far one, 0.6 of the
/// field's shorter side at the near square's depth, at 60 % of the depth range (on a
/// logarithmic scale), and a near one of half that side at 25 %, centred over the far one's
/// upper-right quadrant so that it covers exactly that quadrant seen along the axis.
pub fn occluders(params: &SceneParams) -> Scene {
    let (near, far) = (depth_at(params, 0.25), depth_at(params, 0.6));
    // Sized from the field at the nearer depth, so both lie inside the frustum.
    let field = params.field_half_extent_m(near) * 2.0;
    let far_side = 0.6 * field.x.min(field.y);
    let near_side = far_side / 2.0;
    let square = |name: &str, side: f64, centre: Vector3<f64>, colour: Rgb| {
        let (vertices, triangles) = grid(8, 8, Vector2::new(side, side));
        Mesh {
            name: name.into(),
            vertices,
            triangles,
            colours: Colours::Uniform(colour),
            transform: Matrix4::new_translation(&centre),
        }
    };
    let offset = far_side / 4.0;
    Scene {
        points: Vec::new(),
        name: "occluders".into(),
        meshes: vec![
            square(
                "far square",
                far_side,
                Vector3::new(0.0, 0.0, -far),
                OCCLUDER_COLOURS[0],
            ),
            square(
                "near square",
                near_side,
                Vector3::new(offset, offset, -near),
                OCCLUDER_COLOURS[1],
            ),
        ],
    }
}

/// Where the bundled bunny lives, as named in messages.
pub const BUNNY_FILE: &str = "assets/scenes/bunny.obj";

/// The bundled OBJ text (public domain, generated by holodesign).
const BUNNY_OBJ: &str = include_str!("../../assets/scenes/bunny.obj");

/// The bundled bunny, read through [`parse_obj`] like a user's file and [`fit`] to the viewing
/// volume.
pub fn bunny(params: &SceneParams) -> Scene {
    let mesh = parse_obj(BUNNY_OBJ, BUNNY_FILE).expect("the bundled bunny.obj parses (tested)");
    fit(&Scene::single("bunny", mesh), params)
}
