//! A study's page, `results/<NAME>/README.md`: what the study measures, its chart, what it
//! measured (its [`Study::findings`], every number computed from the rows) and the rows
//! themselves, so that the page is rewritten with its `data.csv` and cannot go stale. Also
//! the rows read back from a `data.csv`, and the few ways a finding writes a number.

use super::{Study, StudyError};
use crate::format;

/// The page of `study` for `rows`: a title, [`Study::ABOUT`], the chart, the findings, the
/// rows as a table (the cells of `data.csv`, numbers to four significant digits) and the
/// command that writes it.
pub fn readme<S: Study>(study: &S, rows: &[S::Row]) -> String {
    let mut page = format!(
        "# Study `{}`\n\n{}\n\n![chart](chart.png)\n\n## What it measured\n\n",
        S::NAME,
        S::ABOUT.trim()
    );
    let findings = study.findings(rows);
    if findings.is_empty() {
        page.push_str("Nothing: the study has no rows.\n");
    }
    for finding in findings {
        page.push_str(&format!("- {finding}\n"));
    }
    page.push_str("\n## The rows\n\n");
    if !rows.is_empty() {
        page.push_str("Those of `data.csv`, numbers to four significant digits.\n\n");
    }
    page.push_str(&table(rows));
    page.push_str(&format!(
        "\nThis page is written by `holodesign study {0}` from `data.csv`; \
         `holodesign study {0} --redraw` rewrites it and the chart from `data.csv` without \
         running the study again.\n",
        S::COMMAND
    ));
    page
}

/// The rows of a `data.csv` (a header naming the fields, then one line per row).
pub fn parse_rows<R: serde::de::DeserializeOwned>(csv: &[u8]) -> Result<Vec<R>, StudyError> {
    csv::Reader::from_reader(csv)
        .deserialize()
        .collect::<Result<Vec<R>, _>>()
        .map_err(|e| StudyError::Rows(e.to_string()))
}

/// `rows` as a markdown table with `data.csv`'s header and cells; in a column of numbers,
/// those with a point or an exponent to four significant digits, integers as written.
fn table<R: serde::Serialize>(rows: &[R]) -> String {
    if rows.is_empty() {
        return "None.\n".into();
    }
    let mut writer = csv::Writer::from_writer(Vec::new());
    for row in rows {
        writer
            .serialize(row)
            .expect("a row of plain fields serializes");
    }
    let bytes = writer.into_inner().expect("writing to memory");
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    let header: Vec<String> = reader
        .headers()
        .expect("the header just written")
        .iter()
        .map(String::from)
        .collect();
    let cells: Vec<Vec<String>> = reader
        .records()
        .map(|r| {
            r.expect("a record just written")
                .iter()
                .map(String::from)
                .collect()
        })
        .collect();
    let numeric: Vec<bool> = (0..header.len())
        .map(|c| {
            let mut column = cells
                .iter()
                .map(|r| r[c].as_str())
                .filter(|s| !s.is_empty());
            column.clone().next().is_some() && column.all(|s| s.parse::<f64>().is_ok())
        })
        .collect();
    let line = |cells: &[String]| format!("| {} |\n", cells.join(" | "));
    let mut out = line(&header);
    out.push_str(&line(&vec!["---".to_string(); header.len()]));
    for row in &cells {
        let shown: Vec<String> = row
            .iter()
            .zip(&numeric)
            .map(|(cell, &numeric)| cell_text(cell, numeric))
            .collect();
        out.push_str(&line(&shown));
    }
    out
}

/// A cell as the table shows it: a number to four significant digits, its trailing zeros
/// dropped only when the shorter text is the exact value (`64`, `0.006`, but `1.0000` for
/// 0.99996); other text as written.
fn cell_text(cell: &str, numeric: bool) -> String {
    let integer = !cell.contains(['.', 'e', 'E']);
    match cell.parse::<f64>() {
        Ok(v) if numeric && !integer => {
            let kept = format::significant(v, 4, 1e6, false);
            if kept.parse::<f64>() == Ok(v) {
                num(v, 4)
            } else {
                kept
            }
        }
        _ => cell.replace('|', "\\|"),
    }
}

/// `v` to `digits` significant digits, zeros kept (`0.750`, `14.4`, `1.27e-10`).
pub(super) fn sig(v: f64, digits: usize) -> String {
    format::significant(v, digits, 1e6, false)
}

/// `v` to `digits` significant digits, trimmed, in an exponent's mantissa too (`30`,
/// `0.75`, `1e-4`).
pub(super) fn num(v: f64, digits: usize) -> String {
    let s = format::significant(v, digits, 1e6, true);
    match s.split_once('e') {
        Some((mantissa, exponent)) => format!("{}e{exponent}", format::trim_zeros(mantissa)),
        None => s,
    }
}

/// A fraction as a percentage to `digits` significant digits, trimmed (`0.0999` → `10 %`).
pub(super) fn pct(fraction: f64, digits: usize) -> String {
    format!("{} %", num(100.0 * fraction, digits))
}

/// Fractions as a range of percentages to `digits` significant digits (`10–84 %`); `None`
/// when there are none.
pub(super) fn pcts(values: impl IntoIterator<Item = f64>, digits: usize) -> Option<String> {
    range(values, |v| num(100.0 * v, digits)).map(|r| format!("{r} %"))
}

/// The largest of `values`; `None` when there are none.
pub(super) fn max(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    values.into_iter().reduce(f64::max)
}

/// The smallest and the largest of `values` written as `lo–hi` by `f` (one value when they
/// are written alike); `None` when there are none.
pub(super) fn range(
    values: impl IntoIterator<Item = f64>,
    f: impl Fn(f64) -> String,
) -> Option<String> {
    let (lo, hi) = super::span(values);
    if lo > hi {
        return None;
    }
    let (a, b) = (f(lo), f(hi));
    Some(if a == b { a } else { format!("{a}–{b}") })
}

/// Items as prose: `a`, `a and b`, `a, b and c`.
pub(super) fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// Depths for prose as a range in one unit (`6–14 mm`); `None` when there are none.
pub(super) fn depths(values: impl IntoIterator<Item = f64>) -> Option<String> {
    let values: Vec<f64> = values.into_iter().collect();
    let (unit, scale) = if super::span(values.iter().copied()).1 < 1.0 {
        ("mm", 1e-3)
    } else {
        ("m", 1.0)
    };
    range(values.into_iter().map(|v| v / scale), |v| num(v, 3)).map(|r| format!("{r} {unit}"))
}

/// A depth for prose: mm below 1 m, to three significant digits.
pub(super) fn depth(m: f64) -> String {
    if m < 1.0 {
        format!("{} mm", num(m / 1e-3, 3))
    } else {
        format!("{} m", num(m, 3))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Row {
        name: String,
        count: u32,
        value: f64,
        maybe: Option<f64>,
    }

    #[test]
    fn the_table_has_the_csv_header_and_four_digit_numbers() {
        let rows = [
            Row {
                name: "a | b".into(),
                count: 2663680,
                value: 0.000015094407138062205,
                maybe: None,
            },
            Row {
                name: "c".into(),
                count: 1,
                value: f64::INFINITY,
                maybe: Some(14.428108018746666),
            },
            Row {
                name: "d".into(),
                count: 0,
                value: 0.99996,
                maybe: Some(64.0),
            },
        ];
        assert_eq!(
            table(&rows),
            "| name | count | value | maybe |\n| --- | --- | --- | --- |\n\
             | a \\| b | 2663680 | 1.509e-5 |  |\n| c | 1 | inf | 14.43 |\n\
             | d | 0 | 1.0000 | 64 |\n"
        );
        assert_eq!(table::<Row>(&[]), "None.\n");
    }

    #[test]
    fn prose_numbers() {
        assert_eq!(sig(0.75019375, 3), "0.750");
        assert_eq!(pct(0.0999, 2), "10 %");
        assert_eq!(pct(0.0011574, 2), "0.12 %");
        assert_eq!(range([0.3, 0.1, 0.2], |v| sig(v, 2)).unwrap(), "0.10–0.30");
        assert_eq!(range([0.5, 0.5], |v| sig(v, 2)).unwrap(), "0.50");
        assert!(range([], |v| sig(v, 2)).is_none());
        assert_eq!(pcts([0.0999, 0.8446], 2).unwrap(), "10–84 %");
        assert_eq!(max([1.0, 3.0, 2.0]), Some(3.0));
        assert_eq!(
            and_list(&["a".into(), "b".into(), "c".into()]),
            "a, b and c"
        );
        assert_eq!(depth(0.0053603), "5.36 mm");
        assert_eq!(depth(10.0), "10 m");
        assert_eq!(depths([6e-3, 14e-3]).unwrap(), "6–14 mm");
        assert_eq!(num(1e-4, 2), "1e-4");
        assert_eq!(num(7.69e-6, 2), "7.7e-6");
    }
}
