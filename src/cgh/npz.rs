//! `.npz` bundles (NumPy's `savez`: a zip archive of `.npy` files, stored uncompressed) of a
//! design's holograms: one entry `hologram_<nm>nm` per wavelength, complex, rows × columns,
//! beside the float64 vectors `wavelength_nm` and `pitch_um`, so that
//! `numpy.load("hologram.npz")` gives every wavelength with its metadata. Read back entry by
//! entry through the `.npy` reader ([`super::npy`]); a compressed bundle (`savez_compressed`)
//! is read too. The archive itself is the `zip` crate's.

use std::io::{Read, Seek, Write};

use num_complex::Complex64;

use super::npy::{self, NpyError};

/// The most bytes one entry may unpack to: as much as one propagation may take.
pub const MAX_ENTRY_BYTES: u64 = 8 << 30;

/// The entry name of a wavelength's hologram.
pub fn entry_name(wavelength_nm: f64) -> String {
    format!("hologram_{}nm", wavelength_nm.round() as u32)
}

/// Write a bundle: each `(name, npy bytes)` as `name.npy`, stored, in order.
pub fn write<W: Write + Seek>(out: W, entries: &[(String, Vec<u8>)]) -> Result<W, NpyError> {
    let zip_error = |e: zip::result::ZipError| NpyError(format!("writing the bundle: {e}"));
    let mut zip = zip::ZipWriter::new(out);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(
            entries
                .iter()
                .any(|(_, b)| b.len() as u64 >= u32::MAX as u64),
        );
    for (name, bytes) in entries {
        zip.start_file(format!("{name}.npy"), options)
            .map_err(zip_error)?;
        zip.write_all(bytes)
            .map_err(|e| NpyError(format!("writing the bundle: {e}")))?;
    }
    zip.finish().map_err(zip_error)
}

/// The entries of a bundle's wavelengths and metadata, as bytes of `.npy` files.
pub struct Bundle<R: Read + Seek> {
    archive: zip::ZipArchive<R>,
}

impl<R: Read + Seek> Bundle<R> {
    /// Open a bundle (the zip's directory is read; no entry yet).
    pub fn open(reader: R) -> Result<Self, NpyError> {
        zip::ZipArchive::new(reader)
            .map(|archive| Bundle { archive })
            .map_err(|e| NpyError(format!("not an .npz bundle: {e}")))
    }

    /// The names of its arrays (without `.npy`).
    pub fn names(&self) -> Vec<String> {
        self.archive
            .file_names()
            .filter_map(|n| n.ok()?.strip_suffix(".npy").map(str::to_owned))
            .collect()
    }

    /// The `.npy` bytes of array `name`, `None` when the bundle has none of that name; an
    /// entry that would unpack past [`MAX_ENTRY_BYTES`] is refused before it is read.
    pub fn bytes(&mut self, name: &str) -> Result<Option<Vec<u8>>, NpyError> {
        let mut entry = match self.archive.by_name(&format!("{name}.npy")) {
            Ok(entry) => entry,
            Err(zip::result::ZipError::FileNotFound) => return Ok(None),
            Err(e) => return Err(NpyError(format!("{name}: {e}"))),
        };
        let size = entry.size();
        if size > MAX_ENTRY_BYTES {
            return Err(NpyError(format!(
                "{name}: unpacks to {size} bytes, above the {MAX_ENTRY_BYTES}-byte limit of one field"
            )));
        }
        // Read no more than the entry says it holds (a lying header cannot make it more).
        let mut bytes = Vec::with_capacity(size.min(1 << 26) as usize);
        entry
            .by_ref()
            .take(size)
            .read_to_end(&mut bytes)
            .map_err(|e| NpyError(format!("{name}: {e}")))?;
        Ok(Some(bytes))
    }

    /// A little-endian float64 vector of the metadata (`wavelength_nm`, `pitch_um`): its
    /// values (the matrix reader takes two-dimensional arrays only).
    pub fn vector(&mut self, name: &str) -> Result<Option<Vec<f64>>, NpyError> {
        let Some(bytes) = self.bytes(name)? else {
            return Ok(None);
        };
        let not = || NpyError(format!("{name}: not a little-endian float64 vector"));
        let start = npy::vector_data_start(&bytes).ok_or_else(not)?;
        let header = String::from_utf8_lossy(&bytes[..start]);
        if !header.contains("'<f8'") || !header.contains(",)") || (bytes.len() - start) % 8 != 0 {
            return Err(not());
        }
        Ok(Some(
            bytes[start..]
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect(),
        ))
    }

    /// The hologram of one wavelength: (values, rows, columns), `None` when it has none.
    pub fn hologram(
        &mut self,
        wavelength_nm: f64,
    ) -> Result<Option<(Vec<Complex64>, usize, usize)>, NpyError> {
        let name = entry_name(wavelength_nm);
        match self.bytes(&name)? {
            None => Ok(None),
            Some(bytes) => npy::read(&bytes)
                .map(Some)
                .map_err(|e| NpyError(format!("{name}: {}", e.0))),
        }
    }
}

/// The bundle of a design's holograms: `(wavelength_nm, npy bytes)` per wavelength, and the
/// pitch; the entries [`write`] takes.
pub fn hologram_entries(holograms: Vec<(f64, Vec<u8>)>, pitch_um: f64) -> Vec<(String, Vec<u8>)> {
    let wavelengths: Vec<f64> = holograms.iter().map(|(nm, _)| *nm).collect();
    let mut entries: Vec<(String, Vec<u8>)> = holograms
        .into_iter()
        .map(|(nm, bytes)| (entry_name(nm), bytes))
        .collect();
    entries.push(("wavelength_nm".into(), npy::write_vector(&wavelengths)));
    entries.push(("pitch_um".into(), npy::write_vector(&[pitch_um])));
    entries
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cgh::npy::NpyType;

    #[test]
    fn a_bundle_round_trips_its_holograms_and_metadata() {
        let field: Vec<Complex64> = (0..6).map(|k| Complex64::new(k as f64, 0.5)).collect();
        let entries = hologram_entries(
            vec![
                (642.0, npy::write(&field, 2, 3, NpyType::Complex128)),
                (515.0, npy::write(&field, 2, 3, NpyType::Complex64)),
            ],
            6.0,
        );
        let bytes = write(std::io::Cursor::new(Vec::new()), &entries)
            .unwrap()
            .into_inner();
        // A zip: local file header magic, then the first entry's name.
        assert_eq!(&bytes[..4], b"PK\x03\x04");
        let mut bundle = Bundle::open(std::io::Cursor::new(bytes)).unwrap();
        let mut names = bundle.names();
        names.sort();
        assert_eq!(
            names,
            [
                "hologram_515nm",
                "hologram_642nm",
                "pitch_um",
                "wavelength_nm"
            ]
        );
        assert_eq!(
            bundle.vector("wavelength_nm").unwrap(),
            Some(vec![642.0, 515.0])
        );
        assert_eq!(bundle.vector("pitch_um").unwrap(), Some(vec![6.0]));
        assert_eq!(bundle.hologram(642.0).unwrap(), Some((field.clone(), 2, 3)));
        assert_eq!(
            bundle.hologram(515.0).unwrap().unwrap().0,
            field,
            "exact in f32 too"
        );
        assert_eq!(bundle.hologram(442.0).unwrap(), None);
        // It can fail: not a zip.
        assert!(Bundle::open(std::io::Cursor::new(b"not a zip".to_vec())).is_err());
    }
}
