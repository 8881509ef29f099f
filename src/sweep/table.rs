//! Sweep rows and their CSV form. Rows are written one complete line at a time, so a file cut
//! off by a kill holds whole rows and at most one partial last line, which reading drops.
//! A data file is the header and the rows in point order: the same rows always give the same
//! bytes, whichever run, shard or resume computed them.
//!
//! **Sealed files.** Partial and shard files open with a `# spec <hash>` line and end each row
//! with a `row_sha256` cell: the SHA-256 (first 128 bits, hex) of the spec hash and the row's
//! line. Reading one drops a row whose seal does not match (an edited row) and counts it, so
//! that an edit is computed again rather than carried into `data.csv`.

use std::collections::BTreeMap;

use sha2::{Digest, Sha256};

/// The last column of a sealed file.
pub const SEAL_COLUMN: &str = "row_sha256";

/// One computed point: its index and every cell, `point` first, in column order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Row {
    /// Point index.
    pub index: usize,
    /// Cells, one per column, the first being the index.
    pub cells: Vec<String>,
}

/// Rows read back from a file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadBack {
    /// Whole rows, by index (a repeated index keeps its first row).
    pub rows: BTreeMap<usize, Row>,
    /// Lines dropped: a partial last line, or a row whose field count is wrong.
    pub dropped: usize,
    /// Rows of a sealed file dropped because their seal does not match their cells.
    pub edited: usize,
    /// The `# spec` comment, if any.
    pub spec_hash: Option<String>,
}

/// A file's rows do not belong to this sweep.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The header differs from the sweep's columns.
    #[error("its columns differ from the spec's ({found} instead of {expected})")]
    Header {
        /// What the file has.
        found: String,
        /// What the spec gives.
        expected: String,
    },
    /// Not CSV.
    #[error("it is not a sweep CSV: {0}")]
    Malformed(String),
}

fn line(fields: &[String]) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new());
    w.write_record(fields).expect("writing to memory");
    w.into_inner().expect("writing to memory")
}

/// The `# spec <hash>` line that opens partial and shard files.
pub fn spec_line(hash: &str) -> Vec<u8> {
    format!("# spec {hash}\n").into_bytes()
}

/// The header line.
pub fn header_line(columns: &[String]) -> Vec<u8> {
    line(columns)
}

/// One row as a complete line.
pub fn row_line(row: &Row) -> Vec<u8> {
    line(&row.cells)
}

/// A row's seal in a file of spec `hash`.
fn seal(row: &Row, hash: &str) -> String {
    let mut h = Sha256::new();
    h.update(hash.as_bytes());
    h.update(b"\n");
    h.update(row_line(row));
    h.finalize()[..16]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The SHA-256 of `bytes`, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The header line of a sealed file.
pub fn sealed_header_line(columns: &[String]) -> Vec<u8> {
    let mut all = columns.to_vec();
    all.push(SEAL_COLUMN.into());
    line(&all)
}

/// One row of a sealed file of spec `hash`, its seal last.
pub fn sealed_row_line(row: &Row, hash: &str) -> Vec<u8> {
    let mut cells = row.cells.clone();
    cells.push(seal(row, hash));
    line(&cells)
}

/// A sealed file of spec `hash`: the spec line, the header, then the rows in point order.
pub fn sealed_file<'a>(
    hash: &str,
    columns: &[String],
    rows: impl IntoIterator<Item = &'a Row>,
) -> Vec<u8> {
    let mut out = spec_line(hash);
    out.extend(sealed_header_line(columns));
    let mut sorted: Vec<&Row> = rows.into_iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        out.extend(sealed_row_line(r, hash));
    }
    out
}

/// The data file: header, then the rows in point order.
pub fn data_file<'a>(columns: &[String], rows: impl IntoIterator<Item = &'a Row>) -> Vec<u8> {
    let mut out = header_line(columns);
    let mut sorted: Vec<&Row> = rows.into_iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        out.extend(row_line(r));
    }
    out
}

/// Read rows from a partial, shard or data file written for `columns`.
pub fn read_rows(bytes: &[u8], columns: &[String]) -> Result<ReadBack, TableError> {
    let mut back = ReadBack::default();
    // A last line without its newline was cut off mid-write.
    let complete = match bytes.iter().rposition(|&b| b == b'\n') {
        Some(end) => {
            if end + 1 < bytes.len() {
                back.dropped += 1;
            }
            &bytes[..=end]
        }
        None => {
            back.dropped += usize::from(!bytes.is_empty());
            &bytes[..0]
        }
    };
    let mut body = complete;
    if let Some(rest) = body.strip_prefix(b"# spec ") {
        let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        back.spec_hash = Some(String::from_utf8_lossy(&rest[..end]).trim().to_string());
        body = &rest[(end + 1).min(rest.len())..];
    }
    if body.is_empty() {
        return Ok(back);
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(body);
    let header = reader
        .headers()
        .map_err(|e| TableError::Malformed(e.to_string()))?
        .clone();
    // A file with a spec line is sealed: its rows end with their seal.
    let sealed = back.spec_hash.clone();
    let expected = columns
        .iter()
        .map(String::as_str)
        .chain(sealed.is_some().then_some(SEAL_COLUMN));
    if header.iter().ne(expected.clone()) {
        return Err(TableError::Header {
            found: header.iter().collect::<Vec<_>>().join(","),
            expected: expected.collect::<Vec<_>>().join(","),
        });
    }
    for record in reader.records() {
        let Ok(record) = record else {
            back.dropped += 1;
            continue;
        };
        let index = record.get(0).and_then(|s| s.parse::<usize>().ok());
        match index {
            Some(index) if record.len() == header.len() => {
                let row = Row {
                    index,
                    cells: record
                        .iter()
                        .take(columns.len())
                        .map(String::from)
                        .collect(),
                };
                if let Some(hash) = &sealed
                    && record.get(columns.len()) != Some(seal(&row, hash).as_str())
                {
                    back.edited += 1;
                    continue;
                }
                back.rows.entry(index).or_insert(row);
            }
            _ => back.dropped += 1,
        }
    }
    Ok(back)
}

/// A stable 64-bit FNV-1a hash, hex: identifies a spec in partial and shard files.
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cols() -> Vec<String> {
        ["point", "a", "b"].map(String::from).to_vec()
    }

    fn row(i: usize, a: &str) -> Row {
        Row {
            index: i,
            cells: vec![i.to_string(), a.into(), "x,y".into()],
        }
    }

    #[test]
    fn rows_round_trip_and_order_by_index() {
        let rows = [row(2, "two"), row(0, "zero \"q\""), row(1, "")];
        let bytes = data_file(&cols(), &rows);
        let back = read_rows(&bytes, &cols()).unwrap();
        assert_eq!(back.rows.len(), 3);
        assert_eq!(back.rows[&0], rows[1]);
        assert_eq!(back.dropped, 0);
        assert_eq!(data_file(&cols(), back.rows.values()), bytes);
    }

    #[test]
    fn a_cut_off_last_line_is_dropped_and_duplicates_kept_once() {
        let mut bytes = spec_line("abc");
        bytes.extend(sealed_header_line(&cols()));
        bytes.extend(sealed_row_line(&row(5, "five"), "abc"));
        bytes.extend(sealed_row_line(&row(5, "again"), "abc"));
        let full = sealed_row_line(&row(6, "six"), "abc");
        bytes.extend(&full[..full.len() - 3]);
        let back = read_rows(&bytes, &cols()).unwrap();
        assert_eq!(back.spec_hash.as_deref(), Some("abc"));
        assert_eq!(back.rows.keys().copied().collect::<Vec<_>>(), vec![5]);
        assert_eq!(back.rows[&5].cells[1], "five");
        assert_eq!(back.dropped, 1);
        assert_eq!(back.edited, 0);
    }

    /// A sealed row whose cells were edited (its seal kept) is dropped and counted; so is
    /// one sealed under another spec's hash.
    #[test]
    fn an_edited_sealed_row_is_dropped() {
        let mut bytes = sealed_file("abc", &cols(), &[row(1, "one"), row(2, "two")]);
        let text = String::from_utf8(bytes.clone())
            .unwrap()
            .replace("1,one,", "1,uno,");
        bytes = text.into_bytes();
        bytes.extend(sealed_row_line(&row(3, "three"), "other"));
        let back = read_rows(&bytes, &cols()).unwrap();
        assert_eq!(back.rows.keys().copied().collect::<Vec<_>>(), vec![2]);
        assert_eq!(back.edited, 2);
    }

    #[test]
    fn another_sweeps_file_is_refused() {
        let other = ["point", "c"].map(String::from).to_vec();
        assert!(matches!(
            read_rows(&header_line(&other), &cols()),
            Err(TableError::Header { .. })
        ));
    }
}
