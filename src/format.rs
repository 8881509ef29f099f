//! Numbers as text: the one place the tool decides how a number is written, in files, tables,
//! messages and chart labels.
//!
//! [`significant`] is the general rule (so many significant digits, fixed-point for everyday
//! magnitudes, an exponent outside them); the other functions are the few uses it is put to,
//! each with the policy for zero and for non-finite values it has always had, so that an
//! output written before is written again byte for byte.

/// `v` to `digits` significant digits (at least 1): fixed-point when 0.001 ≤ |v| <
/// `fixed_below` (`751.5`, `0.01235`; with `trim`, trailing zeros after the point dropped:
/// `20` not `20.00`), otherwise an exponent with `digits − 1` decimals, never trimmed
/// (`1.500e9`). Zero is `0`; a non-finite value is Rust's `inf`, `-inf` or `NaN`.
pub fn significant(v: f64, digits: usize, fixed_below: f64, trim: bool) -> String {
    let digits = digits.max(1);
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-3..fixed_below).contains(&a) {
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if trim { trim_zeros(&s) } else { s }
    } else {
        let decimals = digits - 1;
        format!("{v:.decimals$e}")
    }
}

/// `s` without the trailing zeros after its decimal point, and without the point when nothing
/// follows it (`1.500` → `1.5`, `2.0` → `2`); `-0` becomes `0`. Text without a point is kept.
pub fn trim_zeros(s: &str) -> String {
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s.into() }
}

/// Four significant digits, trimmed, for messages (constraints, bounds, the optimizer's
/// search): `751.5`, `0.01235`, `1234`, `1.500e9`; +∞ is `unbounded`, −∞ and NaN `-`.
pub fn message(v: f64) -> String {
    if v == f64::INFINITY {
        "unbounded".into()
    } else if !v.is_finite() {
        "-".into()
    } else {
        significant(v, 4, 1e6, true)
    }
}

/// Six significant digits, trimmed, exponents from 10⁷ (the optimizer's printed result); any
/// non-finite value is `unbounded`.
pub fn summary(v: f64) -> String {
    if v.is_finite() {
        significant(v, 6, 1e7, true)
    } else {
        "unbounded".into()
    }
}

/// About three significant digits, zeros kept (`0.250`), for a point's label on a chart.
pub fn label(v: f64) -> String {
    significant(v, 3, 1e6, false)
}

/// Rounded to ten significant digits, then written in the shortest form that reads back as
/// that value (`0.1`, not `0.10000000000000001`; `1e-7`): sweep cells and axis values. Zero and
/// non-finite values as Rust writes them (`0`, `-0`, `inf`, `NaN`).
pub fn shortest(v: f64) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let rounded: f64 = format!("{v:.9e}")
        .parse()
        .expect("a formatted float parses");
    format!("{rounded}")
}

/// `decimals` digits after the point, never trimmed (the columns of a table).
pub fn fixed(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$}")
}

/// A dB figure (PSNR): `inf` for +∞ (identical images), otherwise two decimals.
pub fn db(db: f64) -> String {
    if db == f64::INFINITY {
        "inf".to_string()
    } else {
        format!("{db:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_have_four_digits() {
        assert_eq!(message(751.4567), "751.5");
        assert_eq!(message(0.0123456), "0.01235");
        assert_eq!(message(20.0), "20");
        assert_eq!(message(1234.0), "1234");
        assert_eq!(message(1.5e9), "1.500e9");
        assert_eq!(message(f64::INFINITY), "unbounded");
        assert_eq!(message(f64::NEG_INFINITY), "-");
        assert_eq!(message(0.0), "0");
    }

    #[test]
    fn summaries_have_six_digits() {
        assert_eq!(summary(3.74), "3.74");
        assert_eq!(summary(15.3216), "15.3216");
        assert_eq!(summary(1234567.0), "1234567");
        assert_eq!(summary(2.5e7), "2.50000e7");
        assert_eq!(summary(f64::NAN), "unbounded");
    }

    #[test]
    fn labels_keep_three_digits() {
        assert_eq!(label(0.25), "0.250");
        assert_eq!(label(31.256), "31.3");
        assert_eq!(label(1234.4), "1234");
        assert_eq!(label(2.0e-4), "2.00e-4");
        assert_eq!(label(0.0), "0");
    }

    #[test]
    fn shortest_rounds_to_ten_digits() {
        assert_eq!(shortest(0.1 + 0.2), "0.3");
        assert_eq!(shortest(8.0), "8");
        assert_eq!(shortest(1e-7), "0.0000001");
        assert_eq!(shortest(f64::INFINITY), "inf");
    }

    #[test]
    fn trims_and_decibels() {
        assert_eq!(trim_zeros("1.500"), "1.5");
        assert_eq!(trim_zeros("2.000"), "2");
        assert_eq!(trim_zeros("-0.0"), "0");
        assert_eq!(trim_zeros("100"), "100");
        assert_eq!(fixed(1.23456, 2), "1.23");
        assert_eq!(fixed(20.0, 1), "20.0");
        assert_eq!(db(f64::INFINITY), "inf");
        assert_eq!(db(31.256), "31.26");
    }
}
