//! Reading input files with bounded work.
//!
//! Every reader of a user's file (scenario, robot file, URDF, SVG) goes through
//! [`read_text_file`] or [`read_file_bytes`]: they accept only regular files (not a
//! directory, a FIFO, a socket or a device such as `/dev/zero`) of at most a bound, and read
//! at most one byte beyond it, so a wrong path costs milliseconds, not gigabytes. The size
//! reported by the file system is not trusted alone (a file may grow, `/proc` files report
//! 0): the bound is enforced on the bytes actually read.
//!
//! | file | bound |
//! | --- | --- |
//! | scenario, robot file (TOML) | [`MAX_SCENARIO_BYTES`], [`MAX_ROBOT_FILE_BYTES`]: 16 MiB |
//! | URDF, SVG | [`MAX_URDF_BYTES`], [`MAX_SVG_BYTES`]: 64 MiB |

use crate::error::{ReadError, ReadFailure, Result};
use std::io::Read;
use std::path::Path;

/// Largest scenario file read, bytes (16 MiB; the examples are a few kB).
pub const MAX_SCENARIO_BYTES: u64 = 16 << 20;
/// Largest TOML robot file read, bytes (16 MiB).
pub const MAX_ROBOT_FILE_BYTES: u64 = 16 << 20;
/// Largest URDF file read, bytes (64 MiB; a maker's URDF with inline geometry can be large).
pub const MAX_URDF_BYTES: u64 = 64 << 20;
/// Largest SVG file read, bytes (64 MiB).
pub const MAX_SVG_BYTES: u64 = 64 << 20;

/// The bytes of the regular file at `path`, at most `max_bytes` of them.
///
/// `what` names the kind of file in errors (`scenario`, `robot file`, ...).
///
/// # Errors
/// [`Error::Read`](crate::Error::Read) naming the path when the file cannot be opened or
/// read, is not a regular file (saying what it is), or is larger than `max_bytes` (saying the
/// limit).
pub fn read_file_bytes(path: &Path, what: &str, max_bytes: u64) -> Result<Vec<u8>> {
    let refuse = |failure: ReadFailure| ReadError {
        path: path.to_path_buf(),
        what: what.to_string(),
        failure,
    };
    let fail = |e: std::io::Error| refuse(ReadFailure::Io(e));
    // Checked before opening: opening a FIFO for reading blocks until a writer comes.
    let kind = std::fs::metadata(path).map_err(fail)?.file_type();
    if !kind.is_file() {
        return Err(refuse(ReadFailure::NotRegularFile(describe_file_type(kind))).into());
    }
    let mut file = std::fs::File::open(path).map_err(fail)?;
    // Again on the opened file, in case the path was replaced in between.
    let kind = file.metadata().map_err(fail)?.file_type();
    if !kind.is_file() {
        return Err(refuse(ReadFailure::NotRegularFile(describe_file_type(kind))).into());
    }
    let mut bytes = Vec::new();
    file.by_ref()
        .take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(fail)?;
    if bytes.len() as u64 > max_bytes {
        return Err(refuse(ReadFailure::TooLarge {
            what: what.to_string(),
            limit_bytes: max_bytes,
        })
        .into());
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file at `path`, at most `max_bytes` long; see
/// [`read_file_bytes`].
///
/// # Errors
/// As [`read_file_bytes`], and [`Error::Read`](crate::Error::Read) when the file is not
/// UTF-8 text.
pub fn read_text_file(path: &Path, what: &str, max_bytes: u64) -> Result<String> {
    let bytes = read_file_bytes(path, what, max_bytes)?;
    String::from_utf8(bytes).map_err(|e| {
        ReadError {
            path: path.to_path_buf(),
            what: what.to_string(),
            failure: ReadFailure::NotUtf8 {
                offset: e.utf8_error().valid_up_to(),
            },
        }
        .into()
    })
}

fn describe_file_type(kind: std::fs::FileType) -> &'static str {
    if kind.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if kind.is_char_device() {
            return "a character device";
        }
        if kind.is_block_device() {
            return "a block device";
        }
        if kind.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_a_file_up_to_the_bound_and_not_beyond() {
        let dir = std::env::temp_dir().join(format!("scriber-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ten.txt");
        std::fs::write(&path, "0123456789").unwrap();
        assert_eq!(read_text_file(&path, "scenario", 10).unwrap(), "0123456789");
        let message = read_text_file(&path, "scenario", 9).unwrap_err().to_string();
        assert!(message.contains("ten.txt"), "{message}");
        assert!(
            message.contains("larger than the limit for scenarios, 9 bytes"),
            "{message}"
        );
        std::fs::write(&path, [b'a', 0xff, b'b']).unwrap();
        let message = read_text_file(&path, "scenario", 10).unwrap_err().to_string();
        assert!(
            message.contains("not UTF-8 text (invalid byte at offset 1)"),
            "{message}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
