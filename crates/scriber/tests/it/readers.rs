//! Every reader of a user's file accepts only regular files up to its bound
//! ([`scriber::io`]): a device, a FIFO, a directory or a file above the bound fails at once
//! with an error naming the file and the limit, before any real reading.
//!
//! "At once" is checked as well under a second: reading `/dev/zero` up to the old behaviour
//! (until memory ran out) took many seconds and gigabytes; reading one byte beyond a 64 MiB
//! bound takes tens of milliseconds.

use scriber::io::{MAX_ROBOT_FILE_BYTES, MAX_SCENARIO_BYTES, MAX_SVG_BYTES, MAX_URDF_BYTES};
use scriber::model::{catalog, robot_file, urdf};
use scriber::task::scenario::Scenario;
use scriber::task::svg::{svg_strokes, SvgOptions};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scriber-readers-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The error message of every reader given `path`, each with how long it took.
fn messages(path: &Path) -> Vec<(&'static str, String, Duration)> {
    let mut out = Vec::new();
    let mut run = |what: &'static str, f: &dyn Fn() -> Option<String>| {
        let start = Instant::now();
        let message = f().unwrap_or_else(|| panic!("{what} accepted {}", path.display()));
        out.push((what, message, start.elapsed()));
    };
    run("scenario", &|| Scenario::load(path).err().map(|e| e.to_string()));
    run("robot file", &|| {
        robot_file::load(path).err().map(|e| e.to_string())
    });
    run("robot named in a scenario", &|| {
        catalog::resolve_with(path.to_str().unwrap(), None, Path::new("."))
            .err()
            .map(|e| e.to_string())
    });
    run("URDF file", &|| {
        urdf::load(path, None).err().map(|e| e.to_string())
    });
    let options = SvgOptions {
        width: Some(0.1),
        ..SvgOptions::default()
    };
    run("SVG file", &|| {
        svg_strokes(path, &options).err().map(|e| e.to_string())
    });
    out
}

fn assert_all_say(path: &Path, words: &[&str]) {
    for (what, message, took) in messages(path) {
        assert!(message.contains(&path.display().to_string()), "{what}: {message}");
        for word in words {
            assert!(message.contains(word), "{what}: `{word}` missing from: {message}");
        }
        assert!(took < Duration::from_secs(1), "{what} took {took:?}: {message}");
    }
}

#[test]
#[cfg(target_os = "linux")]
fn dev_zero_fails_fast_for_every_reader() {
    assert_all_say(
        Path::new("/dev/zero"),
        &["a character device, not a regular file"],
    );
}

#[test]
fn a_directory_is_refused_by_every_reader() {
    let dir = scratch("dir");
    assert_all_say(&dir, &["a directory, not a regular file"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
#[cfg(unix)]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = scratch("fifo");
    let fifo = dir.join("pipe.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !matches!(made, Ok(status) if status.success()) {
        eprintln!("skipped: no mkfifo on this machine");
        return;
    }
    // Opening a FIFO for reading would block for ever with no writer: the readers must not.
    assert_all_say(&fifo, &["a FIFO (named pipe), not a regular file"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn files_above_the_bound_are_refused_naming_the_limit() {
    let dir = scratch("big");
    // Sparse: one byte above each bound costs no disk. The bounds are what the docs say.
    assert_eq!(MAX_SCENARIO_BYTES, 16 << 20);
    assert_eq!(MAX_ROBOT_FILE_BYTES, 16 << 20);
    assert_eq!(MAX_URDF_BYTES, 64 << 20);
    assert_eq!(MAX_SVG_BYTES, 64 << 20);
    let toml = dir.join("huge.toml");
    std::fs::File::create(&toml)
        .unwrap()
        .set_len(MAX_SCENARIO_BYTES + 1)
        .unwrap();
    let message = Scenario::load(&toml).unwrap_err().to_string();
    assert!(
        message.contains("larger than the limit for scenarios, 16 MiB (16777216 bytes)"),
        "{message}"
    );
    let message = robot_file::load(&toml).unwrap_err().to_string();
    assert!(
        message.contains("larger than the limit for robot files, 16 MiB"),
        "{message}"
    );
    // Named from a scenario: the TOML robot file is held to its 16 MiB, not the URDF's 64.
    let message = catalog::resolve_with("huge.toml", None, &dir)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("larger than the limit for robot files, 16 MiB"),
        "{message}"
    );
    // Exactly at the bound is read (and then fails as a bad file, not for its size).
    std::fs::File::create(&toml)
        .unwrap()
        .set_len(MAX_SCENARIO_BYTES)
        .unwrap();
    let message = Scenario::load(&toml).unwrap_err().to_string();
    assert!(!message.contains("larger than"), "{message}");

    let big = dir.join("huge.urdf");
    std::fs::File::create(&big)
        .unwrap()
        .set_len(MAX_URDF_BYTES + 1)
        .unwrap();
    let message = urdf::load(&big, None).unwrap_err().to_string();
    assert!(
        message.contains("larger than the limit for URDF files, 64 MiB (67108864 bytes)"),
        "{message}"
    );
    let options = SvgOptions {
        width: Some(0.1),
        ..SvgOptions::default()
    };
    let message = svg_strokes(&big, &options).unwrap_err().to_string();
    assert!(
        message.contains("larger than the limit for SVG files, 64 MiB"),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scenario_naming_dev_zero_as_its_robot_fails_fast() {
    let dir = scratch("robot-key");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, "robot = \"/dev/zero\"\n").unwrap();
    let start = Instant::now();
    let message = Scenario::load(&scenario).unwrap_err().to_string();
    assert!(start.elapsed() < Duration::from_secs(1));
    if cfg!(target_os = "linux") {
        assert!(message.contains("/dev/zero"), "{message}");
        assert!(message.contains("not a regular file"), "{message}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
