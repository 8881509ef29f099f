//! One chart axis, linear or logarithmic (base 10), as a plotters coordinate.
//!
//! One type for both scales keeps one chart type for every combination of `log_x` and
//! `log_y`, and gives log axes 1-2-5 ticks: plotters' `LogCoord` labels only powers of ten
//! below a few decades. Log ticks fall back to decades when 1-2-5 is too dense, and to
//! every digit (or plain decimal ticks) when the axis spans about a decade or less.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

use crate::format::trim_zeros;

/// The range `lo..hi` on a linear or a base-10 logarithmic scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

/// `v` in a scale's own units (log10 on a log scale), and back.
pub(crate) fn to_scale(v: f64, log: bool) -> f64 {
    if log { v.log10() } else { v }
}

pub(crate) fn from_scale(s: f64, log: bool) -> f64 {
    if log { 10f64.powf(s) } else { s }
}

const DIGITS: [f64; 9] = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];

impl Axis {
    /// The caller guarantees `lo < hi`, both finite, and both positive when `log`.
    pub fn new(lo: f64, hi: f64, log: bool) -> Axis {
        debug_assert!(lo < hi && lo.is_finite() && hi.is_finite() && (!log || lo > 0.0));
        Axis { lo, hi, log }
    }

    /// The smallest axis that shows `min..=max` with `pad` (a fraction of the span, in the
    /// axis' own scale) on both sides; a single value gets a span around it.
    pub fn padded(min: f64, max: f64, log: bool, pad: f64) -> Axis {
        let (a, b) = (to_scale(min, log), to_scale(max, log));
        let margin = match (b > a, log) {
            (true, _) => (b - a) * pad,
            (false, true) => 0.3,
            (false, false) if a == 0.0 => 1.0,
            (false, false) => (a.abs() * 0.1).max(1e-9),
        };
        Axis::new(
            from_scale(a - margin, log),
            from_scale(b + margin, log),
            log,
        )
    }

    /// Position of `v` along the axis, 0 at `lo` and 1 at `hi`.
    pub fn frac(&self, v: f64) -> f64 {
        let (a, b) = (to_scale(self.lo, self.log), to_scale(self.hi, self.log));
        (to_scale(v, self.log) - a) / (b - a)
    }

    /// The value at fraction `t` along the axis (the inverse of [`Axis::frac`]).
    pub fn value_at(&self, t: f64) -> f64 {
        let (a, b) = (to_scale(self.lo, self.log), to_scale(self.hi, self.log));
        from_scale(a + t * (b - a), self.log)
    }

    /// Pixel position of `v` when `lo` maps to `limit.0` and `hi` to `limit.1`.
    pub fn px(&self, v: f64, limit: (i32, i32)) -> f64 {
        f64::from(limit.0) + self.frac(v) * f64::from(limit.1 - limit.0)
    }

    /// At most `max` labelled tick values inside the axis.
    pub fn major_ticks(&self, max: usize) -> Vec<f64> {
        let max = max.max(2);
        let linear = || linear_ticks(self.lo, self.hi, linear_step(self.lo, self.hi, max).0);
        if !self.log {
            return linear();
        }
        let (one_two_five, all) = (
            self.log_with(&[1.0, 2.0, 5.0], 1),
            self.log_with(&DIGITS, 1),
        );
        let n = one_two_five.len();
        // About a decade: every digit if at least three fit; less than a decade with too few
        // of either: decimal ticks (1.5, 2, 2.5, 3 on 1.1..3.5).
        if n < 5 && (3..=max).contains(&all.len()) {
            all
        } else if (3..=max).contains(&n) {
            one_two_five
        } else if self.hi < 10.0 * self.lo {
            linear()
        } else {
            let mut decades = (1..=64).map(|every| self.log_with(&[1.0], every));
            decades.find(|d| d.len() <= max).unwrap_or_default()
        }
    }

    /// Unlabelled grid values (a superset of the major ticks where possible), at most `max`.
    pub fn minor_ticks(&self, major_max: usize, max: usize) -> Vec<f64> {
        let minor = if self.log {
            self.log_with(&DIGITS, 1)
        } else {
            let (step, mantissa, _) = linear_step(self.lo, self.hi, major_max.max(2));
            let parts = if mantissa == 2.0 { 4.0 } else { 5.0 };
            linear_ticks(self.lo, self.hi, step / parts)
        };
        if minor.len() <= max {
            minor
        } else {
            self.major_ticks(major_max)
        }
    }

    /// The tick label for `v`, as precise as the tick spacing needs.
    pub fn label(&self, v: f64) -> String {
        let e = v.abs().log10().floor();
        let m = v / 10f64.powf(e);
        // Major log ticks are m·10^e with a one-digit m, except the linear fallback.
        if self.log && (m - m.round()).abs() < 1e-6 {
            let (m, e) = match m.round() {
                m if m >= 10.0 => (m / 10.0, e as i32 + 1),
                m => (m, e as i32),
            };
            return if (-4..=5).contains(&e) {
                format!("{:.*}", (-e).max(0) as usize, m * 10f64.powi(e))
            } else {
                format!("{m}e{e}")
            };
        }
        let (_, _, exponent) = linear_step(self.lo, self.hi, if self.log { 6 } else { 10 });
        let magnitude = self.lo.abs().max(self.hi.abs());
        if v == 0.0 || v.abs() < 10f64.powi(exponent) * 1e-6 {
            "0".into()
        } else if !(1e-3..1e5).contains(&magnitude) {
            scientific(v)
        } else {
            // One decimal more than the spacing needs, then trimmed: 0.25 keeps two, 0.2 one.
            trim_zeros(&format!("{v:.*}", ((-exponent).max(0) + 1) as usize))
        }
    }

    /// Values `m · 10^e` inside the axis for the mantissas given, every `every`-th decade.
    fn log_with(&self, mantissas: &[f64], every: i32) -> Vec<f64> {
        let (a, b) = (self.lo.log10(), self.hi.log10());
        let tolerance = 1e-9 * (b - a).abs();
        let decades = (a.floor() as i32..=b.ceil() as i32).filter(|e| e.rem_euclid(every) == 0);
        let values = decades.flat_map(|e| mantissas.iter().map(move |m| m * 10f64.powi(e)));
        values
            .filter(|v| v.log10() >= a - tolerance && v.log10() <= b + tolerance)
            .collect()
    }
}

/// A contour number: integers as such, others to four significant digits.
pub(crate) fn short_number(v: f64) -> String {
    if v == v.round() && v.abs() < 1e9 {
        format!("{v:.0}")
    } else if v.abs() >= 1e5 || v.abs() < 1e-3 {
        scientific(v)
    } else {
        let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
        trim_zeros(&format!("{v:.decimals$}"))
    }
}

/// `v` as `1.25e6`: four significant digits, zeros trimmed.
fn scientific(v: f64) -> String {
    let text = format!("{v:.3e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    format!("{}e{exponent}", trim_zeros(mantissa))
}

/// The 1-2-2.5-5 step that puts at most `max` ticks in `lo..hi`: the step, its mantissa
/// and its decimal exponent.
fn linear_step(lo: f64, hi: f64, max: usize) -> (f64, f64, i32) {
    let e = ((hi - lo) / max.max(2) as f64).log10().floor();
    let fits = |m: f64| linear_ticks(lo, hi, m * 10f64.powf(e)).len() <= max;
    match [1.0, 2.0, 2.5, 5.0, 10.0].into_iter().find(|&m| fits(m)) {
        Some(10.0) => (10f64.powf(e + 1.0), 1.0, e as i32 + 1),
        Some(m) => (m * 10f64.powf(e), m, e as i32),
        None => (2.0 * 10f64.powf(e + 1.0), 2.0, e as i32 + 1),
    }
}

fn linear_ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !step.is_finite() || step <= 0.0 {
        return Vec::new();
    }
    let first = ((lo - step * 1e-9) / step).ceil() as i64;
    let last = ((hi + step * 1e-9) / step).floor() as i64;
    if last - first > 10_000 {
        return Vec::new();
    }
    (first..=last).map(|k| k as f64 * step).collect()
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let p = self.px(*value, limit);
        if p.is_finite() {
            p.round().clamp(-1e7, 1e7) as i32
        } else {
            limit.0
        }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor_ticks(hint.bold_points(), hint.max_num_points())
        } else {
            self.major_ticks(hint.max_num_points())
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(axis: Axis, max: usize) -> Vec<String> {
        axis.major_ticks(max)
            .iter()
            .map(|&v| axis.label(v))
            .collect()
    }

    #[test]
    fn linear_ticks_are_round_and_labelled_as_precisely_as_their_spacing() {
        let ten = Axis::new(0.55, 10.45, false);
        assert_eq!(labels(ten, 8), ["2", "4", "6", "8", "10"]);
        let fine = Axis::new(0.0, 1.0, false);
        assert_eq!(labels(fine, 6), ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
        assert_eq!(fine.label(0.25), "0.25");
        assert_eq!(Axis::new(0.0, 3e6, false).label(1.5e6), "1.5e6");
    }

    #[test]
    fn log_ticks_follow_one_two_five_then_decades_then_digits() {
        let wide = Axis::new(0.9, 120.0, true);
        assert_eq!(labels(wide, 10), ["1", "2", "5", "10", "20", "50", "100"]);
        // Eight decades do not fit 1-2-5 in six labels: decades, every other one.
        let eight = Axis::new(1e-7, 2e1, true);
        assert!((3..=6).contains(&eight.major_ticks(6).len()));
        assert_eq!(
            (eight.label(1e-6), eight.label(0.001)),
            ("1e-6".into(), "0.001".into())
        );
        let ticks = Axis::new(1.1, 1.9, true).major_ticks(6);
        assert!(ticks.len() >= 2 && ticks.iter().all(|t| (1.1..=1.9).contains(t)));
        // Two digits in a third of a decade: decimal ticks; the same with room for 3 only.
        assert_eq!(
            labels(Axis::new(1.1, 3.5, true), 8),
            ["1.5", "2", "2.5", "3", "3.5"]
        );
        assert_eq!(labels(Axis::new(0.85, 3.8, true), 3), ["1", "2", "3"]);
    }

    #[test]
    fn mapping_is_linear_in_the_scale_and_padding_spans_a_single_value() {
        assert!((Axis::new(1.0, 100.0, true).px(10.0, (0, 200)) - 100.0).abs() < 1e-9);
        assert!((Axis::new(-1.0, 1.0, false).px(0.0, (300, 100)) - 200.0).abs() < 1e-9);
        for (v, log) in [(5.0, false), (0.0, false), (3.0, true)] {
            let axis = Axis::padded(v, v, log, 0.05);
            assert!(axis.lo < v && axis.hi > v && (!log || axis.lo > 0.0));
        }
    }
}
