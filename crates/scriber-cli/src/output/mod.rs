//! The files a run writes, one module each, and the one way they are written: the whole set
//! goes into a staging folder beside the output folder and is swapped in at the end
//! ([`set`]), so a run killed at any moment, a full disk or an unwritable file leaves the
//! previous set whole. Within it each file is still written to a temporary sibling and
//! renamed over the destination, so that a file is never seen half written.
//!
//! - [`run`], the typed record of a run ([`run::DrawRun`]): every output below is a view of
//!   it, and its verdict is computed once.
//! - [`recorder`], the one per-sample recorder: one torque envelope, the pen's trace, the
//!   report's replay.
//! - [`names`], the output files' names, written once.
//! - [`set`], the output folder replaced as a whole, the user's own files carried over.
//! - [`terminal`], the tables and lines `scriber draw` prints.
//! - [`csv`], `trajectory.csv`: one column table drives the header and the rows.
//! - [`decimate`], every display decimation (the torque envelope, min/max runs, thinning).
//! - [`figures`], the PNG and SVG plots: joint torques over time, the shape on the wall.
//! - [`report`], `report.html`: the verdict, the summary, interactive plots, the 3D replay.
//! - [`json`], `summary.json`: the library's typed summary and verdict as typed records.

pub mod csv;
pub mod decimate;
pub mod figures;
pub mod json;
pub mod names;
pub mod recorder;
pub mod report;
pub mod run;
pub mod set;
pub mod terminal;

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `contents` to `path` atomically.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_atomic_with(path, |file| file.write_all(contents).map_err(Into::into))
}

/// Creates a temporary file beside `path`, lets `fill` write it, then renames it over
/// `path`. On error the temporary file is removed and `path` is untouched.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut std::io::BufWriter<&std::fs::File>) -> Result<()>,
{
    let staged = Staged::beside(path, "")?;
    {
        let mut writer = std::io::BufWriter::new(staged.file());
        fill(&mut writer).with_context(|| format!("cannot write {}", set::shown(path).display()))?;
        writer
            .flush()
            .with_context(|| format!("cannot write {}", set::shown(path).display()))?;
    }
    staged.commit()
}

/// A file being written beside its destination, which it replaces on [`Staged::commit`];
/// dropped uncommitted, it is removed and the destination stays as it was. Several staged
/// files are committed together when all of them are written (a figure's SVG and PNG).
pub struct Staged {
    temp: tempfile::NamedTempFile,
    destination: PathBuf,
}

impl Staged {
    /// An empty temporary file in the directory of `destination`, its name ending in
    /// `suffix` (encoders that choose the format by extension need it).
    pub fn beside(destination: &Path, suffix: &str) -> Result<Self> {
        let dir = match destination.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let temp = tempfile::Builder::new()
            .prefix(".scriber-")
            .suffix(suffix)
            .tempfile_in(dir)
            .with_context(|| {
                format!(
                    "cannot create a temporary file in {} for {}",
                    set::shown(dir).display(),
                    set::shown(destination).display()
                )
            })?;
        Ok(Staged {
            temp,
            destination: destination.to_path_buf(),
        })
    }

    /// Where the temporary file is.
    pub fn path(&self) -> &Path {
        self.temp.path()
    }

    /// The temporary file, open for writing.
    pub fn file(&self) -> &std::fs::File {
        self.temp.as_file()
    }

    /// Renames the temporary file over the destination.
    pub fn commit(self) -> Result<()> {
        let path = &self.destination;
        // Temporary files are private (0600); the result should be an ordinary file, or keep
        // the permissions of the file it replaces.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(path)
                .map(|m| m.permissions().mode() & 0o777)
                .unwrap_or(0o644);
            std::fs::set_permissions(self.temp.path(), std::fs::Permissions::from_mode(mode)).with_context(
                || {
                    format!(
                        "cannot set the permissions of {}",
                        set::shown(self.temp.path()).display()
                    )
                },
            )?;
        }
        self.temp
            .persist(path)
            .with_context(|| format!("cannot replace {}", set::shown(path).display()))?;
        Ok(())
    }
}
