//! The committed corpus of bad inputs (`tests/bad-inputs/`, see its README.md): scenario
//! files, robot files, URDFs, SVGs and command lines that `scriber` must refuse. Each case is
//! run with the built binary and must exit with its expected status, say its key words on
//! stderr, not panic, keep its message short, and leave the output folder (pre-filled with a
//! previous run's summary and a file of the user's) and its own files byte for byte as they
//! were. Every failing case is reported, not only the first.
//!
//! Cases with `pending = "why"` name a message or a bound that is still wrong: they are
//! listed, not run (some of them would not end); `SCRIBER_RUN_PENDING=1` runs them too and
//! says which now pass, so their `pending` line can go.

use assert_cmd::Command;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What a case expects, from its `expect.toml`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Expect {
    /// The exit status.
    status: i32,
    /// Words the message on stderr must contain, each as written.
    message: Vec<String>,
    /// Why the case does not pass yet; such cases are not run by default.
    pending: Option<String>,
}

struct Case {
    name: String,
    dir: PathBuf,
    args: Vec<String>,
    expect: Expect,
}

/// Longest message on stderr, bytes, and its longest line: a message is read by a person.
const MAX_MESSAGE_BYTES: usize = 2000;
const MAX_LINE_CHARS: usize = 500;
/// A case refuses its input before any work; a debug build on a loaded machine stays far
/// below this.
const TIMEOUT: Duration = Duration::from_secs(20);

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad-inputs")
}

fn cases() -> Vec<Case> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .expect("the bad-inputs folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    dirs.into_iter()
        .map(|dir| {
            let name = dir.file_name().unwrap().to_string_lossy().into_owned();
            let expect_text = std::fs::read_to_string(dir.join("expect.toml"))
                .unwrap_or_else(|e| panic!("{name}/expect.toml: {e}"));
            let expect: Expect =
                toml::from_str(&expect_text).unwrap_or_else(|e| panic!("{name}/expect.toml: {e}"));
            let args_text =
                std::fs::read_to_string(dir.join("args")).unwrap_or_else(|e| panic!("{name}/args: {e}"));
            let args = args_text.lines().map(str::to_string).collect();
            Case {
                name,
                dir,
                args,
                expect,
            }
        })
        .collect()
}

/// Every file under `dir` by relative path, with its bytes (folders as empty entries ending
/// in `/`).
fn read_tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, files: &mut BTreeMap<String, Vec<u8>>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let name = path.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            if path.is_dir() {
                files.insert(format!("{name}/"), Vec::new());
                walk(root, &path, files);
            } else {
                files.insert(name, std::fs::read(&path).unwrap_or_default());
            }
        }
    }
    let mut files = BTreeMap::new();
    walk(dir, dir, &mut files);
    files
}

/// Memory and file-size limits for a case, so that one that would allocate or write without
/// bound (a pending case, or a regression) fails fast instead of burdening the machine.
fn limit_resources(command: &mut std::process::Command) {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::process::CommandExt;
        const MEMORY_BYTES: libc::rlim_t = 4 << 30;
        const FILE_BYTES: libc::rlim_t = 256 << 20;
        // SAFETY: setrlimit is async-signal-safe and touches only the child.
        unsafe {
            command.pre_exec(|| {
                for (resource, bytes) in [(libc::RLIMIT_AS, MEMORY_BYTES), (libc::RLIMIT_FSIZE, FILE_BYTES)] {
                    let limit = libc::rlimit {
                        rlim_cur: bytes,
                        rlim_max: bytes,
                    };
                    if libc::setrlimit(resource, &limit) != 0 {
                        return Err(std::io::Error::last_os_error());
                    }
                }
                Ok(())
            });
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = command;
}

/// Runs one case; the problems found, empty when it passes.
fn run_case(case: &Case) -> Vec<String> {
    let work = tempfile::Builder::new()
        .prefix("scriber-bad-input-")
        .tempdir()
        .expect("a temporary folder");
    let out = work.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("summary.json"), b"{\"samples\": 42}\n").unwrap();
    std::fs::write(out.join("notes.txt"), b"the user's notes\n").unwrap();
    let work_before = read_tree(work.path());
    let case_before = read_tree(&case.dir);

    let dir = case.dir.to_str().expect("a UTF-8 path");
    let out_arg = out.to_str().expect("a UTF-8 path");
    let args: Vec<String> = case
        .args
        .iter()
        .map(|a| a.replace("{dir}", dir).replace("{out}", out_arg))
        .collect();
    let mut command = std::process::Command::new(assert_cmd::cargo::cargo_bin("scriber"));
    command.args(&args).current_dir(work.path());
    limit_resources(&mut command);
    let started = Instant::now();
    let result = Command::from_std(command).timeout(TIMEOUT).output();
    let elapsed = started.elapsed();
    let mut problems = Vec::new();
    let output = match result {
        Ok(output) => output,
        Err(e) => return vec![format!("did not run: {e}")],
    };
    let stderr = String::from_utf8_lossy(&output.stderr);
    if elapsed >= TIMEOUT {
        problems.push(format!("did not end within {TIMEOUT:?}"));
    }
    if output.status.code() != Some(case.expect.status) {
        problems.push(format!(
            "exit status {:?}, expected {}",
            output.status.code(),
            case.expect.status
        ));
    }
    for word in &case.expect.message {
        if !stderr.contains(word.as_str()) {
            problems.push(format!("the message lacks `{word}`"));
        }
    }
    if stderr.contains("panicked") {
        problems.push("panicked".to_string());
    }
    if stderr.trim().is_empty() {
        problems.push("no message on stderr".to_string());
    }
    if stderr.len() > MAX_MESSAGE_BYTES {
        problems.push(format!(
            "a message of {} bytes (at most {MAX_MESSAGE_BYTES})",
            stderr.len()
        ));
    }
    if let Some(line) = stderr.lines().find(|l| l.chars().count() > MAX_LINE_CHARS) {
        problems.push(format!(
            "a line of {} characters (at most {MAX_LINE_CHARS})",
            line.chars().count()
        ));
    }
    if !output.stdout.is_empty() {
        problems.push(format!(
            "wrote on stdout: {}",
            String::from_utf8_lossy(&output.stdout)
                .chars()
                .take(200)
                .collect::<String>()
        ));
    }
    let work_after = read_tree(work.path());
    if work_after != work_before {
        let changed: std::collections::BTreeSet<&String> = work_before
            .keys()
            .chain(work_after.keys())
            .filter(|k| work_before.get(*k) != work_after.get(*k))
            .collect();
        problems.push(format!("the output folder or its parent changed: {changed:?}"));
    }
    if read_tree(&case.dir) != case_before {
        problems.push("the case's own files changed".to_string());
    }
    if !problems.is_empty() {
        problems.push(format!("stderr was:\n{stderr}"));
    }
    problems
}

#[test]
fn every_bad_input_is_refused_with_its_message_and_leaves_the_outputs_as_they_were() {
    let cases = cases();
    let run_pending = std::env::var_os("SCRIBER_RUN_PENDING").is_some_and(|v| v == "1");
    let mut failures = Vec::new();
    let (mut passed, mut pending, mut now_passing) = (0, Vec::new(), Vec::new());
    for case in &cases {
        if let Some(why) = &case.expect.pending {
            pending.push(format!("{}: {why}", case.name));
            if run_pending && run_case(case).is_empty() {
                now_passing.push(case.name.clone());
            }
            continue;
        }
        let problems = run_case(case);
        if problems.is_empty() {
            passed += 1;
        } else {
            failures.push(format!(
                "{} (scriber {}):\n  {}",
                case.name,
                case.args.join(" "),
                problems.join("\n  ")
            ));
        }
    }
    println!(
        "{passed} bad inputs refused as expected; {} pending:",
        pending.len()
    );
    for line in &pending {
        println!("  pending {line}");
    }
    if run_pending {
        println!("pending cases that now pass (remove their `pending`): {now_passing:?}");
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len() - pending.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_corpus_has_at_least_60_running_cases() {
    let running = cases().iter().filter(|c| c.expect.pending.is_none()).count();
    assert!(running >= 60, "{running} running cases");
}

/// The pending cases are listed in the corpus README, so that they are seen and fixed.
#[test]
fn every_pending_case_is_listed_in_the_readme() {
    let readme = std::fs::read_to_string(corpus_dir().join("README.md")).expect("bad-inputs/README.md");
    let pending: Vec<String> = cases()
        .into_iter()
        .filter(|c| c.expect.pending.is_some())
        .map(|c| c.name)
        .collect();
    let missing: Vec<&String> = pending.iter().filter(|n| !readme.contains(n.as_str())).collect();
    assert!(missing.is_empty(), "pending cases not in README.md: {missing:?}");
    let count = format!("{} pending cases", pending.len());
    assert!(readme.contains(&count), "README.md should say `{count}`");
    // And a case the README lists as pending is pending.
    let listed = readme.split("## Pending cases").nth(1).unwrap_or_default();
    for line in listed.lines().filter(|l| l.starts_with("- `")) {
        let name = line
            .trim_start_matches("- `")
            .split('`')
            .next()
            .unwrap_or_default();
        assert!(
            pending.iter().any(|p| p == name),
            "README.md lists `{name}` as pending, but it is not (or does not exist)"
        );
    }
}
