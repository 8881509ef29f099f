//! Scenes: triangle meshes with a colour per vertex or per face, placed in the world frame of
//! the display model (`crate::display::layout`): the SLM in the plane z = 0, the eye on the +z
//! side, the scene at z < 0, so that a point at depth d from the SLM has z = −d. Lengths in
//! metres.
//!
//! Colours are linear RGB amplitudes in [0, 1]; a design's wavelength takes the channel nearest
//! to it ([`channel_for`]: red from 600 nm, green from 500 nm, blue below).

use nalgebra::{Matrix4, Point3};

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

/// A scene: meshes in the world frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// Name, for files and tables.
    pub name: String,
    /// The meshes.
    pub meshes: Vec<Mesh>,
}

impl Scene {
    /// Every triangle in the world frame.
    pub fn triangles(&self) -> Vec<Triangle> {
        let mut out = Vec::new();
        for (mi, mesh) in self.meshes.iter().enumerate() {
            let world: Vec<Point3<f64>> =
                mesh.vertices.iter().map(|v| mesh.transform.transform_point(v)).collect();
            for (ti, t) in mesh.triangles.iter().enumerate() {
                let colour = |k: usize| match &mesh.colours {
                    Colours::Uniform(c) => *c,
                    Colours::PerVertex(c) => c[t[k] as usize],
                    Colours::PerFace(c) => c[ti],
                };
                out.push(Triangle {
                    positions: [world[t[0] as usize], world[t[1] as usize], world[t[2] as usize]],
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
