//! Contour lines of a gridded field by marching squares, joined into polylines.
//!
//! The field is sampled at nodes (`xs[i]`, `ys[j]`) with value `z[j][i]`; a cell with a
//! missing corner has no contour. Crossings are interpolated linearly along cell edges, in
//! whatever coordinates `xs` and `ys` are given (the caller passes pixel positions, so that
//! log axes interpolate in log space). A corner at or above the level counts as above;
//! saddles are resolved by the mean of the four corners.

use std::collections::HashMap;

/// A contour polyline; `closed` when it returns to its start (its first point is not
/// repeated at the end).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Polyline {
    /// Points in order.
    pub points: Vec<(f64, f64)>,
    /// Whether the last point joins the first.
    pub closed: bool,
}

impl Polyline {
    /// Length along the points (including the closing segment when closed).
    pub fn length(&self) -> f64 {
        let mut total: f64 = self.points.windows(2).map(|w| distance(w[0], w[1])).sum();
        if self.closed && self.points.len() > 2 {
            total += distance(self.points[self.points.len() - 1], self.points[0]);
        }
        total
    }

    /// The point at `fraction` (0..=1) of the length, and the direction there (radians).
    pub fn point_at(&self, fraction: f64) -> Option<((f64, f64), f64)> {
        let mut pts = self.points.clone();
        if self.closed && pts.len() > 2 {
            pts.push(pts[0]);
        }
        let target = self.length() * fraction.clamp(0.0, 1.0);
        let mut walked = 0.0;
        for w in pts.windows(2) {
            let d = distance(w[0], w[1]);
            if d > 0.0 && walked + d >= target {
                let t = (target - walked) / d;
                let p = (
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                );
                return Some((p, (w[1].1 - w[0].1).atan2(w[1].0 - w[0].0)));
            }
            walked += d;
        }
        None
    }
}

fn distance(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// An edge of the node grid: horizontal from node (i, j) to (i + 1, j), or vertical from
/// (i, j) to (i, j + 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Edge {
    Horizontal(usize, usize),
    Vertical(usize, usize),
}

/// One marching-squares segment: the two edges it joins and its end points.
#[derive(Debug, Clone, Copy)]
struct Segment {
    edges: [Edge; 2],
    points: [(f64, f64); 2],
}

/// The segments of the `level` contour, each crossing one cell, unjoined.
fn segments(xs: &[f64], ys: &[f64], z: &[Vec<Option<f64>>], level: f64) -> Vec<Segment> {
    let mut out = Vec::new();
    if xs.len() < 2 || ys.len() < 2 {
        return out;
    }
    let value = |i: usize, j: usize| z[j][i].filter(|v| v.is_finite());
    let crossing = |edge: Edge| -> (f64, f64) {
        let ((i0, j0), (i1, j1)) = match edge {
            Edge::Horizontal(i, j) => ((i, j), (i + 1, j)),
            Edge::Vertical(i, j) => ((i, j), (i, j + 1)),
        };
        // Both corners exist when a segment ends on this edge.
        let (za, zb) = (value(i0, j0).unwrap_or(0.0), value(i1, j1).unwrap_or(0.0));
        let t = if za == zb {
            0.5
        } else {
            ((level - za) / (zb - za)).clamp(0.0, 1.0)
        };
        (
            xs[i0] + t * (xs[i1] - xs[i0]),
            ys[j0] + t * (ys[j1] - ys[j0]),
        )
    };
    for j in 0..ys.len() - 1 {
        for i in 0..xs.len() - 1 {
            let (Some(bl), Some(br), Some(tr), Some(tl)) = (
                value(i, j),
                value(i + 1, j),
                value(i + 1, j + 1),
                value(i, j + 1),
            ) else {
                continue;
            };
            let case = usize::from(bl >= level)
                | usize::from(br >= level) << 1
                | usize::from(tr >= level) << 2
                | usize::from(tl >= level) << 3;
            let bottom = Edge::Horizontal(i, j);
            let top = Edge::Horizontal(i, j + 1);
            let left = Edge::Vertical(i, j);
            let right = Edge::Vertical(i + 1, j);
            let centre_above = (bl + br + tr + tl) / 4.0 >= level;
            let pairs: &[(Edge, Edge)] = match case {
                0 | 15 => &[],
                1 | 14 => &[(left, bottom)],
                2 | 13 => &[(bottom, right)],
                3 | 12 => &[(left, right)],
                4 | 11 => &[(right, top)],
                6 | 9 => &[(bottom, top)],
                7 | 8 => &[(left, top)],
                // bl and tr above: joined through the centre, or two separate corners.
                5 if centre_above => &[(bottom, right), (left, top)],
                5 => &[(left, bottom), (right, top)],
                // br and tl above.
                10 if centre_above => &[(left, bottom), (right, top)],
                10 => &[(bottom, right), (left, top)],
                _ => unreachable!("a four-bit case"),
            };
            for &(a, b) in pairs {
                out.push(Segment {
                    edges: [a, b],
                    points: [crossing(a), crossing(b)],
                });
            }
        }
    }
    out
}

/// The `level` contour of `z` over the nodes `xs` × `ys`, as polylines.
pub(crate) fn contour(xs: &[f64], ys: &[f64], z: &[Vec<Option<f64>>], level: f64) -> Vec<Polyline> {
    let segs = segments(xs, ys, z, level);
    // Each interior edge is shared by at most two segments (one per adjacent cell).
    let mut by_edge: HashMap<Edge, Vec<usize>> = HashMap::with_capacity(segs.len() * 2);
    for (k, s) in segs.iter().enumerate() {
        for e in s.edges {
            by_edge.entry(e).or_default().push(k);
        }
    }
    let mut used = vec![false; segs.len()];
    let mut lines = Vec::new();
    let other = |k: usize, e: Edge| -> Option<usize> {
        by_edge
            .get(&e)
            .and_then(|ks| ks.iter().copied().find(|&m| m != k))
    };
    // From segment `start` across `edge`, segment to segment until the line ends, meets a
    // segment already used, or comes back to `start`: the far point of each segment crossed
    // (each marked used), and whether it came back (a closed line).
    let walk = |used: &mut [bool], start: usize, mut edge: Edge| -> (Vec<(f64, f64)>, bool) {
        let mut points = Vec::new();
        let mut current = start;
        while let Some(next) = other(current, edge) {
            if next == start {
                return (points, true);
            }
            if used[next] {
                break;
            }
            used[next] = true;
            let s = segs[next];
            let (far_edge, far_point) = if s.edges[0] == edge {
                (s.edges[1], s.points[1])
            } else {
                (s.edges[0], s.points[0])
            };
            points.push(far_point);
            edge = far_edge;
            current = next;
        }
        (points, false)
    };
    for start in 0..segs.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        // Walk forward from the segment's second edge, then backward from its first.
        let mut forward = vec![segs[start].points[0], segs[start].points[1]];
        let (ahead, closed) = walk(&mut used, start, segs[start].edges[1]);
        forward.extend(ahead);
        if closed {
            forward.pop();
            lines.push(Polyline {
                points: forward,
                closed: true,
            });
            continue;
        }
        // Backward, coming back to `start` just ends the walk (it is used).
        let (mut backward, _) = walk(&mut used, start, segs[start].edges[0]);
        backward.reverse();
        backward.extend(forward);
        lines.push(Polyline {
            points: backward,
            closed: false,
        });
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n)
            .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
            .collect()
    }

    fn field(xs: &[f64], ys: &[f64], f: impl Fn(f64, f64) -> f64) -> Vec<Vec<Option<f64>>> {
        ys.iter()
            .map(|&y| xs.iter().map(|&x| Some(f(x, y))).collect())
            .collect()
    }

    /// A linear field is interpolated exactly: every contour point lies on the level line.
    #[test]
    fn a_plane_gives_exact_straight_contours() {
        let xs = grid(21, 0.0, 10.0);
        let ys = grid(17, -3.0, 5.0);
        let z = field(&xs, &ys, |x, y| 2.0 * x + y);
        for level in [1.0, 7.3, 18.0] {
            let lines = contour(&xs, &ys, &z, level);
            assert_eq!(lines.len(), 1, "level {level}");
            assert!(!lines[0].closed);
            for &(x, y) in &lines[0].points {
                assert!((2.0 * x + y - level).abs() < 1e-9, "({x}, {y}) at {level}");
            }
        }
    }

    /// A cone's contour is one closed ring of the right radius, to within the grid spacing.
    #[test]
    fn a_cone_gives_one_closed_ring() {
        let xs = grid(41, -2.0, 2.0);
        let ys = grid(41, -2.0, 2.0);
        let z = field(&xs, &ys, |x, y| x.hypot(y));
        let lines = contour(&xs, &ys, &z, 1.0);
        assert_eq!(lines.len(), 1);
        assert!(lines[0].closed);
        for &(x, y) in &lines[0].points {
            // Linear interpolation of a cone along an edge errs by less than a spacing.
            assert!((x.hypot(y) - 1.0).abs() < 0.1, "({x}, {y})");
        }
        let circumference = lines[0].length();
        assert!((circumference - std::f64::consts::TAU).abs() < 0.1);
    }

    /// Missing cells stop the contour; levels outside the field give nothing.
    #[test]
    fn missing_cells_and_far_levels() {
        let xs = grid(11, 0.0, 10.0);
        let ys = grid(11, 0.0, 10.0);
        let mut z = field(&xs, &ys, |x, _| x);
        for row in z.iter_mut() {
            row[5] = None;
        }
        let lines = contour(&xs, &ys, &z, 5.0);
        assert!(lines.is_empty(), "{lines:?}");
        let lines = contour(&xs, &ys, &z, 2.5);
        assert_eq!(lines.len(), 1);
        assert!(contour(&xs, &ys, &z, 99.0).is_empty());
    }

    /// Each segment's end points interpolate the level on their edge (the naive check).
    #[test]
    fn segment_points_sit_on_their_edges_at_the_level() {
        let xs = grid(13, 0.0, 1.0);
        let ys = grid(9, 0.0, 1.0);
        let f = |x: f64, y: f64| (6.0 * x).sin() * (5.0 * y).cos();
        let z = field(&xs, &ys, f);
        let level = 0.2;
        let segs = segments(&xs, &ys, &z, level);
        assert!(!segs.is_empty());
        for s in &segs {
            for (edge, p) in s.edges.iter().zip(s.points) {
                let ((i0, j0), (i1, j1)) = match *edge {
                    Edge::Horizontal(i, j) => ((i, j), (i + 1, j)),
                    Edge::Vertical(i, j) => ((i, j), (i, j + 1)),
                };
                let (za, zb) = (f(xs[i0], ys[j0]), f(xs[i1], ys[j1]));
                assert!((za >= level) != (zb >= level), "edge does not cross");
                let span = (xs[i1] - xs[i0]) + (ys[j1] - ys[j0]);
                let t = ((p.0 - xs[i0]) + (p.1 - ys[j0])) / span;
                assert!((za + t * (zb - za) - level).abs() < 1e-9);
            }
        }
        // Joining keeps every segment: the polylines have one point more than their
        // segments when open, as many when closed.
        let lines = contour(&xs, &ys, &z, level);
        let points: usize = lines
            .iter()
            .map(|l| l.points.len() - usize::from(!l.closed))
            .sum();
        assert_eq!(points, segs.len());
    }
}
