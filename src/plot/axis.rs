//! One chart axis, linear or logarithmic (base 10), as a plotters coordinate.
//!
//! A single concrete type for both scales keeps one chart type for every combination of
//! `log_x` and `log_y`. The overlays (cells, contours, curves, labels) are placed with
//! [`Axis::px`], the same mapping plotters uses for the ticks through [`Ranged::map`].
//! Log ticks follow 1-2-5 per decade, falling back to decades only, or to every 1..9 when
//! the axis spans less than a decade.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

use crate::format::trim_zeros;

/// A value range on a linear or a base-10 logarithmic scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Axis {
    /// The axis `lo..hi`; the caller guarantees `lo < hi`, both finite, and both positive
    /// when `log`.
    pub fn new(lo: f64, hi: f64, log: bool) -> Axis {
        debug_assert!(lo < hi && lo.is_finite() && hi.is_finite());
        debug_assert!(!log || lo > 0.0);
        Axis { lo, hi, log }
    }

    /// The smallest axis that shows `min..=max` with `pad` (a fraction of the span, in the
    /// axis' own scale) on both sides; a single value gets a span around it.
    pub fn padded(min: f64, max: f64, log: bool, pad: f64) -> Axis {
        let (a, b) = (to_scale(min, log), to_scale(max, log));
        let (a, b) = if b > a {
            let margin = (b - a) * pad;
            (a - margin, b + margin)
        } else if log {
            (a - 0.3, b + 0.3)
        } else {
            let half = (a.abs() * 0.1)
                .max(1e-9)
                .max(if a == 0.0 { 1.0 } else { 0.0 });
            (a - half, b + half)
        };
        Axis::new(from_scale(a, log), from_scale(b, log), log)
    }

    /// Lower end.
    #[cfg(test)]
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper end.
    #[cfg(test)]
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// `v` in the axis' own scale (log10 for log axes).
    pub fn scaled(&self, v: f64) -> f64 {
        to_scale(v, self.log)
    }

    /// Position of `v` along the axis, 0 at `lo` and 1 at `hi`.
    pub fn frac(&self, v: f64) -> f64 {
        let (a, b) = (self.scaled(self.lo), self.scaled(self.hi));
        (self.scaled(v) - a) / (b - a)
    }

    /// Pixel position of `v` when `lo` maps to `limit.0` and `hi` to `limit.1`.
    pub fn px(&self, v: f64, limit: (i32, i32)) -> f64 {
        f64::from(limit.0) + self.frac(v) * f64::from(limit.1 - limit.0)
    }

    /// At most `max` labelled tick values inside the axis.
    pub fn major_ticks(&self, max: usize) -> Vec<f64> {
        let max = max.max(2);
        if self.log {
            self.log_major(max)
        } else {
            linear_ticks(self.lo, self.hi, linear_step(self.lo, self.hi, max))
        }
    }

    /// Unlabelled grid values (a superset of the major ticks where possible), at most `max`.
    pub fn minor_ticks(&self, major_max: usize, max: usize) -> Vec<f64> {
        if self.log {
            let all = self.log_with(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1);
            if all.len() <= max {
                return all;
            }
            return self.major_ticks(major_max);
        }
        let step = linear_step(self.lo, self.hi, major_max.max(2));
        let (mantissa, _) = split_step(step);
        let parts = if mantissa == 2.0 { 4.0 } else { 5.0 };
        let minor = linear_ticks(self.lo, self.hi, step / parts);
        if minor.len() <= max {
            minor
        } else {
            self.major_ticks(major_max)
        }
    }

    /// The tick label for `v`, as precise as the tick spacing needs.
    pub fn label(&self, v: f64) -> String {
        if self.log {
            // Major log ticks are m·10^e with a one-digit m, except the linear fallback.
            let e = v.abs().log10().floor();
            let m = v / 10f64.powf(e);
            if (m - m.round()).abs() < 1e-6 {
                return log_label(m.round(), e as i32);
            }
            let step = linear_step(self.lo, self.hi, 6);
            return linear_label(v, step, self.lo.abs().max(self.hi.abs()));
        }
        let step = linear_step(self.lo, self.hi, 10);
        linear_label(v, step, self.lo.abs().max(self.hi.abs()))
    }

    fn log_major(&self, max: usize) -> Vec<f64> {
        let one_two_five = self.log_with(&[1.0, 2.0, 5.0], 1);
        if one_two_five.len() >= 5 && one_two_five.len() <= max {
            return one_two_five;
        }
        if one_two_five.len() >= 3 && one_two_five.len() <= max {
            // About a decade: every digit reads better if it fits.
            let all = self.log_with(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1);
            return if all.len() <= max { all } else { one_two_five };
        }
        if one_two_five.len() < 3 {
            let all = self.log_with(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1);
            if all.len() >= 2 && all.len() <= max {
                return all;
            }
            if all.len() < 2 {
                // Less than a factor of two: plain decimal ticks read better.
                return linear_ticks(self.lo, self.hi, linear_step(self.lo, self.hi, max));
            }
        }
        let mut every = 1;
        loop {
            let decades = self.log_with(&[1.0], every);
            if decades.len() <= max || every > 64 {
                return decades;
            }
            every += 1;
        }
    }

    /// Values `m · 10^e` inside the axis for the mantissas given, every `every`-th decade.
    fn log_with(&self, mantissas: &[f64], every: i32) -> Vec<f64> {
        let first = self.lo.log10().floor() as i32;
        let last = self.hi.log10().ceil() as i32;
        let tolerance = 1e-9 * (self.hi.log10() - self.lo.log10()).abs();
        let mut out = Vec::new();
        for e in first..=last {
            if every > 1 && e.rem_euclid(every) != 0 {
                continue;
            }
            for &m in mantissas {
                let v = m * 10f64.powi(e);
                let s = v.log10();
                if s >= self.lo.log10() - tolerance && s <= self.hi.log10() + tolerance {
                    out.push(v);
                }
            }
        }
        out
    }
}

/// A contour or legend number: integers as such, others to four significant digits.
pub(crate) fn short_number(v: f64) -> String {
    if v == v.round() && v.abs() < 1e9 {
        return format!("{v:.0}");
    }
    if v.abs() >= 1e5 || v.abs() < 1e-3 {
        let text = format!("{v:.3e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    trim_zeros(&format!("{v:.decimals$}"))
}

fn to_scale(v: f64, log: bool) -> f64 {
    if log { v.log10() } else { v }
}

fn from_scale(s: f64, log: bool) -> f64 {
    if log { 10f64.powf(s) } else { s }
}

/// The 1-2-2.5-5 step that puts at most `max` ticks in `lo..hi`.
fn linear_step(lo: f64, hi: f64, max: usize) -> f64 {
    let span = hi - lo;
    let raw = span / max.max(2) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 2.5, 5.0, 10.0] {
        let step = m * magnitude;
        if linear_ticks(lo, hi, step).len() <= max {
            return step;
        }
    }
    20.0 * magnitude
}

/// Mantissa (1, 2, 2.5 or 5) and decimal exponent of a step from [`linear_step`].
fn split_step(step: f64) -> (f64, i32) {
    let e = step.log10().floor();
    let m = step / 10f64.powf(e);
    let m = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .min_by(|a, b| (a - m).abs().total_cmp(&(b - m).abs()))
        .unwrap_or(1.0);
    if m == 10.0 {
        (1.0, e as i32 + 1)
    } else {
        (m, e as i32)
    }
}

fn linear_ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !step.is_finite() || step <= 0.0 {
        return Vec::new();
    }
    let tolerance = step * 1e-9;
    let first = ((lo - tolerance) / step).ceil() as i64;
    let last = ((hi + tolerance) / step).floor() as i64;
    if last - first > 10_000 {
        return Vec::new();
    }
    (first..=last).map(|k| k as f64 * step).collect()
}

fn linear_label(v: f64, step: f64, magnitude: f64) -> String {
    if v == 0.0 || v.abs() < step * 1e-6 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&magnitude) {
        let text = format!("{v:.3e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        return format!("{}e{exponent}", trim_zeros(mantissa));
    }
    // One decimal more than the spacing needs, then trimmed: 0.25 keeps two, 0.2 one.
    let (_, e) = split_step(step);
    let decimals = ((-e).max(0) + 1) as usize;
    trim_zeros(&format!("{v:.decimals$}"))
}

fn log_label(m: f64, e: i32) -> String {
    let (m, e) = if m >= 10.0 { (m / 10.0, e + 1) } else { (m, e) };
    if (-4..=5).contains(&e) {
        let decimals = (-e).max(0) as usize;
        format!("{:.decimals$}", m * 10f64.powi(e))
    } else {
        format!("{m}e{e}")
    }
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

    #[test]
    fn linear_ticks_are_round_and_bounded() {
        let axis = Axis::new(0.55, 10.45, false);
        let ticks = axis.major_ticks(8);
        assert_eq!(ticks, vec![2.0, 4.0, 6.0, 8.0, 10.0]);
        let labels: Vec<_> = ticks.iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels, ["2", "4", "6", "8", "10"]);
        let fine = Axis::new(0.0, 1.0, false);
        let labels: Vec<_> = fine.major_ticks(6).iter().map(|&v| fine.label(v)).collect();
        assert_eq!(labels, ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
        let quarter = Axis::new(0.0, 1.0, false);
        assert_eq!(quarter.label(0.25), "0.25");
        assert_eq!(Axis::new(0.0, 3e6, false).label(1.5e6), "1.5e6");
    }

    #[test]
    fn log_ticks_follow_one_two_five() {
        let axis = Axis::new(0.9, 120.0, true);
        let ticks = axis.major_ticks(10);
        assert_eq!(ticks, vec![1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]);
        let labels: Vec<_> = ticks.iter().map(|&v| axis.label(v)).collect();
        assert_eq!(labels, ["1", "2", "5", "10", "20", "50", "100"]);
        // Eight decades do not fit 1-2-5 in six labels: decades, every other one.
        let wide = Axis::new(1e-7, 2e1, true);
        let ticks = wide.major_ticks(6);
        assert!(ticks.len() <= 6 && ticks.len() >= 3, "{ticks:?}");
        assert_eq!(wide.label(1e-6), "1e-6");
        assert_eq!(wide.label(0.001), "0.001");
    }

    #[test]
    fn narrow_log_axis_falls_back_to_more_ticks() {
        let axis = Axis::new(1.1, 1.9, true);
        let ticks = axis.major_ticks(6);
        assert!(ticks.len() >= 2, "{ticks:?}");
        assert!(ticks.iter().all(|&t| (1.1..=1.9).contains(&t)));
    }

    #[test]
    fn mapping_is_linear_in_the_scale() {
        let axis = Axis::new(1.0, 100.0, true);
        assert!((axis.px(10.0, (0, 200)) - 100.0).abs() < 1e-9);
        let lin = Axis::new(-1.0, 1.0, false);
        assert!((lin.px(0.0, (300, 100)) - 200.0).abs() < 1e-9);
    }

    #[test]
    fn padding_handles_a_single_value() {
        let axis = Axis::padded(5.0, 5.0, false, 0.05);
        assert!(axis.lo() < 5.0 && axis.hi() > 5.0);
        let axis = Axis::padded(0.0, 0.0, false, 0.05);
        assert!(axis.lo() < 0.0 && axis.hi() > 0.0);
        let axis = Axis::padded(3.0, 3.0, true, 0.05);
        assert!(axis.lo() > 0.0 && axis.lo() < 3.0 && axis.hi() > 3.0);
    }
}
