//! NumPy `.npy` files for complex holograms, so that users can load them with `numpy.load`:
//! written as format 1.0, a little-endian complex128 (`<c16`) or complex64 (`<c8`) array of
//! shape (rows, columns), C order. Read as other tools write them too: either byte order, C or
//! Fortran order, and real float64 or float32 arrays (`<f8`, `<f4`) as phase maps, each
//! sample φ (radians) the unit field exp(iφ). Bytes in, bytes out.
//!
//! The reader is this module's own, not a general `.npy` crate's: it refuses what `numpy.load`
//! refuses (a key other than the three, a key twice, text after the dictionary), checks a
//! shape against the data before anything is sized by it, and is fuzzed against a strict twin
//! (`tests/it/fuzz.rs`). npyz 0.9.1, the crate considered, takes the product of a header's
//! dimensions unchecked (`shape.iter().product()` in `NpyHeader::from_parts`: a panic on a
//! hostile header in a build with overflow checks) and ignores unknown keys.

use num_complex::Complex64;

/// The element type written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NpyType {
    /// Two f64 per value.
    Complex128,
    /// Two f32 per value.
    Complex64,
}

impl NpyType {
    fn descr(self) -> &'static str {
        match self {
            NpyType::Complex128 => "<c16",
            NpyType::Complex64 => "<c8",
        }
    }
}

/// The `.npy` bytes of a rows × columns complex array given row by row.
pub fn write(values: &[Complex64], rows: usize, columns: usize, kind: NpyType) -> Vec<u8> {
    assert_eq!(values.len(), rows * columns, "shape and data agree");
    let mut out = header_bytes(rows, columns, kind);
    out.reserve(values.len() * 16);
    append(values, kind, &mut out);
    out
}

/// The header of a rows × columns complex `.npy` array: what precedes its values, so that a
/// file can be written a strip of rows at a time ([`append`]).
pub fn header_bytes(rows: usize, columns: usize, kind: NpyType) -> Vec<u8> {
    header_of(kind.descr(), &format!("({rows}, {columns})"))
}

/// The header of an array of dtype `descr` and shape `shape` (a Python tuple's text).
fn header_of(descr: &str, shape: &str) -> Vec<u8> {
    let mut header = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}");
    // Magic (6) + version (2) + length (2) + header, padded with spaces and a newline to a
    // multiple of 64 bytes.
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    out
}

/// Where the data of a one-dimensional `.npy` vector starts (its header's end), for a
/// bundle's metadata; `None` when the bytes are not a `.npy` file.
pub fn vector_data_start(bytes: &[u8]) -> Option<usize> {
    if bytes.get(..6)? != b"\x93NUMPY" {
        return None;
    }
    let len = match bytes.get(6)? {
        1 => u16::from_le_bytes([*bytes.get(8)?, *bytes.get(9)?]) as usize + 10,
        2 | 3 => u32::from_le_bytes(bytes.get(8..12)?.try_into().ok()?) as usize + 12,
        _ => return None,
    };
    (len <= bytes.len()).then_some(len)
}

/// The `.npy` bytes of a float64 vector (a bundle's metadata: wavelengths, pitch).
pub fn write_vector(values: &[f64]) -> Vec<u8> {
    let mut out = header_of("<f8", &format!("({},)", values.len()));
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// The values' bytes, appended to `out`.
pub fn append(values: &[Complex64], kind: NpyType, out: &mut Vec<u8>) {
    for z in values {
        match kind {
            NpyType::Complex128 => {
                out.extend_from_slice(&z.re.to_le_bytes());
                out.extend_from_slice(&z.im.to_le_bytes());
            }
            NpyType::Complex64 => {
                out.extend_from_slice(&(z.re as f32).to_le_bytes());
                out.extend_from_slice(&(z.im as f32).to_le_bytes());
            }
        }
    }
}

/// A `.npy` file that cannot be read as a complex matrix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("not a complex .npy matrix: {0}")]
pub struct NpyError(pub String);

/// The largest magnitude of a real or imaginary part a field may hold: beyond it |z|² and
/// the sums of an FFT over up to 2^40 samples overflow to infinity.
pub const MAX_SAMPLE_ABS: f64 = 1e140;

/// How a file stores its samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Element {
    /// Complex, two f64 (`c16`).
    Complex128,
    /// Complex, two f32 (`c8`).
    Complex64,
    /// A phase map: one f64 phase in radians per sample (`f8`), read as exp(iφ).
    Phase64,
    /// A phase map of f32 phases (`f4`).
    Phase32,
}

impl Element {
    /// Bytes per sample.
    pub fn size(self) -> usize {
        match self {
            Element::Complex128 => 16,
            Element::Complex64 | Element::Phase64 => 8,
            Element::Phase32 => 4,
        }
    }

    /// The complex type the samples are written back as: the same precision.
    pub fn kind(self) -> NpyType {
        match self {
            Element::Complex128 | Element::Phase64 => NpyType::Complex128,
            Element::Complex64 | Element::Phase32 => NpyType::Complex64,
        }
    }
}

/// What a `.npy` header says: the element type, its byte order and axis order, rows, columns
/// and where the data starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Header {
    /// The complex type the samples are read as and written back as.
    pub kind: NpyType,
    /// How the file stores them.
    pub element: Element,
    /// Big-endian samples (`>`).
    pub big_endian: bool,
    /// Fortran (column-major) order.
    pub fortran: bool,
    /// Rows (the first axis).
    pub rows: usize,
    /// Columns (the second axis).
    pub columns: usize,
    /// Byte offset of the first element.
    pub data_start: usize,
}

impl Header {
    /// Bytes of the data the header announces (`None` if that overflows).
    pub fn data_len(&self) -> Option<usize> {
        self.rows
            .checked_mul(self.columns)?
            .checked_mul(self.element.size())
    }
}

/// Parse the header at the start of `bytes` (the data need not follow yet).
pub fn header(bytes: &[u8]) -> Result<Header, NpyError> {
    let bad = |m: &str| NpyError(m.to_string());
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("no NUMPY magic"));
    }
    let (major, len_bytes) = (bytes[6], if bytes[6] == 1 { 2 } else { 4 });
    if !(1..=3).contains(&major) {
        return Err(bad("unknown format version"));
    }
    let header_len = if len_bytes == 2 {
        u16::from_le_bytes([bytes[8], bytes[9]]) as usize
    } else {
        let b = bytes.get(8..12).ok_or_else(|| bad("short header"))?;
        u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize
    };
    let start = 8 + len_bytes;
    let header = std::str::from_utf8(
        bytes
            .get(start..start + header_len)
            .ok_or_else(|| bad("short header"))?,
    )
    .map_err(|_| bad("header is not text"))?;
    let Dictionary {
        element,
        big_endian,
        fortran,
        rows,
        columns,
    } = dictionary(header)?;
    Ok(Header {
        kind: element.kind(),
        element,
        big_endian,
        fortran,
        rows,
        columns,
        data_start: start + header_len,
    })
}

/// What a header's dictionary says.
struct Dictionary {
    element: Element,
    big_endian: bool,
    fortran: bool,
    rows: usize,
    columns: usize,
}

/// The dtypes read: either byte order of complex128, complex64, float64 and float32.
const DESCRS: [(&str, Element, bool); 8] = [
    ("<c16", Element::Complex128, false),
    (">c16", Element::Complex128, true),
    ("<c8", Element::Complex64, false),
    (">c8", Element::Complex64, true),
    ("<f8", Element::Phase64, false),
    (">f8", Element::Phase64, true),
    ("<f4", Element::Phase32, false),
    (">f4", Element::Phase32, true),
];

/// The header's dictionary as numpy writes it and `numpy.load` evaluates it,
/// `{'descr': '<c16', 'fortran_order': False, 'shape': (3, 4), }`: exactly these three keys,
/// each once, in any order, with spaces between the parts and trailing commas allowed. A header
/// that is anything else is refused rather than read in part (a second `shape`, or text after
/// the first, was once taken as it came).
fn dictionary(header: &str) -> Result<Dictionary, NpyError> {
    let bad = |m: String| NpyError(m);
    let mut rest = skip(header.trim_end_matches(|c: char| c.is_ascii_whitespace()))
        .strip_prefix('{')
        .and_then(|s| s.strip_suffix('}'))
        .ok_or_else(|| bad("the header is not a {...} dictionary".into()))?;
    let (mut kind, mut fortran_order, mut shape) = (None, None, None);
    while !skip(rest).is_empty() {
        let (key, after) = quoted(skip(rest))
            .ok_or_else(|| bad(format!("header: a quoted key expected at '{}'", clip(rest))))?;
        let value = skip(
            skip(after)
                .strip_prefix(':')
                .ok_or_else(|| bad(format!("header: ':' expected after '{key}'")))?,
        );
        let after = match key {
            "descr" if kind.is_none() => {
                let (descr, after) = quoted(value)
                    .ok_or_else(|| bad("header: descr is not a quoted dtype".into()))?;
                kind = Some(
                    DESCRS
                        .iter()
                        .find(|(d, ..)| *d == descr)
                        .map(|&(_, element, big)| (element, big))
                        .ok_or_else(|| {
                            bad(format!(
                                "dtype '{descr}' is not complex128, complex64 or a float64 or float32 phase map ('<c16', '<c8', '<f8', '<f4', or '>' for big-endian)"
                            ))
                        })?,
                );
                after
            }
            "fortran_order" if fortran_order.is_none() => {
                let end = value
                    .find(|c: char| !c.is_ascii_alphanumeric())
                    .unwrap_or(value.len());
                match &value[..end] {
                    "False" => fortran_order = Some(false),
                    "True" => fortran_order = Some(true),
                    other => {
                        return Err(bad(format!(
                            "header: fortran_order '{}' is not True or False",
                            clip(other)
                        )));
                    }
                }
                &value[end..]
            }
            "shape" if shape.is_none() => {
                let (dims, after) = tuple(value)?;
                shape = Some(dims);
                after
            }
            "descr" | "fortran_order" | "shape" => {
                return Err(bad(format!("header: '{key}' is given twice")));
            }
            other => {
                return Err(bad(format!(
                    "header: key '{}' is not descr, fortran_order or shape",
                    clip(other)
                )));
            }
        };
        rest = match skip(after) {
            "" => "",
            after => after
                .strip_prefix(',')
                .ok_or_else(|| bad(format!("header: ',' expected at '{}'", clip(after))))?,
        };
    }
    let (element, big_endian) = kind.ok_or_else(|| bad("header: no descr (dtype)".into()))?;
    let fortran = fortran_order.ok_or_else(|| bad("header: no fortran_order".into()))?;
    let shape = shape.ok_or_else(|| bad("no shape".into()))?;
    let [rows, columns] = shape[..] else {
        return Err(bad("not two-dimensional".into()));
    };
    Ok(Dictionary {
        element,
        big_endian,
        fortran,
        rows,
        columns,
    })
}

/// `text` without its leading ASCII whitespace (the only whitespace a Python literal has).
fn skip(text: &str) -> &str {
    text.trim_start_matches(|c: char| c.is_ascii_whitespace())
}

/// At most the first 20 characters of `text`, for messages.
fn clip(text: &str) -> &str {
    text.char_indices()
        .nth(20)
        .map_or(text, |(i, _)| &text[..i])
}

/// A string in single or double quotes at the start of `text`, and what follows it.
fn quoted(text: &str) -> Option<(&str, &str)> {
    let quote = text.chars().next().filter(|&c| c == '\'' || c == '"')?;
    let end = text[1..].find(quote)? + 1;
    Some((&text[1..end], &text[end + 1..]))
}

/// A tuple of whole numbers at the start of `text`, `(3, 4)` (a trailing comma allowed, `()`
/// empty), and what follows it.
fn tuple(text: &str) -> Result<(Vec<usize>, &str), NpyError> {
    let bad = || {
        NpyError(format!(
            "header: shape '{}' is not a tuple of whole numbers",
            clip(text)
        ))
    };
    let inner = text.strip_prefix('(').ok_or_else(bad)?;
    let end = inner.find(')').ok_or_else(bad)?;
    let (inner, after) = (&inner[..end], &inner[end + 1..]);
    if skip(inner).is_empty() {
        return Ok((Vec::new(), after));
    }
    let mut parts: Vec<&str> = inner.split(',').map(skip).collect();
    if parts.len() > 1 && parts.last().is_some_and(|p| p.is_empty()) {
        parts.pop();
    }
    let dims = parts
        .iter()
        .map(|p| {
            let p = p.trim_end_matches(|c: char| c.is_ascii_whitespace());
            if p.is_empty() || !p.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            p.parse::<usize>()
                .map_err(|_| NpyError(format!("header: shape dimension {p} is too large")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((dims, after))
}

/// Read a complex matrix (or a phase map, as exp(iφ)) in C order: (values, rows, columns).
/// Every sample must be finite and within [`MAX_SAMPLE_ABS`]; the first that is not is
/// named by its index.
pub fn read(bytes: &[u8]) -> Result<(Vec<Complex64>, usize, usize), NpyError> {
    let bad = |m: &str| NpyError(m.to_string());
    let h = header(bytes)?;
    let (rows, columns) = (h.rows, h.columns);
    let data = &bytes[h.data_start..];
    if Some(data.len()) != h.data_len() {
        return Err(bad("data length does not match the shape"));
    }
    let f64_of = |c: &[u8]| {
        let b: [u8; 8] = c.try_into().expect("8 bytes");
        if h.big_endian {
            f64::from_be_bytes(b)
        } else {
            f64::from_le_bytes(b)
        }
    };
    let f32_of = |c: &[u8]| {
        let b: [u8; 4] = c.try_into().expect("4 bytes");
        f64::from(if h.big_endian {
            f32::from_be_bytes(b)
        } else {
            f32::from_le_bytes(b)
        })
    };
    let stored = data
        .chunks_exact(h.element.size())
        .map(|c| match h.element {
            Element::Complex128 => Complex64::new(f64_of(&c[..8]), f64_of(&c[8..])),
            Element::Complex64 => Complex64::new(f32_of(&c[..4]), f32_of(&c[4..])),
            Element::Phase64 => Complex64::from_polar(1.0, f64_of(c)),
            Element::Phase32 => Complex64::from_polar(1.0, f32_of(c)),
        });
    let values: Vec<Complex64> = if h.fortran {
        // Column-major: sample (row j, column i) is stored at i·rows + j.
        let stored: Vec<Complex64> = stored.collect();
        (0..rows * columns)
            .map(|k| stored[(k % columns) * rows + k / columns])
            .collect()
    } else {
        stored.collect()
    };
    if let Some((k, z)) = values
        .iter()
        .enumerate()
        .find(|(_, z)| !(z.re.abs() <= MAX_SAMPLE_ABS && z.im.abs() <= MAX_SAMPLE_ABS))
    {
        let what = if z.re.is_nan() || z.im.is_nan() {
            "is NaN".to_string()
        } else if z.re.is_infinite() || z.im.is_infinite() {
            "is infinite".to_string()
        } else {
            format!("holds {z}, above the {MAX_SAMPLE_ABS:e} limit of each part")
        };
        return Err(NpyError(format!(
            "sample {k} (row {}, column {}) {what}; every sample must be finite",
            k / columns.max(1),
            k % columns.max(1)
        )));
    }
    Ok((values, rows, columns))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_round_trips_and_has_the_documented_layout() {
        let values: Vec<Complex64> = (0..12)
            .map(|k| Complex64::new(k as f64 * 0.5, -(k as f64)))
            .collect();
        for kind in [NpyType::Complex128, NpyType::Complex64] {
            let bytes = write(&values, 3, 4, kind);
            assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
            let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
            assert_eq!(
                (10 + header_len) % 64,
                0,
                "data starts on a 64-byte boundary"
            );
            assert_eq!(bytes[10 + header_len - 1], b'\n');
            let (back, rows, columns) = read(&bytes).unwrap();
            assert_eq!((rows, columns), (3, 4));
            assert_eq!(back, values, "values this simple are exact in both types");
        }
        assert!(read(b"not numpy").is_err());
    }

    /// The layouts other tools write, built byte by byte here: big-endian, Fortran order, and
    /// float phase maps; each read as the same C-order complex matrix.
    #[test]
    fn other_tools_layouts_are_read_as_the_same_matrix() {
        let file = |descr: &str, fortran: bool, data: Vec<u8>| {
            let mut text = format!(
                "{{'descr': '{descr}', 'fortran_order': {}, 'shape': (2, 3), }}",
                if fortran { "True" } else { "False" }
            );
            while (10 + text.len() + 1) % 64 != 0 {
                text.push(' ');
            }
            text.push('\n');
            let mut out = b"\x93NUMPY\x01\x00".to_vec();
            out.extend_from_slice(&(text.len() as u16).to_le_bytes());
            out.extend_from_slice(text.as_bytes());
            out.extend_from_slice(&data);
            out
        };
        // The matrix [[0, 1, 2], [3, 4, 5]] + i·[[0, -1, ...]].
        let want: Vec<Complex64> = (0..6)
            .map(|k| Complex64::new(k as f64, -(k as f64)))
            .collect();
        let c_order: Vec<usize> = (0..6).collect();
        let f_order = [0usize, 3, 1, 4, 2, 5];
        for (fortran, order) in [(false, &c_order[..]), (true, &f_order[..])] {
            let be: Vec<u8> = order
                .iter()
                .flat_map(|&k| [want[k].re.to_be_bytes(), want[k].im.to_be_bytes()].concat())
                .collect();
            let (got, rows, columns) = read(&file(">c16", fortran, be)).unwrap();
            assert_eq!((rows, columns, &got), (2, 3, &want), "fortran {fortran}");
            let be32: Vec<u8> = order
                .iter()
                .flat_map(|&k| {
                    [
                        (want[k].re as f32).to_be_bytes(),
                        (want[k].im as f32).to_be_bytes(),
                    ]
                    .concat()
                })
                .collect();
            assert_eq!(read(&file(">c8", fortran, be32)).unwrap().0, want);
            assert_eq!(
                header(&file(">c8", fortran, Vec::new())).unwrap().kind,
                NpyType::Complex64
            );
        }
        // A float32 phase map: exp(iφ) per sample, little- and big-endian.
        let phases = [0.0f32, 0.5, 1.0, 2.0, -3.0, 6.0];
        for big in [false, true] {
            let data: Vec<u8> = phases
                .iter()
                .flat_map(|p| {
                    if big {
                        p.to_be_bytes()
                    } else {
                        p.to_le_bytes()
                    }
                })
                .collect();
            let (got, ..) = read(&file(if big { ">f4" } else { "<f4" }, false, data)).unwrap();
            for (z, &p) in got.iter().zip(&phases) {
                assert_eq!(*z, Complex64::from_polar(1.0, p as f64));
            }
        }
        // What it still refuses: another dtype, a short phase map.
        assert!(
            read(&file("<i4", false, vec![0; 24]))
                .unwrap_err()
                .0
                .contains("'<i4'")
        );
        assert!(
            read(&file("<f8", false, vec![0; 24])).is_err(),
            "6 f8 are 48 bytes"
        );
    }
}
