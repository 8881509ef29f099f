//! The plain twin of the rasterizer, as first written: every triangle clipped into growing
//! vectors, every pixel of its screen bounding box tested. The fast path in the parent module
//! must draw the same pixels, bit for bit ([`super::draw_unculled`] is the entry point).

use nalgebra::{Point3, Vector3, Vector4};

use super::{ClipVertex, ScreenVertex, Target, View, edge, is_top_left};
use crate::scene::Triangle;

/// Clip a polygon against one plane `d(v) ≥ 0` (Sutherland–Hodgman).
fn clip_plane(poly: &[ClipVertex], d: impl Fn(&Vector4<f64>) -> f64) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(poly.len() + 2);
    for k in 0..poly.len() {
        let (a, b) = (&poly[k], &poly[(k + 1) % poly.len()]);
        let (da, db) = (d(&a.clip), d(&b.clip));
        if da >= 0.0 {
            out.push(*a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a.lerp(b, da / (da - db)));
        }
    }
    out
}

fn draw_screen_triangle(v: [ScreenVertex; 3], id: u32, view: &View, target: &mut Target) {
    let area = edge(&v[0], &v[1], v[2].x, v[2].y);
    if area == 0.0 || !area.is_finite() {
        return; // degenerate on screen: covers no pixel centre
    }
    // Orient so that the interior has positive edge functions (clockwise on a y-down screen).
    let v = if area > 0.0 { v } else { [v[0], v[2], v[1]] };
    let area = area.abs();
    let (w, h) = (view.width as f64, view.height as f64);
    // The whole pixels the bounding box touches along one axis, within [0, limit].
    let pixel_span = |coord: fn(&ScreenVertex) -> f64, limit: f64| {
        let lo = v.iter().map(coord).fold(f64::INFINITY, f64::min);
        let hi = v.iter().map(coord).fold(f64::NEG_INFINITY, f64::max);
        (lo.floor().max(0.0), hi.ceil().min(limit))
    };
    let (min_x, max_x) = pixel_span(|p| p.x, w);
    let (min_y, max_y) = pixel_span(|p| p.y, h);
    if min_x >= max_x || min_y >= max_y {
        return;
    }
    let edges = [(1, 2), (2, 0), (0, 1)]; // edge k is opposite vertex k
    let top_left = edges.map(|(a, b)| is_top_left(&v[a], &v[b]));
    for j in min_y as u32..max_y as u32 {
        let py = j as f64 + 0.5;
        for i in min_x as u32..max_x as u32 {
            let px = i as f64 + 0.5;
            let mut bary = [0.0; 3];
            let mut inside = true;
            for (k, &(a, b)) in edges.iter().enumerate() {
                let e = edge(&v[a], &v[b], px, py);
                if e < 0.0 || (e == 0.0 && !top_left[k]) {
                    inside = false;
                    break;
                }
                bary[k] = e / area;
            }
            if !inside {
                continue;
            }
            let z = bary[0] * v[0].z + bary[1] * v[1].z + bary[2] * v[2].z;
            let index = (j * view.width + i) as usize;
            if z >= target.depth[index] {
                continue;
            }
            let inv_w = bary[0] * v[0].inv_w + bary[1] * v[1].inv_w + bary[2] * v[2].inv_w;
            let world =
                (v[0].world_w * bary[0] + v[1].world_w * bary[1] + v[2].world_w * bary[2]) / inv_w;
            let colour =
                (v[0].colour_w * bary[0] + v[1].colour_w * bary[1] + v[2].colour_w * bary[2])
                    / inv_w;
            target.depth[index] = z;
            target.position[index] = Point3::from(world);
            target.colour[index] = [colour.x as f32, colour.y as f32, colour.z as f32];
            target.triangle[index] = id;
        }
    }
}

/// Draw one triangle, index `id` in the list drawn, into one view.
pub fn draw_triangle(triangle: &Triangle, id: u32, view: &View, target: &mut Target) {
    let mut poly: Vec<ClipVertex> = (0..3)
        .map(|k| {
            let p = triangle.positions[k];
            let c = triangle.colours[k];
            let rel = p - view.camera;
            ClipVertex {
                clip: view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0),
                world: p.coords,
                colour: Vector3::new(c[0] as f64, c[1] as f64, c[2] as f64),
            }
        })
        .collect();
    // Near (z ≥ −w) and far (z ≤ w) planes; x and y are bounded by the pixel loop.
    poly = clip_plane(&poly, |c| c.z + c.w);
    if poly.len() < 3 {
        return;
    }
    poly = clip_plane(&poly, |c| c.w - c.z);
    if poly.len() < 3 {
        return;
    }
    let (w, h) = (view.width as f64, view.height as f64);
    let screen: Vec<ScreenVertex> = poly
        .iter()
        .map(|v| {
            let inv_w = 1.0 / v.clip.w;
            ScreenVertex {
                x: (v.clip.x * inv_w + 1.0) * 0.5 * w,
                y: (1.0 - v.clip.y * inv_w) * 0.5 * h,
                z: v.clip.z * inv_w,
                inv_w,
                world_w: v.world * inv_w,
                colour_w: v.colour * inv_w,
            }
        })
        .collect();
    // The clipped polygon is convex: fan it out from its first vertex.
    for k in 1..screen.len() - 1 {
        draw_screen_triangle([screen[0], screen[k], screen[k + 1]], id, view, target);
    }
}
