//! Scenes: triangle meshes with a colour per vertex or per face, placed in the world frame of
//! the display model (`crate::display::layout`): the SLM in the plane z = 0, the eye on the +z
//! side, the scene at z < 0, so that a point at depth d from the SLM has z = −d. Lengths in
//! metres.
//!
//! Colours are linear RGB amplitudes in [0, 1]; a design's wavelength takes the channel nearest
//! to it ([`channel_for`]: red from 600 nm, green from 500 nm, blue below).
//!
//! The library: built-in scenes sized from a design ([`builtin`], [`SceneParams`]), OBJ files
//! ([`load_obj`], [`parse_obj`], [`write_obj`]) and `--fit` ([`fit`]), which scales and places
//! any scene inside the design's [`ViewingVolume`].

use nalgebra::{Matrix4, Point3, Vector3};

mod builtin;
#[cfg(test)]
mod bunny_generator;
mod error;
mod fit;
mod obj;
mod params;

pub use builtin::{
    BUILTIN_NAMES, BUNNY_FILE, CHECKER_COLOURS, OCCLUDER_COLOURS, POINT_COLOUR, Pattern, PlaneSpec,
    PointQuad, SPRING_DEPTHS_IN_D_MIN, SpringSpec, builtin, bunny, occluders, plane, points,
    points_at, spring,
};
pub use error::SceneError;
pub use fit::{FIT_MARGIN, fit, fit_transform};
pub use obj::{DEFAULT_OBJ_COLOUR, load_obj, parse_obj, write_obj};
pub use params::{SceneParams, ViewingVolume};

/// A linear RGB amplitude.
pub type Rgb = [f32; 3];

/// How a mesh is coloured.
#[derive(Debug, Clone, PartialEq)]
pub enum Colours {
    /// One colour for the whole mesh.
    Uniform(Rgb),
    /// One per vertex, interpolated across each triangle.
    PerVertex(Vec<Rgb>),
    /// One per triangle.
    PerFace(Vec<Rgb>),
}

/// A triangle mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// A name, for messages.
    pub name: String,
    /// Vertex positions in the mesh's own frame.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as vertex indices, counter-clockwise seen from the front (both sides render).
    pub triangles: Vec<[u32; 3]>,
    /// Colours.
    pub colours: Colours,
    /// Mesh frame → world frame.
    pub transform: Matrix4<f64>,
}

/// One triangle in the world frame, ready to rasterize.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// Corners, world frame, metres.
    pub positions: [Point3<f64>; 3],
    /// Colour at each corner.
    pub colours: [Rgb; 3],
    /// Which surface point this is: (mesh index, triangle index), so that a kernel can give a
    /// surface point the same initial phase whichever view rendered it.
    pub id: (u32, u32),
}

/// A point source: a scene point rendered into exactly one pixel of each view that sees it,
/// at its exact position (the point-based CGH of eq. 1; a one-point scene for kernel tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSource {
    /// Position, world frame, metres.
    pub position: Point3<f64>,
    /// Amplitude per channel.
    pub colour: Rgb,
}

/// A scene: meshes and point sources in the world frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// Name, for files and tables.
    pub name: String,
    /// The meshes.
    pub meshes: Vec<Mesh>,
    /// Point sources.
    pub points: Vec<PointSource>,
}

/// An axis-aligned box in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The corner with the smallest coordinates.
    pub min: Point3<f64>,
    /// The corner with the largest coordinates.
    pub max: Point3<f64>,
}

impl Bounds {
    /// The box's centre.
    pub fn centre(&self) -> Point3<f64> {
        nalgebra::center(&self.min, &self.max)
    }
    /// Its extent along x, y and z.
    pub fn size(&self) -> Vector3<f64> {
        self.max - self.min
    }
    /// Depths from the SLM it spans, [nearest, farthest] (depth = −z).
    pub fn depth_range(&self) -> [f64; 2] {
        [-self.max.z, -self.min.z]
    }
    /// The box grown to hold a point.
    fn include(self, p: &Point3<f64>) -> Bounds {
        Bounds {
            min: self.min.inf(p),
            max: self.max.sup(p),
        }
    }
}

impl Mesh {
    /// Every vertex in the world frame.
    pub fn world_vertices(&self) -> Vec<Point3<f64>> {
        self.vertices
            .iter()
            .map(|v| self.transform.transform_point(v))
            .collect()
    }

    /// Check that the triangles index existing vertices, that the colours match the vertex or
    /// triangle count and lie in [0, 1], and that every position is finite.
    pub fn check(&self) -> Result<(), SceneError> {
        let bad = |reason: String| SceneError::InvalidMesh {
            mesh: self.name.clone(),
            reason,
        };
        let n = self.vertices.len();
        if let Some((ti, t)) = self
            .triangles
            .iter()
            .enumerate()
            .find(|(_, t)| t.iter().any(|&i| i as usize >= n))
        {
            return Err(bad(format!(
                "triangle {ti} {t:?} indexes past the {n} vertices"
            )));
        }
        if let Some(i) = self
            .vertices
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(bad(format!("vertex {i} is not finite")));
        }
        let (list, expected, per): (&[Rgb], usize, &str) = match &self.colours {
            Colours::Uniform(c) => (std::slice::from_ref(c), 1, "mesh"),
            Colours::PerVertex(c) => (c, n, "vertices"),
            Colours::PerFace(c) => (c, self.triangles.len(), "triangles"),
        };
        if list.len() != expected {
            return Err(bad(format!(
                "has {} colours for {expected} {per}: give one for each",
                list.len()
            )));
        }
        if let Some(c) = list
            .iter()
            .find(|c| !c.iter().all(|x| (0.0..=1.0).contains(x)))
        {
            return Err(bad(format!("colour {c:?} is outside [0, 1]")));
        }
        Ok(())
    }
}

impl Scene {
    /// A scene of one mesh.
    pub fn single(name: impl Into<String>, mesh: Mesh) -> Scene {
        Scene {
            points: Vec::new(),
            name: name.into(),
            meshes: vec![mesh],
        }
    }

    /// How many triangles the scene has.
    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(|m| m.triangles.len()).sum()
    }

    /// The world-frame bounding box of every vertex a triangle uses and every point source;
    /// `None` when the scene has neither.
    pub fn bounds(&self) -> Option<Bounds> {
        let mut bounds: Option<Bounds> = None;
        let mut add = |p: &Point3<f64>| {
            bounds = Some(match bounds {
                None => Bounds { min: *p, max: *p },
                Some(b) => b.include(p),
            });
        };
        for mesh in &self.meshes {
            let world = mesh.world_vertices();
            for &i in mesh.triangles.iter().flatten() {
                add(&world[i as usize]);
            }
        }
        self.points.iter().for_each(|p| add(&p.position));
        bounds
    }

    /// [`Mesh::check`] for every mesh.
    pub fn check(&self) -> Result<(), SceneError> {
        self.meshes.iter().try_for_each(Mesh::check)
    }

    /// Every triangle in the world frame.
    pub fn triangles(&self) -> Vec<Triangle> {
        let mut out = Vec::new();
        for (mi, mesh) in self.meshes.iter().enumerate() {
            let world: Vec<Point3<f64>> = mesh
                .vertices
                .iter()
                .map(|v| mesh.transform.transform_point(v))
                .collect();
            for (ti, t) in mesh.triangles.iter().enumerate() {
                let colour = |k: usize| match &mesh.colours {
                    Colours::Uniform(c) => *c,
                    Colours::PerVertex(c) => c[t[k] as usize],
                    Colours::PerFace(c) => c[ti],
                };
                out.push(Triangle {
                    positions: [
                        world[t[0] as usize],
                        world[t[1] as usize],
                        world[t[2] as usize],
                    ],
                    colours: [colour(0), colour(1), colour(2)],
                    id: (mi as u32, ti as u32),
                });
            }
        }
        out
    }
}

/// The RGB channel a wavelength takes: 0 (red) from 600 nm, 1 (green) from 500 nm, else 2.
pub fn channel_for(wavelength_m: f64) -> usize {
    if wavelength_m >= 600e-9 {
        0
    } else if wavelength_m >= 500e-9 {
        1
    } else {
        2
    }
}
