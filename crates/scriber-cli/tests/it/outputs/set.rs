//! The set of outputs: a second run replaces every file atomically and leaves no temporary
//! file, `--no-plots` writes no images, the default folder is `scriber-out` in the working
//! folder, and an out path that is a file is refused.

use crate::common::{
    assert_input_error, assert_outputs, assert_success, draw_run, fixture, path_arg, read_folder, run,
    scriber, single_json_object, stdout_of, temp_dir, DATA_OUTPUTS, OUTPUTS,
};

#[test]
fn draw_into_a_path_that_is_a_file_fails_with_status_2() {
    let dir = temp_dir();
    let out = dir.path().join("not-a-folder");
    std::fs::write(&out, "keep").expect("a file");
    let output = run(scriber()
        .arg("draw")
        .arg(fixture("tiny.toml"))
        .arg("--no-plots")
        .arg("--out")
        .arg(&out));
    assert_input_error(&output, &["not-a-folder"]);
    assert_eq!(std::fs::read(&out).expect("the file"), b"keep");
}

#[test]
fn second_draw_replaces_every_output_and_leaves_no_temporary_files() {
    let dir = temp_dir();
    let out = dir.path().join("out");
    let draw = || {
        run(scriber()
            .arg("draw")
            .arg(fixture("tiny.toml"))
            .arg("--quiet")
            .arg("--out")
            .arg(&out))
    };
    assert_success(&draw());
    let first = read_folder(&out);
    let mut names: Vec<&str> = first.keys().map(String::as_str).collect();
    names.sort_unstable();
    let mut expected = OUTPUTS.to_vec();
    expected.sort_unstable();
    assert_eq!(names, expected);

    // Spoil every output, keep a hard link to each old file, and add a file of the user's.
    let old = dir.path().join("old");
    std::fs::create_dir(&old).expect("a folder");
    for name in OUTPUTS {
        std::fs::write(out.join(name), b"stale").expect("an output");
        std::fs::hard_link(out.join(name), old.join(name)).expect("a hard link");
    }
    std::fs::write(out.join("notes.txt"), b"mine").expect("a user file");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::Permissions::from_mode(0o640);
        std::fs::set_permissions(out.join("summary.json"), mode).expect("permissions");
    }

    assert_success(&draw());
    let second = read_folder(&out);
    let mut names: Vec<&str> = second.keys().map(String::as_str).collect();
    names.sort_unstable();
    let mut expected: Vec<&str> = OUTPUTS.iter().copied().chain(["notes.txt"]).collect();
    expected.sort_unstable();
    assert_eq!(names, expected, "no temporary file is left");
    assert_eq!(second["notes.txt"], b"mine");
    for name in OUTPUTS {
        assert_ne!(second[name], b"stale", "{name} was not rewritten");
        // Replaced by a new file (renamed over the old), not rewritten in place.
        assert_eq!(
            std::fs::read(old.join(name)).expect("the old file"),
            b"stale",
            "{name}"
        );
    }
    assert_eq!(second["trajectory.csv"], first["trajectory.csv"]);
    assert_eq!(second["shape.svg"], first["shape.svg"]);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = |name: &str| {
            std::fs::metadata(out.join(name))
                .expect("metadata")
                .permissions()
                .mode()
                & 0o777
        };
        assert_eq!(
            mode("summary.json"),
            0o640,
            "an existing file keeps its permissions"
        );
        assert_eq!(mode("notes.txt") & 0o600, 0o600);
        // New outputs are ordinary files, not private temporary ones.
        let fresh = temp_dir();
        let fresh_out = fresh.path().join("out");
        let output = run(scriber()
            .arg("draw")
            .arg(fixture("tiny.toml"))
            .args(["--quiet", "--no-plots", "--out"])
            .arg(&fresh_out));
        assert_success(&output);
        for name in DATA_OUTPUTS {
            let mode = std::fs::metadata(fresh_out.join(name))
                .expect("metadata")
                .permissions()
                .mode();
            assert_eq!(mode & 0o777, 0o644, "{name}");
        }
    }
}

#[test]
fn no_plots_writes_no_images_and_json_prints_the_written_summary() {
    let run = draw_run(&[&path_arg(&fixture("tiny.toml")), "--no-plots", "--json"]);
    assert_success(&run.output);
    assert_outputs(&run, &DATA_OUTPUTS);
    let printed = single_json_object(&stdout_of(&run.output));
    assert_eq!(printed, run.summary());
    assert_eq!(printed["scenario"].as_str(), Some("tiny"));
    assert_eq!(printed["samples"].as_u64(), Some(51));
}

#[test]
fn draw_writes_into_scriber_out_in_the_working_folder_by_default() {
    let dir = temp_dir();
    let output = run(scriber()
        .current_dir(dir.path())
        .arg("draw")
        .arg(fixture("tiny.toml"))
        .args(["--no-plots", "--quiet"]));
    assert_success(&output);
    let files = read_folder(&dir.path().join("scriber-out"));
    let mut expected = DATA_OUTPUTS.to_vec();
    expected.sort_unstable();
    assert_eq!(files.keys().collect::<Vec<_>>(), expected);
}
