//! Wavefront OBJ meshes: reading (through `tobj`, which triangulates polygons as fans) and
//! writing.
//!
//! Reading first scans the text line by line, so that a malformed `v`, `vt`, `vn`, `f` or `l`
//! line is refused as `file:line: reason` (tobj reports only the kind of error, not where).
//! Vertex colours (`v x y z r g b`, in [0, 1]) become per-vertex colours; without them the
//! mesh takes [`DEFAULT_OBJ_COLOUR`]. Every object and group of the file goes into one mesh;
//! materials (`mtllib`, `usemtl`) are ignored. Positions come through tobj as f32 (about 7
//! significant digits), which is far below any length the display resolves. Lengths are taken
//! as they are written: a file in millimetres or arbitrary units needs [`crate::scene::fit`]
//! or a transform to land in the viewing volume.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Matrix4, Point3};

use super::{Colours, Mesh, Rgb, SceneError};

/// The colour of a mesh whose OBJ file gives no vertex colours: a light grey, so that every
/// wavelength's channel sees it.
pub const DEFAULT_OBJ_COLOUR: Rgb = [0.8, 0.8, 0.8];

/// Read and parse an OBJ file. Errors name the file (and the line, for malformed lines).
pub fn load_obj(path: &Path) -> Result<Mesh, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse_obj(&text, &path.display().to_string())
}

/// Parse the text of an OBJ file; `file` names it in messages and gives the mesh its name
/// (the file stem).
pub fn parse_obj(text: &str, file: &str) -> Result<Mesh, SceneError> {
    let scan = scan(text, file)?;
    if scan.faces == 0 {
        return Err(SceneError::Empty {
            file: file.to_string(),
            vertices: scan.vertices,
        });
    }
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let (models, _materials) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| SceneError::Obj {
        file: file.to_string(),
        reason: e.to_string(),
    })?;

    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    let mut colours: Vec<Rgb> = Vec::new();
    for model in &models {
        let m = &model.mesh;
        let base = vertices.len() as u32;
        vertices.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Point3::new(p[0], p[1], p[2])),
        );
        triangles.extend(
            m.indices
                .chunks_exact(3)
                .map(|t| [base + t[0], base + t[1], base + t[2]]),
        );
        colours.extend(
            m.vertex_color
                .chunks_exact(3)
                .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32]),
        );
    }
    if triangles.is_empty() {
        return Err(SceneError::Empty {
            file: file.to_string(),
            vertices: scan.vertices,
        });
    }
    // The scan has made colours all-or-none, so they line up with the vertices or are absent.
    let colours = if scan.coloured && colours.len() == vertices.len() {
        Colours::PerVertex(colours)
    } else {
        Colours::Uniform(DEFAULT_OBJ_COLOUR)
    };
    let name = Path::new(file)
        .file_stem()
        .map_or_else(|| file.to_string(), |s| s.to_string_lossy().into_owned());
    let mesh = Mesh {
        name,
        vertices,
        triangles,
        colours,
        transform: Matrix4::identity(),
    };
    mesh.check()?;
    Ok(mesh)
}

/// A mesh as OBJ text, in the world frame (its transform applied), with a colour on every
/// vertex (per-face colours duplicate the vertices of each face). `header` lines are written
/// as comments first. Round-trips through [`parse_obj`] to the same world triangles, within
/// f32 precision.
pub fn write_obj(mesh: &Mesh, header: &str) -> String {
    let mut out = String::new();
    for line in header.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(out, "o {}", mesh.name);
    let world = |i: u32| mesh.transform.transform_point(&mesh.vertices[i as usize]);
    let mut vertex = |p: Point3<f64>, c: Rgb| {
        let _ = writeln!(out, "v {} {} {} {} {} {}", p.x, p.y, p.z, c[0], c[1], c[2]);
    };
    let faces: Vec<[u32; 3]> = match &mesh.colours {
        Colours::PerFace(c) => {
            for (t, colour) in mesh.triangles.iter().zip(c) {
                for &i in t {
                    vertex(world(i), *colour);
                }
            }
            (0..mesh.triangles.len() as u32)
                .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
                .collect()
        }
        Colours::PerVertex(c) => {
            for (i, colour) in c.iter().enumerate() {
                vertex(world(i as u32), *colour);
            }
            mesh.triangles.clone()
        }
        Colours::Uniform(colour) => {
            for i in 0..mesh.vertices.len() {
                vertex(world(i as u32), *colour);
            }
            mesh.triangles.clone()
        }
    };
    for t in faces {
        let _ = writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    out
}

/// What the line scan found.
struct Scan {
    /// `v` lines.
    vertices: usize,
    /// `f` lines.
    faces: usize,
    /// Whether the vertices carry colours.
    coloured: bool,
}

/// Element counts of the whole file, for checking absolute (forward) references.
#[derive(Default)]
struct Counts {
    v: usize,
    vt: usize,
    vn: usize,
}

/// Check every line tobj would read; the first bad one is the error.
fn scan(text: &str, file: &str) -> Result<Scan, SceneError> {
    let mut total = Counts::default();
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => total.v += 1,
            Some("vt") => total.vt += 1,
            Some("vn") => total.vn += 1,
            _ => {}
        }
    }
    let mut seen = Counts::default();
    let mut faces = 0;
    // (line of the first vertex, whether it has a colour)
    let mut first_vertex: Option<(usize, bool)> = None;
    for (k, line) in text.lines().enumerate() {
        let lineno = k + 1;
        let bad = |reason: String| SceneError::Malformed {
            file: file.to_string(),
            line: lineno,
            reason,
        };
        let mut words = line.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let rest: Vec<&str> = words.collect();
        match keyword {
            "v" => {
                let values = numbers(&rest).map_err(bad)?;
                let coloured = match values.len() {
                    3 => false,
                    4 => {
                        if values[3] == 0.0 {
                            return Err(bad(
                                "the vertex weight w is 0, which divides by zero; drop it or use 1"
                                    .into(),
                            ));
                        }
                        false
                    }
                    6 => {
                        if let Some(c) = values[3..].iter().find(|c| !(0.0..=1.0).contains(*c)) {
                            return Err(bad(format!(
                                "colour component {c} is outside [0, 1]; vertex colours are \
                                 linear RGB from 0 to 1"
                            )));
                        }
                        true
                    }
                    n => {
                        return Err(bad(format!(
                            "a vertex needs 3 coordinates `v x y z`, optionally followed by a \
                             weight w or a colour r g b; found {n} numbers"
                        )));
                    }
                };
                match first_vertex {
                    None => first_vertex = Some((lineno, coloured)),
                    Some((first, had)) if had != coloured => {
                        let (this, that) = if had {
                            ("no colour", "has one")
                        } else {
                            ("a colour", "has none")
                        };
                        return Err(bad(format!(
                            "this vertex has {this} but the vertex on line {first} {that}: give \
                             r g b on every `v` line or on none"
                        )));
                    }
                    Some(_) => {}
                }
                seen.v += 1;
            }
            "vt" => {
                let n = numbers(&rest).map_err(bad)?.len();
                if !(2..=3).contains(&n) {
                    return Err(bad(format!(
                        "a texture coordinate needs 2 or 3 numbers `vt u v [w]`; found {n}"
                    )));
                }
                seen.vt += 1;
            }
            "vn" => {
                let n = numbers(&rest).map_err(bad)?.len();
                if n != 3 {
                    return Err(bad(format!(
                        "a normal needs 3 numbers `vn x y z`; found {n}"
                    )));
                }
                seen.vn += 1;
            }
            "f" | "l" => {
                let (least, what) = if keyword == "f" {
                    (3, "a face")
                } else {
                    (2, "a line")
                };
                if rest.len() < least {
                    return Err(bad(format!(
                        "{what} needs at least {least} vertices; found {}",
                        rest.len()
                    )));
                }
                for word in &rest {
                    check_reference(word, &seen, &total).map_err(bad)?;
                }
                if keyword == "f" {
                    faces += 1;
                }
            }
            _ => {}
        }
    }
    Ok(Scan {
        vertices: total.v,
        faces,
        coloured: first_vertex.is_some_and(|(_, c)| c),
    })
}

/// The numbers of a `v`/`vt`/`vn` line, each finite (and within f32, which tobj reads).
fn numbers(words: &[&str]) -> Result<Vec<f64>, String> {
    words
        .iter()
        .map(|w| {
            if w.starts_with('#') {
                return Err(format!(
                    "'{w}' is not a number (a comment must be on a line of its own)"
                ));
            }
            let x: f64 = w.parse().map_err(|_| format!("'{w}' is not a number"))?;
            if !x.is_finite() || !(x as f32).is_finite() {
                return Err(format!("'{w}' is not a finite single-precision number"));
            }
            Ok(x)
        })
        .collect()
}

/// Check one vertex reference of an `f` or `l` line: `v`, `v/vt`, `v//vn` or `v/vt/vn`.
/// Positive indices count from 1 over the whole file; negative ones back from the last
/// element defined above the line.
fn check_reference(word: &str, seen: &Counts, total: &Counts) -> Result<(), String> {
    let parts: Vec<&str> = word.split('/').collect();
    let not_reference = || {
        format!("'{word}' is not a vertex reference (v, v/vt, v//vn or v/vt/vn with whole numbers)")
    };
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(not_reference());
    }
    let kinds = [
        ("vertex", "vertices", seen.v, total.v),
        (
            "texture coordinate",
            "texture coordinates",
            seen.vt,
            total.vt,
        ),
        ("normal", "normals", seen.vn, total.vn),
    ];
    for (part, (kind, kinds, above, all)) in parts.iter().zip(kinds) {
        if part.is_empty() {
            continue;
        }
        let index: i64 = part.parse().map_err(|_| not_reference())?;
        if index == 0 {
            return Err(format!(
                "{kind} index 0 is invalid: OBJ indices start at 1 (or count back from -1)"
            ));
        }
        if index > 0 && index as u64 > all as u64 {
            return Err(format!(
                "{kind} {index} does not exist: the file defines {all} {}",
                if all == 1 { kind } else { kinds }
            ));
        }
        if index < 0 && index.unsigned_abs() > above as u64 {
            return Err(format!(
                "relative {kind} index {index} reaches before the first {kind}: {above} {} \
                 defined above this line",
                if above == 1 { "is" } else { "are" }
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn per_face_colours_are_written_on_duplicated_vertices() {
        let mesh = Mesh {
            name: "two".into(),
            vertices: vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(1.0, 1.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            colours: Colours::PerFace(vec![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
            transform: Matrix4::identity(),
        };
        let text = write_obj(&mesh, "two faces\nper-face colours");
        assert!(text.starts_with("# two faces\n# per-face colours\no two\n"));
        let back = parse_obj(&text, "two.obj").unwrap();
        assert_eq!(back.vertices.len(), 6);
        let a = crate::scene::Scene::single("a", mesh).triangles();
        let b = crate::scene::Scene::single("b", back).triangles();
        for (s, t) in a.iter().zip(&b) {
            assert_eq!(s.positions, t.positions);
            assert_eq!(s.colours, t.colours);
        }
    }

    #[test]
    fn a_mesh_with_a_bad_index_or_colour_count_is_refused() {
        let mut mesh = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj").unwrap();
        assert_eq!(mesh.name, "t");
        mesh.triangles.push([0, 1, 3]);
        let msg = mesh.check().unwrap_err().to_string();
        assert!(msg.starts_with("mesh 't': triangle 1"), "{msg}");
        mesh.triangles.pop();
        mesh.colours = Colours::PerVertex(vec![[0.5; 3]; 2]);
        let msg = mesh.check().unwrap_err().to_string();
        assert!(msg.contains("2 colours for 3 vertices"), "{msg}");
        mesh.colours = Colours::Uniform([1.5, 0.0, 0.0]);
        assert!(mesh.check().is_err());
    }
}
