//! Faults while `scriber draw` writes its outputs: a run killed with SIGKILL, interrupted
//! with SIGINT or SIGTERM, a full disk, a read-only folder. Each must leave the previous set
//! of outputs byte for byte as it was, and no temporary folder once the run is over (a killed
//! run's is removed by the next run into the same folder).
//!
//! The disk tests mount a small tmpfs, which needs root on Linux; elsewhere they say why they
//! are skipped and return.

use crate::common::scriber;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Output, Stdio};
use std::time::{Duration, Instant};
use tempfile::TempDir;

fn temp_dir() -> TempDir {
    tempfile::Builder::new()
        .prefix("scriber-faults-")
        .tempdir()
        .expect("a temporary folder")
}

/// The tests' short scenario with `samples` samples a segment, written into `dir`.
fn scenario(dir: &Path, samples: u64) -> PathBuf {
    let tiny = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/tiny.toml");
    let text = std::fs::read_to_string(tiny).expect("tiny.toml");
    let text = text.replace(
        "samples_per_segment = 10",
        &format!("samples_per_segment = {samples}"),
    );
    assert!(text.contains(&format!("samples_per_segment = {samples}")));
    let path = dir.join(format!("run-{samples}.toml"));
    std::fs::write(&path, text).expect("write the scenario");
    path
}

/// Every file under `dir`, by relative path, with its bytes.
fn read_tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, files: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).expect("read the folder") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                walk(root, &path, files);
            } else {
                let name = path.strip_prefix(root).unwrap().to_string_lossy().into_owned();
                files.insert(name, std::fs::read(&path).expect("read a file"));
            }
        }
    }
    let mut files = BTreeMap::new();
    walk(dir, dir, &mut files);
    files
}

/// The staging folders of runs into `parent/out`.
fn staging_folders(parent: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(parent)
        .expect("read the parent folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(".out.scriber-"))
        })
        .collect()
}

fn draw(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    scriber()
        .arg("draw")
        .arg(scenario)
        .args(["--quiet", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("scriber runs")
}

fn assert_success(output: &Output) {
    assert!(
        output.status.success(),
        "scriber failed: {:?}\n{}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
}

/// A previous, complete set of outputs in `parent/out`, with a file of the user's.
fn previous_set(parent: &Path, extra: &[&str]) -> (PathBuf, BTreeMap<String, Vec<u8>>) {
    let out = parent.join("out");
    assert_success(&draw(&scenario(parent, 10), &out, extra));
    std::fs::write(out.join("notes.txt"), "my notes\n").unwrap();
    let files = read_tree(&out);
    assert!(files.contains_key("trajectory.csv") && files.contains_key("summary.json"));
    (out, files)
}

/// A long run into `out`, started, and waited for until its staging folder exists.
fn start_long_run(parent: &Path, out: &Path) -> Child {
    let long = scenario(parent, 200_000);
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("scriber"))
        .arg("draw")
        .arg(&long)
        .args(["--quiet", "--no-plots", "--no-report", "--out"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start scriber");
    let started = Instant::now();
    // Some rows written too: the kill lands in the middle of the CSV.
    while !staging_folders(parent)
        .iter()
        .any(|s| std::fs::metadata(s.join("trajectory.csv")).is_ok() || has_temp_csv(s))
    {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the long run ended before it was killed: {status:?}");
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no staging folder after 60 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the long run is still running"
    );
    child
}

fn has_temp_csv(staging: &Path) -> bool {
    std::fs::read_dir(staging).is_ok_and(|entries| {
        entries
            .flatten()
            .any(|e| std::fs::metadata(e.path()).is_ok_and(|m| m.len() > 0))
    })
}

fn signal(child: &Child, signal: libc::c_int) {
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: sending a signal to our own child process.
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0, "kill({pid}, {signal})");
}

#[test]
fn kill_9_leaves_the_previous_set_and_the_next_run_removes_the_leftover() {
    let dir = temp_dir();
    let (out, before) = previous_set(dir.path(), &["--no-plots", "--no-report"]);
    let mut child = start_long_run(dir.path(), &out);
    signal(&child, libc::SIGKILL);
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert_eq!(read_tree(&out), before, "the previous set, byte for byte");
    let leftovers = staging_folders(dir.path());
    assert_eq!(
        leftovers.len(),
        1,
        "the killed run's staging folder: {leftovers:?}"
    );

    let next = draw(&scenario(dir.path(), 10), &out, &["--no-plots", "--no-report"]);
    assert_success(&next);
    assert!(staging_folders(dir.path()).is_empty(), "the leftover is removed");
    // --quiet hides the note; run again without it after another kill.
    let mut child = start_long_run(dir.path(), &out);
    signal(&child, libc::SIGKILL);
    child.wait().unwrap();
    let next = scriber()
        .arg("draw")
        .arg(scenario(dir.path(), 10))
        .args(["--no-plots", "--no-report", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_success(&next);
    let stderr = String::from_utf8_lossy(&next.stderr);
    assert!(
        stderr.contains("removed 1 leftover staging folder"),
        "a note says so:\n{stderr}"
    );
    assert!(staging_folders(dir.path()).is_empty());
    assert_eq!(read_tree(&out)["notes.txt"], b"my notes\n");
}

fn interrupted(sig: libc::c_int, code: i32) {
    let dir = temp_dir();
    let (out, before) = previous_set(dir.path(), &["--no-plots", "--no-report"]);
    let mut child = start_long_run(dir.path(), &out);
    signal(&child, sig);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(code), "exit status 128 + the signal");
    assert_eq!(read_tree(&out), before, "the previous set, byte for byte");
    assert!(staging_folders(dir.path()).is_empty(), "no temporary folder left");
}

#[test]
fn sigint_leaves_the_previous_set_and_no_temporary() {
    interrupted(libc::SIGINT, 130);
}

#[test]
fn sigterm_leaves_the_previous_set_and_no_temporary() {
    interrupted(libc::SIGTERM, 143);
}

#[test]
fn no_plots_after_plots_removes_the_old_plots_and_keeps_the_users_files() {
    let dir = temp_dir();
    let (out, before) = previous_set(dir.path(), &[]);
    for plot in [
        "shape.svg",
        "shape.png",
        "torques.svg",
        "torques.png",
        "report.html",
    ] {
        assert!(before.contains_key(plot), "the first run wrote {plot}");
    }
    std::fs::create_dir(out.join("sketches")).unwrap();
    std::fs::write(out.join("sketches/idea.txt"), "a circle\n").unwrap();
    let run = draw(&scenario(dir.path(), 12), &out, &["--no-plots", "--no-report"]);
    assert_success(&run);
    let after = read_tree(&out);
    assert_eq!(
        after.keys().collect::<Vec<_>>(),
        ["notes.txt", "sketches/idea.txt", "summary.json", "trajectory.csv"],
        "old plots and report gone, the user's files kept"
    );
    assert_eq!(after["notes.txt"], b"my notes\n");
    assert_eq!(after["sketches/idea.txt"], b"a circle\n");
    assert_ne!(
        after["trajectory.csv"], before["trajectory.csv"],
        "the new CSV (12 samples a segment)"
    );
    assert_ne!(after["summary.json"], before["summary.json"]);
    // --no-csv next: the CSV goes too, the notes stay.
    assert_success(&draw(
        &scenario(dir.path(), 12),
        &out,
        &["--no-plots", "--no-report", "--no-csv"],
    ));
    assert_eq!(
        read_tree(&out).keys().collect::<Vec<_>>(),
        ["notes.txt", "sketches/idea.txt", "summary.json"]
    );
    assert!(staging_folders(dir.path()).is_empty());
}

#[test]
fn out_folders_that_cannot_be_swapped_are_refused() {
    let dir = temp_dir();
    let tiny = scenario(dir.path(), 10);
    let file = dir.path().join("a-file");
    std::fs::write(&file, "mine").unwrap();
    let run = draw(&tiny, &file, &[]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("exists and is not a folder"));
    assert_eq!(std::fs::read(&file).unwrap(), b"mine");

    let here = scriber()
        .current_dir(dir.path())
        .arg("draw")
        .arg(&tiny)
        .args(["--quiet", "--out", "."])
        .output()
        .unwrap();
    assert_eq!(here.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&here.stderr).contains("is the current folder"));

    // A link to a folder: the folder is replaced, the link stays.
    let real = dir.path().join("real");
    std::fs::create_dir(&real).unwrap();
    std::fs::write(real.join("notes.txt"), "n").unwrap();
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    assert_success(&draw(&tiny, &link, &["--no-plots", "--no-report"]));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert_eq!(
        read_tree(&real).keys().collect::<Vec<_>>(),
        ["notes.txt", "summary.json", "trajectory.csv"]
    );
}

/// A tmpfs of `size` mounted on a fresh folder, unmounted when dropped.
struct Tmpfs {
    dir: TempDir,
}

impl Tmpfs {
    /// `None` (and why, on stderr) where mounting is not permitted.
    fn mount(size: &str) -> Option<Tmpfs> {
        let dir = temp_dir();
        let status = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(dir.path())
            .stderr(Stdio::piped())
            .output();
        match status {
            Ok(o) if o.status.success() => Some(Tmpfs { dir }),
            Ok(o) => {
                eprintln!(
                    "skipped: cannot mount a tmpfs (needs root on Linux): {}",
                    String::from_utf8_lossy(&o.stderr).trim()
                );
                None
            }
            Err(e) => {
                eprintln!("skipped: cannot run mount: {e}");
                None
            }
        }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    fn remount_read_only(&self) {
        let status = std::process::Command::new("mount")
            .args(["-o", "remount,ro"])
            .arg(self.path())
            .status()
            .expect("run mount");
        assert!(status.success(), "remount read-only");
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount").arg(self.dir.path()).status();
    }
}

#[test]
fn a_full_disk_leaves_the_previous_set() {
    let Some(disk) = Tmpfs::mount("512k") else {
        return;
    };
    let scenarios = temp_dir();
    let out = disk.path().join("out");
    // The previous set: about 60 kB of the 512 kB.
    assert_success(&draw(
        &scenario(scenarios.path(), 10),
        &out,
        &["--no-plots", "--no-report"],
    ));
    std::fs::write(out.join("notes.txt"), "my notes\n").unwrap();
    let before = read_tree(&out);
    // About 1 kB a row: 2000 samples a segment do not fit.
    let run = draw(
        &scenario(scenarios.path(), 2000),
        &out,
        &["--no-plots", "--no-report"],
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("No space left on device"), "says why:\n{stderr}");
    assert!(
        stderr.contains(&format!("cannot write {}", out.join("trajectory.csv").display())),
        "names the file as the user knows it:\n{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(read_tree(&out), before, "the previous set, byte for byte");
    assert!(
        staging_folders(disk.path()).is_empty(),
        "no temporary folder left"
    );
}

/// The CSV and the summary fit, the plots do not: the disk fills after the first files of
/// the new set were written, and still none of them replaces an old one.
#[test]
fn a_disk_that_fills_at_the_plots_leaves_the_previous_set() {
    let Some(disk) = Tmpfs::mount("400k") else {
        return;
    };
    let scenarios = temp_dir();
    let out = disk.path().join("out");
    let tiny = scenario(scenarios.path(), 10);
    // About 60 kB; the plots are about 540 kB.
    assert_success(&draw(&tiny, &out, &["--no-plots", "--no-report"]));
    std::fs::write(out.join("notes.txt"), "my notes\n").unwrap();
    let before = read_tree(&out);
    let run = draw(&tiny, &out, &["--no-report"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("No space left on device"), "says why:\n{stderr}");
    assert!(
        stderr.contains(&format!("cannot write the plots into {}", out.display())),
        "says where:\n{stderr}"
    );
    // Named as the user knows the files, never by the staging folder's temporary names.
    assert!(!stderr.contains(".scriber-"), "{stderr}");
    assert_eq!(read_tree(&out), before, "the previous set, byte for byte");
    assert!(
        staging_folders(disk.path()).is_empty(),
        "no temporary folder left"
    );
}

#[test]
fn a_read_only_folder_is_named_and_left_as_it_was() {
    let Some(disk) = Tmpfs::mount("1m") else {
        return;
    };
    let scenarios = temp_dir();
    let out = disk.path().join("out");
    assert_success(&draw(
        &scenario(scenarios.path(), 10),
        &out,
        &["--no-plots", "--no-report"],
    ));
    let before = read_tree(&out);
    disk.remount_read_only();
    let run = draw(
        &scenario(scenarios.path(), 10),
        &out,
        &["--no-plots", "--no-report"],
    );
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("Read-only file system"), "says why:\n{stderr}");
    assert!(
        stderr.contains(&disk.path().display().to_string()),
        "names the folder:\n{stderr}"
    );
    assert!(stderr.contains("--out"), "{stderr}");
    assert_eq!(read_tree(&out), before);
    assert!(staging_folders(disk.path()).is_empty());
}
