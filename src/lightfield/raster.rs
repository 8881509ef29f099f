//! The z-buffered triangle rasterizer: one view at a time, into buffers the caller owns.
//!
//! Conventions. A view is a camera at `camera` (world frame) looking down −z, with an off-axis
//! projection `projection` (eq. 14, OpenGL clip space: a point is inside when
//! −w ≤ x, y, z ≤ w). Pixel (i, j) of a W×H image has its centre at NDC
//! x = (2i + 1)/W − 1, y = 1 − (2j + 1)/H: row 0 is the top (+y), as in an image.
//!
//! Triangles are clipped in homogeneous coordinates against the near and far planes
//! (Sutherland–Hodgman), so geometry behind the camera or outside the depth range is cut, not
//! wrapped. Coverage uses edge functions with the top-left fill rule: a pixel centre exactly on
//! an edge belongs to the triangle only if that edge is a top or a left edge, so two triangles
//! sharing an edge cover each pixel once. Attributes (world position, colour) are interpolated
//! perspective-correctly (linearly in screen space divided by w, then divided by the
//! interpolated 1/w). The depth test keeps the smallest NDC z. Both faces of a triangle render.

use nalgebra::{Matrix4, Point3, Vector3, Vector4};

use crate::scene::{PointSource, Rgb, Triangle};

mod plain;

/// One view to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Camera position, world frame.
    pub camera: Point3<f64>,
    /// Camera space (world translated to the camera) → clip space.
    pub projection: Matrix4<f64>,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

impl View {
    /// The unit direction, into the scene, of the ray from the camera through the centre of
    /// pixel (i, j): the projection (eq. 14's form) inverted at the pixel's NDC centre, where
    /// x_ndc = P₀₀·X/(−Z) − P₀₂ and likewise for y.
    pub fn pixel_ray(&self, i: u32, j: u32) -> Vector3<f64> {
        let p = &self.projection;
        let x = (2 * i + 1) as f64 / self.width as f64 - 1.0;
        let y = 1.0 - (2 * j + 1) as f64 / self.height as f64;
        Vector3::new(
            (x + p[(0, 2)]) / p[(0, 0)],
            (y + p[(1, 2)]) / p[(1, 1)],
            -1.0,
        )
        .normalize()
    }
}

/// One view's output buffers, `width × height` each, row-major from the top row.
pub struct Target<'a> {
    /// NDC depth of the nearest surface; `f64::INFINITY` where nothing was drawn.
    pub depth: &'a mut [f64],
    /// Its colour.
    pub colour: &'a mut [Rgb],
    /// Its world position, metres.
    pub position: &'a mut [Point3<f64>],
    /// Which triangle it lies on (its index in the list drawn); `u32::MAX` where empty.
    pub triangle: &'a mut [u32],
}

/// A clip-space vertex with the attributes carried through clipping.
#[derive(Debug, Clone, Copy)]
struct ClipVertex {
    clip: Vector4<f64>,
    world: Vector3<f64>,
    colour: Vector3<f64>,
}

impl ClipVertex {
    fn lerp(&self, other: &ClipVertex, t: f64) -> ClipVertex {
        ClipVertex {
            clip: self.clip + (other.clip - self.clip) * t,
            world: self.world + (other.world - self.world) * t,
            colour: self.colour + (other.colour - self.colour) * t,
        }
    }
}

/// The most corners a triangle keeps after clipping at two planes: a plane adds one corner per
/// sign change of its distance around the polygon, at most two for the triangle (4 corners) and,
/// should rounding make the four alternate in sign, four for the second plane (6).
const MAX_CLIPPED: usize = 6;

/// A convex polygon of clip-space vertices, on the stack: clipping allocates nothing.
#[derive(Debug, Clone, Copy)]
struct Polygon {
    vertices: [ClipVertex; MAX_CLIPPED],
    len: usize,
}

impl Polygon {
    fn triangle(corners: [ClipVertex; 3]) -> Polygon {
        let mut vertices = [corners[0]; MAX_CLIPPED];
        vertices[..3].copy_from_slice(&corners);
        Polygon { vertices, len: 3 }
    }

    fn as_slice(&self) -> &[ClipVertex] {
        &self.vertices[..self.len]
    }

    fn push(&mut self, v: ClipVertex) {
        self.vertices[self.len] = v;
        self.len += 1;
    }
}

/// Clip a polygon against one plane `d(v) ≥ 0` (Sutherland–Hodgman).
fn clip_plane(poly: &Polygon, d: impl Fn(&Vector4<f64>) -> f64) -> Polygon {
    let mut out = Polygon {
        vertices: poly.vertices,
        len: 0,
    };
    let poly = poly.as_slice();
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

/// A screen-space vertex: pixel coordinates, NDC depth, and attributes divided by w.
#[derive(Debug, Clone, Copy)]
struct ScreenVertex {
    x: f64,
    y: f64,
    z: f64,
    inv_w: f64,
    world_w: Vector3<f64>,
    colour_w: Vector3<f64>,
}

/// Whether the edge a → b is a top or a left edge of a triangle whose vertices run clockwise
/// on screen (y down), so that its interior has positive edge functions.
fn is_top_left(a: &ScreenVertex, b: &ScreenVertex) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    (dy == 0.0 && dx > 0.0) || dy < 0.0
}

fn edge(a: &ScreenVertex, b: &ScreenVertex, px: f64, py: f64) -> f64 {
    (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)
}

fn draw_screen_triangle(v: [ScreenVertex; 3], id: u32, view: &View, target: &mut Target) {
    let area = edge(&v[0], &v[1], v[2].x, v[2].y);
    if area == 0.0 || !area.is_finite() {
        return; // degenerate on screen: covers no pixel centre
    }
    // Orient so that the interior has positive edge functions (clockwise on a y-down screen).
    let v = if area > 0.0 { v } else { [v[0], v[2], v[1]] };
    let area = area.abs();
    // The whole pixels the bounding box touches along one axis, within [0, limit]: floor(lo)
    // to ceil(hi), in integers (f64::floor and ceil are library calls on baseline x86-64).
    let pixel_span = |coord: fn(&ScreenVertex) -> f64, limit: u32| {
        let lo = v.iter().map(coord).fold(f64::INFINITY, f64::min);
        let hi = v.iter().map(coord).fold(f64::NEG_INFINITY, f64::max);
        let first = if lo > 0.0 { lo as u32 } else { 0 };
        let end = if hi > 0.0 {
            let t = hi as u32;
            if (t as f64) < hi {
                t.saturating_add(1)
            } else {
                t
            }
        } else {
            0
        };
        (first, end.min(limit))
    };
    let (min_x, max_x) = pixel_span(|p| p.x, view.width);
    let (min_y, max_y) = pixel_span(|p| p.y, view.height);
    if min_x >= max_x || min_y >= max_y {
        return;
    }
    let edges = [(1, 2), (2, 0), (0, 1)]; // edge k is opposite vertex k
    // A pixel centre on edge k is outside unless the edge is a top or a left one.
    let strict = edges.map(|(a, b)| !is_top_left(&v[a], &v[b]));
    // Edge k at (px, py) is `row[k] − slope[k]·(px − x0[k])`, the same operations as
    // [`edge`], so the same values. Along a row it is monotone in px and crosses zero near
    // root = x0 + row/slope: an edge with slope < 0 admits only pixel centres past its root, one
    // with slope > 0 only those before it, one with slope 0 all or none. The row's window is
    // where all three may admit, widened by `margin`, far above the rounding of either the
    // edge function or the root (some ulps of the largest coordinate); inside it the exact
    // test decides, outside it no pixel centre is admitted.
    let slope = edges.map(|(a, b)| v[b].y - v[a].y);
    let x0 = edges.map(|(a, _)| v[a].x);
    let inv_slope = slope.map(|s| 1.0 / s);
    let size = (view.width + view.height) as f64;
    let scale = v.iter().fold(size, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    let margin = 1e-3 + 1e-12 * scale;
    for j in min_y..max_y {
        let py = j as f64 + 0.5;
        let row = edges.map(|(a, b)| (v[b].x - v[a].x) * (py - v[a].y));
        let (mut lo, mut hi, mut none) = (f64::NEG_INFINITY, f64::INFINITY, false);
        for k in 0..3 {
            let root = x0[k] + row[k] * inv_slope[k];
            if slope[k] < 0.0 {
                lo = lo.max(root - margin);
            } else if slope[k] > 0.0 {
                hi = hi.min(root + margin);
            } else {
                none |= row[k] < 0.0 || (row[k] == 0.0 && strict[k]);
            }
        }
        if none {
            continue;
        }
        // Pixel i's centre is i + 0.5: the window holds i from ⌈lo − 0.5⌉ to ⌊hi − 0.5⌋.
        let first = ceil_within(lo - 0.5, min_x, max_x);
        let end = floor_within(hi + 0.5, first, max_x);
        let mut px = first as f64 + 0.5; // exact: whole numbers and a half
        for i in first..end {
            let e: [f64; 3] = std::array::from_fn(|k| row[k] - slope[k] * (px - x0[k]));
            px += 1.0;
            let rejects = |k: usize| e[k] < 0.0 || (e[k] == 0.0 && strict[k]);
            if rejects(0) || rejects(1) || rejects(2) {
                continue;
            }
            let bary = e.map(|e| e / area);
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

/// The least whole number at least `x`, within `lo..=hi` (`lo` for NaN).
fn ceil_within(x: f64, lo: u32, hi: u32) -> u32 {
    if x.is_nan() || x <= lo as f64 {
        lo
    } else if x >= hi as f64 {
        hi
    } else {
        let t = x as u32;
        if (t as f64) < x { t + 1 } else { t }
    }
}

/// The greatest whole number at most `x`, within `lo..=hi` (`lo` for NaN).
fn floor_within(x: f64, lo: u32, hi: u32) -> u32 {
    if x.is_nan() || x <= lo as f64 {
        lo
    } else if x >= hi as f64 {
        hi
    } else {
        x as u32
    }
}

/// The corners of a triangle in one view's clip space.
fn clip_positions(triangle: &Triangle, view: &View) -> [Vector4<f64>; 3] {
    triangle.positions.map(|p| {
        let rel = p - view.camera;
        view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0)
    })
}

/// The corners of a triangle in clip space (`clip`, [`clip_positions`]) with the attributes
/// clipping carries.
fn clip_corners(triangle: &Triangle, clip: [Vector4<f64>; 3]) -> [ClipVertex; 3] {
    std::array::from_fn(|k| {
        let c = triangle.colours[k];
        ClipVertex {
            clip: clip[k],
            world: triangle.positions[k].coords,
            colour: Vector3::new(c[0] as f64, c[1] as f64, c[2] as f64),
        }
    })
}

/// The relative margin of the side tests in [`outside_frustum`]: far above the rounding of
/// clipping's interpolation (~1e-16), far below any triangle that reaches a pixel.
const SIDE_MARGIN: f64 = 1e-9;

/// Whether a triangle with these clip-space corners covers no pixel of the view because all
/// of them lie beyond one plane of the frustum. Near (z < −w) and far (z > w): the test
/// clipping applies, so the triangle is cut to nothing there exactly. Sides (x > w, x < −w,
/// y > w, y < −w): the clipped polygon's corners are interpolated from these, so they stay
/// beyond the side and on screen every one lies outside the image, where no pixel centre
/// is; a relative margin keeps rounding from bringing one back.
fn outside_frustum(corners: &[Vector4<f64>; 3]) -> bool {
    fn side(s: f64, w: f64) -> bool {
        s - w > SIDE_MARGIN * (s.abs() + w.abs())
    }
    let all = |beyond: fn(&Vector4<f64>) -> bool| corners.iter().all(beyond);
    all(|c| c.z + c.w < 0.0)
        || all(|c| c.w - c.z < 0.0)
        || all(|c| side(c.x, c.w))
        || all(|c| side(-c.x, c.w))
        || all(|c| side(c.y, c.w))
        || all(|c| side(-c.y, c.w))
}

/// Draw one triangle, index `id` in the list drawn, into one view.
pub fn draw_triangle(triangle: &Triangle, id: u32, view: &View, target: &mut Target) {
    let clip = clip_positions(triangle, view);
    draw_clipped(clip_corners(triangle, clip), id, view, target);
}

/// Clip a triangle given by its clip-space corners at the near and far planes and draw it.
fn draw_clipped(corners: [ClipVertex; 3], id: u32, view: &View, target: &mut Target) {
    let (w, h) = (view.width as f64, view.height as f64);
    let screen = |v: &ClipVertex| {
        let inv_w = 1.0 / v.clip.w;
        ScreenVertex {
            x: (v.clip.x * inv_w + 1.0) * 0.5 * w,
            y: (1.0 - v.clip.y * inv_w) * 0.5 * h,
            z: v.clip.z * inv_w,
            inv_w,
            world_w: v.world * inv_w,
            colour_w: v.colour * inv_w,
        }
    };
    let within_depth = |v: &ClipVertex| v.clip.z + v.clip.w >= 0.0 && v.clip.w - v.clip.z >= 0.0;
    if corners.iter().all(within_depth) {
        // Clipping would return the corners as they are.
        draw_screen_triangle(corners.map(|v| screen(&v)), id, view, target);
        return;
    }
    // Near (z ≥ −w) and far (z ≤ w) planes; x and y are bounded by the pixel loop.
    let mut poly = clip_plane(&Polygon::triangle(corners), |c| c.z + c.w);
    if poly.len < 3 {
        return;
    }
    poly = clip_plane(&poly, |c| c.w - c.z);
    if poly.len < 3 {
        return;
    }
    let screen = poly.vertices.map(|v| screen(&v));
    // The clipped polygon is convex: fan it out from its first vertex.
    for k in 1..poly.len - 1 {
        draw_screen_triangle([screen[0], screen[k], screen[k + 1]], id, view, target);
    }
}

/// Draw a point source, id `id`, into the one pixel whose area holds its projection, at its
/// exact position (not the pixel centre's): point-based scenes keep their exact geometry.
pub fn draw_point(point: &PointSource, id: u32, view: &View, target: &mut Target) {
    let rel = point.position - view.camera;
    let clip = view.projection * Vector4::new(rel.x, rel.y, rel.z, 1.0);
    if clip.w <= 0.0 {
        return;
    }
    let ndc = clip.xyz() / clip.w;
    if !(ndc.x.abs() < 1.0 && ndc.y.abs() < 1.0 && ndc.z.abs() <= 1.0) {
        return;
    }
    let i = (((ndc.x + 1.0) * 0.5 * view.width as f64) as u32).min(view.width - 1);
    let j = (((1.0 - ndc.y) * 0.5 * view.height as f64) as u32).min(view.height - 1);
    let index = (j * view.width + i) as usize;
    if ndc.z < target.depth[index] {
        target.depth[index] = ndc.z;
        target.position[index] = point.position;
        target.colour[index] = point.colour;
        target.triangle[index] = id;
    }
}

/// Draw every triangle into one view whose buffers start cleared, skipping those wholly
/// outside the view's frustum ([`outside_frustum`]): the same pixels as [`draw_unculled`].
pub fn draw(triangles: &[Triangle], view: &View, target: &mut Target) {
    for (id, t) in triangles.iter().enumerate() {
        let clip = clip_positions(t, view);
        if !outside_frustum(&clip) {
            draw_clipped(clip_corners(t, clip), id as u32, view, target);
        }
    }
}

/// Draw every triangle into one view whose buffers start cleared by the plain twin of
/// [`draw`] (the `plain` module): each clipped into vectors and every pixel of its bounding box tested,
/// whether it reaches the view or not.
pub fn draw_unculled(triangles: &[Triangle], view: &View, target: &mut Target) {
    for (id, t) in triangles.iter().enumerate() {
        plain::draw_triangle(t, id as u32, view, target);
    }
}

/// Clear a view's buffers.
pub fn clear(target: &mut Target) {
    target.depth.fill(f64::INFINITY);
    target.colour.fill([0.0; 3]);
    target.position.fill(Point3::origin());
    target.triangle.fill(u32::MAX);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::display::layout::projection;
    use nalgebra::Vector2;

    /// A camera at the origin looking down −z through a 2×2 window at distance 1 (a 90° square
    /// frustum), near 1, far 10.
    fn view(n: u32) -> View {
        View {
            camera: Point3::origin(),
            projection: projection(Vector2::new(2.0, 2.0), 1.0, Vector2::zeros(), 1.0, 10.0),
            width: n,
            height: n,
        }
    }

    struct Buffers {
        depth: Vec<f64>,
        colour: Vec<Rgb>,
        position: Vec<Point3<f64>>,
        triangle: Vec<u32>,
    }

    impl Buffers {
        fn new(n: usize) -> Self {
            Buffers {
                depth: vec![f64::INFINITY; n],
                colour: vec![[0.0; 3]; n],
                position: vec![Point3::origin(); n],
                triangle: vec![u32::MAX; n],
            }
        }
        fn target(&mut self) -> Target<'_> {
            Target {
                depth: &mut self.depth,
                colour: &mut self.colour,
                position: &mut self.position,
                triangle: &mut self.triangle,
            }
        }
        fn covered(&self) -> usize {
            self.depth.iter().filter(|d| d.is_finite()).count()
        }
    }

    fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3], colour: Rgb) -> Triangle {
        Triangle {
            positions: [Point3::from(a), Point3::from(b), Point3::from(c)],
            colours: [colour; 3],
            id: (0, 0),
        }
    }

    /// Two triangles sharing a diagonal of a square cover each pixel inside it exactly once,
    /// with no crack: the coverage count equals the square's pixel area.
    #[test]
    fn shared_edges_have_no_cracks_and_no_double_hits() {
        let n = 64;
        let v = view(n);
        // A square at z = −2 from x, y = −1 to 1 spans NDC −0.5..0.5: 32×32 pixels.
        let (a, b, c, d) = (
            [-1.0, -1.0, -2.0],
            [1.0, -1.0, -2.0],
            [1.0, 1.0, -2.0],
            [-1.0, 1.0, -2.0],
        );
        let mut hits = vec![0u32; (n * n) as usize];
        for t in [tri(a, b, c, [1.0; 3]), tri(a, c, d, [1.0; 3])] {
            let mut buf = Buffers::new((n * n) as usize);
            draw_triangle(&t, 0, &v, &mut buf.target());
            for (h, d) in hits.iter_mut().zip(&buf.depth) {
                *h += d.is_finite() as u32;
            }
        }
        assert_eq!(hits.iter().filter(|&&h| h == 1).count(), 32 * 32);
        assert!(hits.iter().all(|&h| h <= 1), "a pixel was hit twice");
    }

    /// The nearer of two overlapping triangles wins, whatever the drawing order.
    #[test]
    fn the_nearer_surface_wins() {
        let near = tri(
            [-1.0, -1.0, -2.0],
            [1.0, -1.0, -2.0],
            [0.0, 1.0, -2.0],
            [1.0, 0.0, 0.0],
        );
        let far = tri(
            [-3.0, -3.0, -5.0],
            [3.0, -3.0, -5.0],
            [0.0, 3.0, -5.0],
            [0.0, 0.0, 1.0],
        );
        for order in [[near, far], [far, near]] {
            let mut buf = Buffers::new(32 * 32);
            draw(&order, &view(32), &mut buf.target());
            let centre = 16 * 32 + 16;
            assert_eq!(buf.colour[centre], [1.0, 0.0, 0.0]);
            assert!((buf.position[centre].z + 2.0).abs() < 1e-12);
        }
    }

    /// Perspective-correct interpolation: on a plane tilted in depth, the stored position of
    /// each pixel lies on the camera ray through the pixel centre and on the plane.
    #[test]
    fn positions_are_perspective_correct() {
        let n = 40;
        let t = tri(
            [-4.0, -4.0, -2.0],
            [4.0, -4.0, -8.0],
            [0.0, 6.0, -5.0],
            [0.5; 3],
        );
        let mut buf = Buffers::new((n * n) as usize);
        draw_triangle(&t, 0, &view(n), &mut buf.target());
        let normal = (t.positions[1] - t.positions[0]).cross(&(t.positions[2] - t.positions[0]));
        let mut checked = 0;
        for j in 0..n {
            for i in 0..n {
                let k = (j * n + i) as usize;
                if !buf.depth[k].is_finite() {
                    continue;
                }
                let p = buf.position[k];
                // On the plane.
                assert!((p - t.positions[0]).dot(&normal).abs() < 1e-9 * normal.norm());
                // On the ray through the pixel centre: x/−z and y/−z are the NDC coordinates.
                let ndc_x = (2.0 * i as f64 + 1.0) / n as f64 - 1.0;
                let ndc_y = 1.0 - (2.0 * j as f64 + 1.0) / n as f64;
                assert!((p.x / -p.z - ndc_x).abs() < 1e-9 && (p.y / -p.z - ndc_y).abs() < 1e-9);
                checked += 1;
            }
        }
        assert!(checked > 100);
    }

    /// A triangle partly behind the camera is clipped at the near plane, not wrapped around;
    /// one wholly behind draws nothing; degenerate and inverted ones are handled.
    #[test]
    fn behind_degenerate_and_inverted_triangles() {
        let n = 32;
        let draw = |[a, b, c]: [[f64; 3]; 3], buf: &mut Buffers| {
            draw_triangle(&tri(a, b, c, [1.0; 3]), 0, &view(n), &mut buf.target());
        };
        let mut buf = Buffers::new((n * n) as usize);
        for (corners, what) in [
            (
                [[0.0, 0.0, 3.0], [1.0, 0.0, 4.0], [0.0, 1.0, 5.0]],
                "wholly behind the camera",
            ),
            (
                [[0.0, 0.0, -2.0], [1.0, 0.0, -2.0], [2.0, 0.0, -2.0]],
                "collinear",
            ),
            (
                [[1.0, 1.0, -2.0], [1.0, 1.0, -2.0], [1.0, 1.0, -2.0]],
                "a point",
            ),
        ] {
            draw(corners, &mut buf);
            assert_eq!(buf.covered(), 0, "{what}");
        }
        // Crossing the camera plane: only the part beyond the near plane (z ≤ −1) is drawn,
        // and every stored position respects it.
        draw(
            [[-0.5, -0.5, 2.0], [0.5, -0.5, 2.0], [0.0, 0.5, -6.0]],
            &mut buf,
        );
        let covered = buf.covered();
        assert!(covered > 0);
        assert!(
            buf.position
                .iter()
                .zip(&buf.depth)
                .filter(|(_, d)| d.is_finite())
                .all(|(p, _)| p.z <= -1.0 + 1e-9)
        );
        // The same triangle wound the other way covers the same pixels.
        let mut other = Buffers::new((n * n) as usize);
        draw(
            [[0.5, -0.5, 2.0], [-0.5, -0.5, 2.0], [0.0, 0.5, -6.0]],
            &mut other,
        );
        for (a, b) in other.depth.iter().zip(&buf.depth) {
            assert_eq!(a.is_finite(), b.is_finite());
            assert!(!a.is_finite() || (a - b).abs() < 1e-12);
        }
    }

    /// A pixel's ray, projected back, lands on the pixel's centre: also for an off-axis
    /// frustum.
    #[test]
    fn a_pixel_ray_projects_to_its_pixel_centre() {
        let v = View {
            camera: Point3::new(0.3, -0.2, 0.0),
            projection: projection(
                Vector2::new(0.2, 0.1),
                1.0,
                Vector2::new(0.05, -0.02),
                1.0,
                10.0,
            ),
            width: 7,
            height: 5,
        };
        for (i, j) in [(0, 0), (3, 2), (6, 4), (1, 3)] {
            let d = v.pixel_ray(i, j);
            assert!((d.norm() - 1.0).abs() < 1e-12);
            let clip = v.projection * Vector4::new(3.0 * d.x, 3.0 * d.y, 3.0 * d.z, 1.0);
            let (x, y) = (clip.x / clip.w, clip.y / clip.w);
            let (pi, pj) = ((x + 1.0) * 0.5 * 7.0, (1.0 - y) * 0.5 * 5.0);
            assert!((pi - (i as f64 + 0.5)).abs() < 1e-9 && (pj - (j as f64 + 0.5)).abs() < 1e-9);
        }
    }

    /// The culled renderer draws bit for bit what the plain unculled twin draws (clipping into
    /// vectors, scanning whole bounding boxes), on triangles wholly
    /// inside the frustum, wholly beyond each of its six planes, straddling each plane, crossing
    /// the camera plane, and large ones whose corners lie beyond different planes while they
    /// cover the view; for an on-axis and an off-axis view. The scene is built so that some
    /// triangles are culled and some that straddle a side are drawn: culling too much (a side
    /// bound moved inside the frustum) changes the image.
    #[test]
    fn culling_draws_exactly_what_the_unculled_path_draws() {
        let off_axis = View {
            camera: Point3::new(0.3, -0.2, 0.1),
            projection: projection(
                Vector2::new(1.2, 0.8),
                1.0,
                Vector2::new(0.3, -0.1),
                1.0,
                10.0,
            ),
            width: 37,
            height: 29,
        };
        // A small LCG: the scene repeats exactly, and the test needs no dependency.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = |lo: f64, hi: f64| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            lo + (hi - lo) * ((state >> 11) as f64 / (1u64 << 53) as f64)
        };
        // Small triangles about centres spread beyond the frustum on every side (x, y to 1.5
        // times the half-width at their depth, z from behind the camera to beyond the far
        // plane), so that they fall inside, outside and across every plane.
        let mut triangles = Vec::new();
        for _ in 0..3000 {
            let z = uniform(-11.0, 0.5);
            let reach = 1.5 * z.abs().max(0.5);
            let centre = [uniform(-reach, reach), uniform(-reach, reach), z];
            let size = uniform(0.02, 0.6) * z.abs().max(0.5);
            let corner = |u: f64, v: f64, w: f64| {
                [
                    centre[0] + size * u,
                    centre[1] + size * v,
                    centre[2] + size * w,
                ]
            };
            let (a, b, c) = (
                corner(uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-0.5, 0.5)),
                corner(uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-0.5, 0.5)),
                corner(uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-0.5, 0.5)),
            );
            let colour = [uniform(0.0, 1.0) as f32, 0.5, uniform(0.0, 1.0) as f32];
            triangles.push(tri(a, b, c, colour));
        }
        // Large ones: corners beyond the left, right and top planes around the view, one
        // across the camera plane, and one with a corner behind the camera.
        triangles.push(tri(
            [-40.0, -20.0, -5.0],
            [40.0, -20.0, -5.0],
            [0.0, 40.0, -5.0],
            [0.2; 3],
        ));
        triangles.push(tri(
            [-3.0, -3.0, 4.0],
            [3.0, -3.0, 4.0],
            [0.0, 3.0, -9.0],
            [0.7; 3],
        ));
        for v in [view(48), off_axis] {
            let n = (v.width * v.height) as usize;
            let culled = triangles
                .iter()
                .filter(|t| outside_frustum(&clip_positions(t, &v)))
                .count();
            let (mut fast, mut plain) = (Buffers::new(n), Buffers::new(n));
            draw(&triangles, &v, &mut fast.target());
            draw_unculled(&triangles, &v, &mut plain.target());
            // Drawn triangles that reach beyond a side: those culling must not drop.
            let straddling = triangles
                .iter()
                .enumerate()
                .filter(|&(id, t)| {
                    let beyond = clip_positions(t, &v)
                        .iter()
                        .any(|c| c.x.abs() > c.w || c.y.abs() > c.w);
                    beyond && plain.triangle.contains(&(id as u32))
                })
                .count();
            assert!(
                culled > 300 && straddling > 20,
                "{culled} culled, {straddling} straddling drawn: the scene tests too little"
            );
            assert!(
                plain.covered() > n / 4,
                "{} of {n} covered",
                plain.covered()
            );
            let bits = |b: &Buffers| {
                let depth: Vec<u64> = b.depth.iter().map(|d| d.to_bits()).collect();
                let colour: Vec<[u32; 3]> = b.colour.iter().map(|c| c.map(f32::to_bits)).collect();
                let position: Vec<[u64; 3]> = b
                    .position
                    .iter()
                    .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                    .collect();
                (depth, colour, position, b.triangle.clone())
            };
            assert!(
                bits(&fast) == bits(&plain),
                "culled and unculled images differ"
            );
        }
    }

    /// Geometry beyond the far plane is cut.
    #[test]
    fn the_far_plane_clips() {
        let n = 16;
        let mut buf = Buffers::new((n * n) as usize);
        draw_triangle(
            &tri(
                [-50.0, -50.0, -20.0],
                [50.0, -50.0, -20.0],
                [0.0, 50.0, -20.0],
                [1.0; 3],
            ),
            0,
            &view(n),
            &mut buf.target(),
        );
        assert_eq!(buf.covered(), 0);
    }
}
