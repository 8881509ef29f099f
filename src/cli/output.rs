//! What the commands write: files, atomically (a temporary file, then a rename), PNGs through
//! the library's one encoder, CSV tables from serializable rows, and the progress bar on
//! stderr.

use std::fs;
use std::io::{IsTerminal, Write};
use std::path::Path;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;

/// Write `bytes` to `path` atomically: a temporary file in the same folder, then a rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write(bytes)?;
    f.commit()
}

/// A file written in parts and put in place whole: a temporary file in the same folder, opened
/// with O_EXCL, renamed onto the path by [`AtomicFile::commit`]; removed if never committed
/// (an error or an interruption leaves the path as it was).
pub struct AtomicFile {
    path: std::path::PathBuf,
    tmp: std::path::PathBuf,
    file: Option<std::io::BufWriter<fs::File>>,
}

impl AtomicFile {
    /// Open a fresh temporary file beside `path`.
    pub fn create(path: &Path) -> anyhow::Result<AtomicFile> {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let file_name = path.file_name().context("a file name")?.to_string_lossy();
        // A fresh name, opened with O_EXCL: never a file (or a symlink) planted under it.
        let mut tmp = dir.join(format!(".{file_name}.tmp-{}", std::process::id()));
        let mut attempt = 0u32;
        let opened = loop {
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&tmp)
            {
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 64 => {
                    attempt += 1;
                    let nanos = std::time::SystemTime::now()
                        .duration_since(std::time::UNIX_EPOCH)
                        .map_or(0, |d| d.subsec_nanos());
                    tmp = dir.join(format!(
                        ".{file_name}.tmp-{}-{attempt}-{nanos}",
                        std::process::id()
                    ));
                }
                other => break other,
            }
        };
        let file = opened.with_context(|| format!("writing {}", path.display()))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            file: Some(std::io::BufWriter::with_capacity(1 << 20, file)),
        })
    }

    /// Append bytes.
    pub fn write(&mut self, bytes: &[u8]) -> anyhow::Result<()> {
        let f = self.file.as_mut().context("a file still open")?;
        f.write_all(bytes)
            .with_context(|| format!("writing {}", self.path.display()))
    }

    /// Flush, sync and rename onto the path.
    pub fn commit(mut self) -> anyhow::Result<()> {
        let f = self.file.take().context("a file still open")?;
        let result = (|| -> std::io::Result<()> {
            let f = f.into_inner().map_err(|e| e.into_error())?;
            f.sync_all()?;
            fs::rename(&self.tmp, &self.path)
        })();
        result.with_context(|| format!("writing {}", self.path.display()))
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not committed, or the rename failed: the temporary file goes.
        if self.file.is_some() || self.tmp.exists() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Refuse, before any work, an output file that could not be written: a folder that does not
/// exist or cannot be written, or a path that is a folder (`field` names the flag).
pub fn check_output_file(field: &str, path: &Path) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if path.is_dir() {
        anyhow::bail!("{field}: {} is a folder; name a file", path.display());
    }
    if !dir.is_dir() {
        anyhow::bail!(
            "{field}: the folder {} of {} does not exist",
            dir.display(),
            path.display()
        );
    }
    let probe = dir.join(format!(".holodesign-probe-{}", std::process::id()));
    fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .with_context(|| format!("{field}: cannot write into {}", dir.display()))?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

/// Write `image` to `path` as a PNG ([`holodesign::plot::encode_png`]), atomically.
pub fn write_png(path: &Path, image: impl Into<image::DynamicImage>) -> anyhow::Result<()> {
    let png = holodesign::plot::encode_png(&image.into())
        .with_context(|| format!("encoding {} as PNG", path.display()))?;
    write_atomic(path, &png)
}

/// Write a validation's pictures into the folder `dir` (made if missing), each atomically;
/// the sheet's path.
pub fn write_pictures(
    dir: &Path,
    pictures: &holodesign::validate::pictures::Pictures,
    title: &str,
    columns: &[holodesign::validate::pictures::Column],
) -> anyhow::Result<std::path::PathBuf> {
    fs::create_dir_all(dir).with_context(|| format!("pictures: creating {}", dir.display()))?;
    let files = pictures
        .files(&pictures.title(title), columns)
        .context("pictures: drawing them")?;
    for (name, png) in &files {
        write_atomic(&dir.join(name), png)?;
    }
    Ok(dir.join("contact_sheet.png"))
}

/// Write `rows` to `path` as CSV (a header from the field names, then one line per row),
/// atomically.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> anyhow::Result<()> {
    let mut csv = csv::Writer::from_writer(Vec::new());
    for row in rows {
        csv.serialize(row)?;
    }
    write_atomic(path, &csv.into_inner()?)
}

/// A progress bar over `steps` steps, each one of `unit` ("rows", "steps"), on stderr;
/// hidden when `quiet` or when stderr is not a terminal. Its prefix (empty unless set) names
/// the run, its message the step under way.
pub fn progress_bar(steps: u64, unit: &str, quiet: bool) -> ProgressBar {
    let bar = if quiet || !std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::hidden())
    } else {
        ProgressBar::new(steps)
    };
    let template = format!(
        "{{prefix}} [{{bar:40}}] {{pos}}/{{len}} {unit}, {{elapsed}} elapsed, eta {{eta}} {{msg}}"
    );
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Item 6 of issue 15: a symlink planted at the temporary name (which holds the pid)
    /// made the write go through it and overwrite another file.
    #[cfg(unix)]
    #[test]
    fn a_planted_symlink_at_the_temporary_name_is_not_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim.txt");
        fs::write(&victim, b"keep me").unwrap();
        let planted = dir
            .path()
            .join(format!(".out.json.tmp-{}", std::process::id()));
        std::os::unix::fs::symlink(&victim, &planted).unwrap();
        let target = dir.path().join("out.json");
        write_atomic(&target, b"new").unwrap();
        assert_eq!(fs::read(&victim).unwrap(), b"keep me");
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert!(
            !fs::symlink_metadata(&target)
                .unwrap()
                .file_type()
                .is_symlink()
        );
    }
}
