//! Building blocks of the studies' charts: solid and dashed curves, horizontal levels,
//! labelled points and the series of rows.

use crate::plot::{Curve, Marker};

/// A solid curve.
pub(super) fn solid(label: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
    Curve {
        label: label.into(),
        points,
        dashed: false,
    }
}

/// A dashed curve (a formula, a reference).
pub(super) fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
    Curve {
        label: label.into(),
        points,
        dashed: true,
    }
}

/// A dashed horizontal line at `y` across `span` (x from, x to): a tolerance, a threshold.
pub(super) fn level(label: impl Into<String>, y: f64, span: (f64, f64)) -> Curve {
    dashed(label, vec![(span.0, y), (span.1, y)])
}

/// A labelled point.
pub(super) fn marker(label: impl Into<String>, (x, y): (f64, f64)) -> Marker {
    Marker {
        label: label.into(),
        x,
        y,
    }
}

/// A labelled vertical line at `x` (for [`Lines::vlines`]).
pub(super) fn vline(label: impl Into<String>, x: f64) -> Marker {
    marker(label, (x, 0.0))
}

/// The points of the rows `keep` selects, in row order.
pub(super) fn series<R>(
    rows: &[R],
    keep: impl Fn(&R) -> bool,
    point: impl Fn(&R) -> (f64, f64),
) -> Vec<(f64, f64)> {
    rows.iter().filter(|r| keep(r)).map(point).collect()
}

/// The values of `key` over the rows with consecutive repeats removed: the groups of rows
/// written one after the other (a method, a depth), in order.
pub(super) fn runs<'a, R, K: PartialEq>(rows: &'a [R], key: impl Fn(&'a R) -> K) -> Vec<K> {
    let mut keys: Vec<K> = rows.iter().map(key).collect();
    keys.dedup();
    keys
}
