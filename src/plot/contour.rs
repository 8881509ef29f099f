//! Contour lines of a gridded field by marching squares, joined into polylines.
//!
//! The field is sampled at nodes (`xs[i]`, `ys[j]`) with value `z[j][i]`; a cell with a
//! missing corner has no contour. Crossings are interpolated linearly along cell edges, in
//! whatever coordinates `xs` and `ys` are given (the caller passes pixel positions, so that
//! log axes interpolate in log space). A corner at or above the level counts as above;
//! saddles are resolved by the mean of the four corners.

use std::collections::HashMap;

/// A contour polyline; `closed` when it returns to its start (the first point is not
/// repeated at the end).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Polyline {
    pub points: Vec<(f64, f64)>,
    pub closed: bool,
}

impl Polyline {
    /// The points, the first repeated at the end when closed.
    pub fn path(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let closing = (self.closed && self.points.len() > 2).then(|| self.points[0]);
        self.points.iter().copied().chain(closing)
    }

    fn steps(&self) -> impl Iterator<Item = ((f64, f64), (f64, f64), f64)> + '_ {
        let ends = self.path().zip(self.path().skip(1));
        ends.map(|(a, b)| (a, b, (b.0 - a.0).hypot(b.1 - a.1)))
    }

    /// Length along the points (including the closing segment when closed).
    pub fn length(&self) -> f64 {
        self.steps().map(|s| s.2).sum()
    }

    /// The point at `fraction` (0..=1) of the length.
    pub fn point_at(&self, fraction: f64) -> Option<(f64, f64)> {
        let mut left = self.length() * fraction.clamp(0.0, 1.0);
        for (a, b, d) in self.steps() {
            if d > 0.0 && left <= d {
                let t = left / d;
                return Some((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
            }
            left -= d;
        }
        None
    }
}

/// An edge of the node grid: horizontal from node (i, j) to (i + 1, j), or vertical from
/// (i, j) to (i, j + 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Edge {
    Horizontal(usize, usize),
    Vertical(usize, usize),
}

impl Edge {
    fn nodes(self) -> ((usize, usize), (usize, usize)) {
        match self {
            Edge::Horizontal(i, j) => ((i, j), (i + 1, j)),
            Edge::Vertical(i, j) => ((i, j), (i, j + 1)),
        }
    }
}

/// One marching-squares segment: the two edges it joins and its end points.
type Segment = ([Edge; 2], [(f64, f64); 2]);

/// The segments of the `level` contour, each crossing one cell, unjoined.
fn segments(xs: &[f64], ys: &[f64], z: &[Vec<Option<f64>>], level: f64) -> Vec<Segment> {
    let value = |(i, j): (usize, usize)| z[j][i].filter(|v| v.is_finite());
    let crossing = |edge: Edge| {
        let (a, b) = edge.nodes();
        // Both corners exist when a segment ends on this edge.
        let (za, zb) = (value(a).unwrap_or(0.0), value(b).unwrap_or(0.0));
        let t = if za == zb {
            0.5
        } else {
            ((level - za) / (zb - za)).clamp(0.0, 1.0)
        };
        (
            xs[a.0] + t * (xs[b.0] - xs[a.0]),
            ys[a.1] + t * (ys[b.1] - ys[a.1]),
        )
    };
    let mut out = Vec::new();
    for j in 0..ys.len().saturating_sub(1) {
        for i in 0..xs.len().saturating_sub(1) {
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)].map(value);
            let [Some(bl), Some(br), Some(tr), Some(tl)] = corners else {
                continue;
            };
            let case = [bl, br, tr, tl]
                .iter()
                .rev()
                .fold(0, |c, &v| c << 1 | usize::from(v >= level));
            let (bottom, top) = (Edge::Horizontal(i, j), Edge::Horizontal(i, j + 1));
            let (left, right) = (Edge::Vertical(i, j), Edge::Vertical(i + 1, j));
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
                _ => &[(bottom, right), (left, top)],
            };
            out.extend(
                pairs
                    .iter()
                    .map(|&(a, b)| ([a, b], [crossing(a), crossing(b)])),
            );
        }
    }
    out
}

/// The `level` contour of `z` over the nodes `xs` × `ys`, as polylines.
pub(crate) fn contour(xs: &[f64], ys: &[f64], z: &[Vec<Option<f64>>], level: f64) -> Vec<Polyline> {
    let segs = segments(xs, ys, z, level);
    // Each edge is shared by at most two segments (one per adjacent cell).
    let mut by_edge: HashMap<Edge, Vec<usize>> = HashMap::with_capacity(segs.len() * 2);
    for (k, (edges, _)) in segs.iter().enumerate() {
        edges
            .iter()
            .for_each(|&e| by_edge.entry(e).or_default().push(k));
    }
    let across = |k: usize, e: Edge| by_edge[&e].iter().copied().find(|&m| m != k);
    // From segment `start` across `edge`, segment to segment until the line ends, meets a
    // used segment or comes back to `start`: the far point of each segment crossed (each
    // marked used), and whether it came back (a closed line).
    let walk = |used: &mut [bool], start: usize, mut edge: Edge| {
        let (mut points, mut current) = (Vec::new(), start);
        while let Some(next) = across(current, edge) {
            if next == start {
                return (points, true);
            }
            if std::mem::replace(&mut used[next], true) {
                break;
            }
            let (edges, ends) = segs[next];
            let far = usize::from(edges[0] == edge);
            (edge, current) = (edges[far], next);
            points.push(ends[far]);
        }
        (points, false)
    };
    let mut used = vec![false; segs.len()];
    let mut lines = Vec::new();
    for start in 0..segs.len() {
        if std::mem::replace(&mut used[start], true) {
            continue;
        }
        let (edges, ends) = segs[start];
        // Forward from the segment's second edge, then backward from its first.
        let (ahead, closed) = walk(&mut used, start, edges[1]);
        let mut points: Vec<_> = ends.into_iter().chain(ahead).collect();
        if closed {
            points.pop();
        } else {
            let (mut behind, _) = walk(&mut used, start, edges[0]);
            behind.reverse();
            points = behind.into_iter().chain(points).collect();
        }
        lines.push(Polyline { points, closed });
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
        let (xs, ys) = (grid(21, 0.0, 10.0), grid(17, -3.0, 5.0));
        let z = field(&xs, &ys, |x, y| 2.0 * x + y);
        for level in [1.0, 7.3, 18.0] {
            let lines = contour(&xs, &ys, &z, level);
            assert!(lines.len() == 1 && !lines[0].closed, "level {level}");
            for &(x, y) in &lines[0].points {
                assert!((2.0 * x + y - level).abs() < 1e-9, "({x}, {y}) at {level}");
            }
        }
    }

    /// A cone's contour is one closed ring of the right radius, to within the grid spacing.
    #[test]
    fn a_cone_gives_one_closed_ring() {
        let xs = grid(41, -2.0, 2.0);
        let lines = contour(&xs, &xs, &field(&xs, &xs, |x, y| x.hypot(y)), 1.0);
        assert!(lines.len() == 1 && lines[0].closed);
        // Linear interpolation of a cone along an edge errs by less than a spacing.
        assert!(
            lines[0]
                .points
                .iter()
                .all(|&(x, y)| (x.hypot(y) - 1.0).abs() < 0.1)
        );
        assert!((lines[0].length() - std::f64::consts::TAU).abs() < 0.1);
        let quarter = lines[0].point_at(0.25).unwrap();
        assert!((quarter.0.hypot(quarter.1) - 1.0).abs() < 0.1);
    }

    /// Missing cells stop the contour; levels outside the field give nothing.
    #[test]
    fn missing_cells_and_far_levels() {
        let xs = grid(11, 0.0, 10.0);
        let mut z = field(&xs, &xs, |x, _| x);
        z.iter_mut().for_each(|row| row[5] = None);
        assert!(contour(&xs, &xs, &z, 5.0).is_empty());
        assert_eq!(contour(&xs, &xs, &z, 2.5).len(), 1);
        assert!(contour(&xs, &xs, &z, 99.0).is_empty());
    }

    /// Each segment's end points interpolate the level on their edge (the naive check), and
    /// joining keeps every segment.
    #[test]
    fn segment_points_sit_on_their_edges_at_the_level() {
        let (xs, ys, level) = (grid(13, 0.0, 1.0), grid(9, 0.0, 1.0), 0.2);
        let f = |x: f64, y: f64| (6.0 * x).sin() * (5.0 * y).cos();
        let segs = segments(&xs, &ys, &field(&xs, &ys, f), level);
        assert!(!segs.is_empty());
        for (edge, p) in segs.iter().flat_map(|(edges, ends)| edges.iter().zip(ends)) {
            let ((i0, j0), (i1, j1)) = edge.nodes();
            let (za, zb) = (f(xs[i0], ys[j0]), f(xs[i1], ys[j1]));
            assert!((za >= level) != (zb >= level), "edge does not cross");
            let t = ((p.0 - xs[i0]) + (p.1 - ys[j0])) / ((xs[i1] - xs[i0]) + (ys[j1] - ys[j0]));
            assert!((za + t * (zb - za) - level).abs() < 1e-9);
        }
        // Open polylines have one point more than their segments, closed ones as many.
        let lines = contour(&xs, &ys, &field(&xs, &ys, f), level);
        let points: usize = lines
            .iter()
            .map(|l| l.points.len() - usize::from(!l.closed))
            .sum();
        assert_eq!(points, segs.len());
    }
}
