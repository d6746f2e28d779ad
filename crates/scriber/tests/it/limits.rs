//! Every bound of `scriber::limits` on scenario input: a value just inside is accepted, one
//! just outside is refused with a message naming the key and the limit; every example
//! scenario still loads.

use scriber::task::scenario::Scenario;
use std::path::{Path, PathBuf};

fn parse(text: &str) -> Result<Scenario, String> {
    Scenario::from_str(text, "bounds.toml", Path::new("."), "bounds").map_err(|e| e.to_string())
}

/// The error of `text`, which must fail and mention every one of `words`.
#[track_caller]
fn refused(text: &str, words: &[&str]) -> String {
    let err = match parse(text) {
        Ok(_) => panic!("accepted: {text}"),
        Err(err) => err,
    };
    for word in words {
        assert!(
            err.contains(word),
            "`{word}` missing from the error of {text:?}: {err}"
        );
    }
    // Never a 300-digit number or a single huge line.
    assert!(!err.contains("0000000000000000"), "{err}");
    assert!(err.len() < 2000, "{} characters: {}", err.len(), &err[..200]);
    err
}

#[track_caller]
fn accepted(text: &str) -> Scenario {
    parse(text).unwrap_or_else(|e| panic!("refused {text:?}: {e}"))
}

#[test]
fn every_example_scenario_loads() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            Scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            count += 1;
        }
    }
    assert!(count >= 7, "{count} examples");
}

#[test]
fn sample_counts_and_durations_are_bounded() {
    // The report's arch: 5 drawn segments.
    accepted("[timing]\nsamples_per_segment = 1999999\nsegment_duration = 100\n");
    refused(
        "[timing]\nsamples_per_segment = 2000001\nsegment_duration = 100\n",
        &["timing.samples", "limit of 10000000 samples"],
    );
    refused(
        "[timing]\nsamples_per_segment = 1e12\n",
        &["a whole number of samples", "10000000"],
    );
    refused(
        "[timing]\nsamples_per_segment = 9223372036854775807\n",
        &["samples_per_segment", "10000000"],
    );
    // Beyond TOML's 64-bit integers the TOML reader itself refuses, pointing at the key.
    refused(
        "[timing]\nsamples_per_segment = 123456789012345678901234567890\n",
        &["samples_per_segment", "too large"],
    );
    refused("[timing]\nsamples = [0]\n", &["timing.samples", "10000000"]);
    refused("[timing]\nsamples = [10, 2.5]\n", &["a whole number of samples"]);
    refused(
        "[timing]\nsamples_per_segment = 0\n",
        &["timing.samples_per_segment", "from 1"],
    );
    let line = "[[drawing.shapes]]\nshape = \"line\"\nfrom = [0, 0]\nto = [0.1, 0]\n";
    let euler = "[solver]\nmethod = \"euler\"\n";
    accepted(&format!("{euler}[timing]\nsegment_duration = 86400\n{line}"));
    // The whole run is bounded too: the arch's 5 segments of 17280 s make one day.
    accepted(&format!("{euler}[timing]\nsegment_duration = 17280\n"));
    // Named as the file gives it: one duration for every segment.
    refused(
        "[timing]\nsegment_duration = 17281\n",
        &["timing.segment_duration", "86400 s (one day)"],
    );
    refused(
        "[timing]\ndurations = [17281]\n",
        &["timing.durations", "86400 s (one day)"],
    );
    // A step is at least 1/100 kHz = 10 us: 20 ms in 1000 samples is 20 us, 1 ms is 1 us.
    accepted(&format!("{euler}[timing]\nsegment_duration = 0.02\n"));
    refused(
        "[timing]\nsegment_duration = 0.001\n",
        &["timing.segment_duration", "segment 1", "step of 1e-6 s", "1e-5 s"],
    );
    refused(
        "[timing]\ndurations = [40, 40, 1.8e-152, 40, 40]\n",
        &["timing.durations", "segment 3"],
    );
    refused(
        "[timing]\nsegment_duration = 86400.1\n",
        &["timing.segment_duration", "86400 s"],
    );
    refused(
        "[timing]\nsegment_duration = 1e308\n",
        &["timing.segment_duration", "1e308"],
    );
    refused(
        "[timing]\nspeed = 1e-300\nrate = 100\n",
        &["timing.speed", "86400 s"],
    );
    refused(
        "[timing]\nspeed = 0.01\nrate = 1e300\n",
        &["timing.rate", "100000 Hz"],
    );
    refused(
        "[timing]\nspeed = 0.01\nacceleration = 1000.5\n",
        &["timing.acceleration", "1000 m/s^2"],
    );
    accepted("[timing]\nspeed = 0.01\nacceleration = 1000\n");
    // 100 kHz over about 42 s of drawing: 4.2e6 samples pass, at 1 mm/s (420 s) they do not.
    accepted("[timing]\nspeed = 0.01\nacceleration = 1\nrate = 100000\n");
    refused(
        "[timing]\nspeed = 0.001\nacceleration = 1\nrate = 100000\n",
        &["timing.rate", "limit of 10000000 samples"],
    );
}

#[test]
fn shape_counts_are_bounded() {
    let polygon = |sides: usize| {
        format!("[timing]\nspeed = 0.01\nrate = 10\n[[drawing.shapes]]\nshape = \"polygon\"\nradius = 0.05\nsides = {sides}\n")
    };
    accepted(&polygon(100_000));
    refused(&polygon(100_001), &["drawing.shapes[0].sides", "100000"]);
    refused(&polygon(1_000_000_000), &["drawing.shapes[0].sides", "100000"]);
    let arc =
        |sweep: &str| format!("[[drawing.shapes]]\nshape = \"arc\"\nradius = 0.05\nsweep_deg = {sweep}\n");
    accepted(&arc("-3600"));
    refused(&arc("3600.5"), &["drawing.shapes[0].sweep_deg", "3600 deg"]);
    refused(
        &arc("1e308"),
        &["drawing.shapes[0].sweep_deg", "3600 deg", "1e308"],
    );
    refused(
        "[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.05\nstart_deg = -1e300\n",
        &["drawing.shapes[0].start_deg", "3600 deg"],
    );
    refused(
        "[[drawing.shapes]]\nshape = \"text\"\ntext = \"HI\"\nheight = 1e300\n",
        &["drawing.shapes[0].height", "at most 100 m", "1e300"],
    );
    let text = |n: usize| {
        format!(
            "[[drawing.shapes]]\nshape = \"text\"\nheight = 0.01\ntext = \"{}\"\n",
            "i".repeat(n)
        )
    };
    let err = refused(
        &text(10_001),
        &["drawing.shapes[0].text", "10000", "10001 characters"],
    );
    assert!(err.len() < 400, "the text is cut: {err}");
}

#[test]
fn physical_values_are_range_checked() {
    for (section, key, inside, outside, limit) in [
        ("contact", "force", "10000", "10000.5", "10000 N"),
        ("contact", "force", "0", "-1e-9", "from 0 to 10000 N"),
        ("contact", "friction", "2", "2.01", "from 0 to 2"),
        ("solver", "cutoff", "0.999", "1", "above 0 and below 1"),
        ("solver", "cutoff", "1e-300", "0", "above 0 and below 1"),
        ("solver", "singular_threshold", "10", "10.5", "from 0 to 10"),
        ("solver", "damping", "10", "1e308", "from 0 to 10"),
        ("solver", "tracking_tolerance", "1", "1.5", "1e-9 to 1 m"),
        ("solver", "tracking_tolerance", "1e-9", "1e-10", "1e-9 to 1 m"),
        (
            "solver",
            "null_space_gain",
            "10000",
            "10001",
            "from 0 to 10000 1/s",
        ),
        (
            "solver",
            "null_space_limit_weight",
            "1000000",
            "1e7",
            "from 0 to 1000000",
        ),
        ("drawing", "clearance", "1", "1.001", "at most 1 m"),
        ("drawing", "scale", "1e-3", "1e-310", "from 1e-9 to 1000000000"),
    ] {
        let text = |value: &str| format!("[{section}]\n{key} = {value}\n");
        accepted(&text(inside));
        refused(&text(outside), &[&format!("{section}.{key}"), limit]);
    }
    // Gains are checked for range before the step condition (gain x step < 1).
    refused(
        "[solver]\nposition_gain = 1e308\n",
        &["solver.position_gain", "from 0 to 10000 1/s", "1e308"],
    );
}

#[test]
fn drawing_size_and_placement_are_bounded() {
    let line = |to: &str| format!("[[drawing.shapes]]\nshape = \"line\"\nfrom = [0, 0]\nto = [{to}, 0]\n");
    // A 5e-324 m line, and a 1e-7 m one, are below the smallest drawing of 1 um.
    refused(
        &line("5e-324"),
        &["drawing", "outside the bounds of 1e-6 m to 100 m"],
    );
    refused(&line("1e-7"), &["drawing", "1e-7 m across"]);
    // A circle's size is its diameter, not the distance between its (equal) ends.
    let circle = |radius: &str| format!("[[drawing.shapes]]\nshape = \"circle\"\nradius = {radius}\n");
    refused(&circle("4.9e-7"), &["drawing", "9.8e-7 m across"]);
    refused(&circle("50.001"), &["drawing", "100.002 m across"]);
    // A radius past 1000 m is named by its key (it made the placed drawing infinite).
    refused(
        &circle("1e300"),
        &["drawing.shapes[0].radius", "at most 1000 m", "1e300"],
    );
    refused("[drawing]\norigin = [1000.5, 0]\n", &["drawing.origin", "1000 m"]);
    refused("[drawing]\norigin = [nan, 0]\n", &["drawing.origin", "NaN"]);
}

#[test]
fn start_joints_are_bounded_and_inside_the_joint_limits() {
    refused(
        "[start]\njoints = [1e308, 0, 0, 0, 0, 0]\n",
        &["start.joints", "joint 1", "1000"],
    );
    // ur5e: every joint within +-360 deg.
    let ur5e = |q: &str| format!("robot = \"ur5e\"\n[start]\njoints_deg = [{q}]\n");
    refused(
        &ur5e("0, -90, 90, -90, -90, 361"),
        &[
            "start.joints_deg",
            "joint 6 is at 361.000 deg",
            "[-360.000, 360.000] deg",
        ],
    );
    refused(
        "robot = \"ur5e\"\n[start]\non_wall = true\nguess = [nan, 0, 0, 0, 0, 0]\n[wall]\npoint = [-0.5, -0.1, 0.4]\n",
        &["start.guess", "joint 1", "NaN"],
    );
}

#[test]
fn fixed_length_arrays_are_not_truncated() {
    for (text, key) in [
        ("[wall]\nnormal = [1.0, 0.0, 0.0, 5.0]\n", "normal"),
        ("[wall]\nup = [0.0, 1.0]\n", "up"),
        ("[wall]\npoint = [0, 0, 0, 0]\n", "point"),
        ("[drawing]\norigin = [0.0, 0.0, 3.0]\n", "origin"),
        (
            "[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.05\ncenter = [0, 0, 1]\n",
            "center",
        ),
        (
            "[[drawing.shapes]]\nshape = \"polyline\"\npoints = [[0, 0], [0.1, 0, 0]]\n",
            "points",
        ),
        ("[tool]\nxyz = [0, 0, 0.1, 0]\n", "xyz"),
        ("[tool]\ninertia = [1e-5, 1e-5, 1e-6]\n", "inertia"),
    ] {
        refused(text, &[key, "exactly"]);
    }
}

#[test]
fn a_huge_radius_is_blamed_on_its_key_the_drawing_size_or_reach() {
    let circle = |radius: &str, wall: &str| {
        format!("{wall}[[drawing.shapes]]\nshape = \"circle\"\nradius = {radius}\n")
    };
    let with_point = "[wall]\npoint = [-0.2173, -0.3878, 1.03611]\n";
    for wall in ["", with_point] {
        refused(
            &circle("1e6", wall),
            &["drawing.shapes[0].radius", "at most 1000 m", "metres"],
        );
        refused(&circle("60", wall), &["drawing", "120 m across", "100 m"]);
        refused(&circle("10", wall), &["drawing", "out of reach"]);
    }
    // A wall placed in millimetres is a thousand reaches away: the message says lengths are
    // metres; a drawing just out of reach does not get that hint.
    let millimetres = "[start]\non_wall = true\n[wall]\npoint = [-550, -130, 450]\n";
    let err = refused(
        millimetres,
        &["wall.point: out of reach", "lengths are in metres"],
    );
    assert!(err.contains("millimetres"), "{err}");
    let near = refused(&circle("10", with_point), &["out of reach"]);
    assert!(!near.contains("lengths are in metres"), "{near}");
}

#[test]
fn a_wall_facing_away_or_through_the_base_is_refused() {
    // The report's pen tip is at x = -0.2173 m: a wall there with normal +x faces the base.
    let wall = |point: &str, normal: &str| {
        format!(
            "[start]\njoints_deg = [0, 0, 90, -90, 0, 0]\n[wall]\npoint = [{point}]\nnormal = [{normal}]\n"
        )
    };
    accepted(&wall("-0.2173, -0.3878, 1.03611", "1, 0, 0"));
    refused(
        &wall("-0.2173, -0.3878, 1.03611", "-1, 0, 0"),
        &["wall.normal", "faces away", "217.3 mm behind"],
    );
    // The wall through the pen tip, its normal flipped.
    refused("[wall]\nnormal = [-1, 0, 0]\n", &["wall.normal", "faces away"]);
    // A wall through the base (within the first link's 0.04 m), and just outside it.
    let on_wall = |x: &str| {
        format!(
            "[start]\non_wall = true\n[wall]\npoint = [{x}, -0.3, 0.5]\n[[drawing.shapes]]\nshape = \"circle\"\nradius = 0.02\n"
        )
    };
    refused(
        &on_wall("-0.039"),
        &["wall.point", "through the robot's base", "39.0 mm"],
    );
    refused(&on_wall("0.1"), &["wall.normal", "faces away"]);
    // The table the arm stands on is a work surface: its plane holds the base origin.
    accepted(
        "robot = \"ur3\"\n[start]\non_wall = true\nguess_deg = [0, -60, 90, -120, -90, 0]\n\
         [wall]\npoint = [0.3, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nup = [1.0, 0.0, 0.0]\n\
         [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.0, 0.1]\n",
    );
    // Tilted 10 degrees off it, a plane 17 mm from the base origin cuts through the base.
    let tilted = format!(
        "robot = \"ur3\"\n[start]\non_wall = true\n[wall]\npoint = [0.1, 0.0, 0.0]\nnormal = [{}, 0.0, {}]\n\
         [[drawing.shapes]]\nshape = \"line\"\nfrom = [0.0, 0.0]\nto = [0.0, 0.1]\n",
        -(10f64.to_radians().sin()),
        10f64.to_radians().cos()
    );
    refused(&tilted, &["wall.point", "through the robot's base"]);
}

/// A one-joint robot file with `replace` swapped in for the line starting with its key.
fn robot_file(key: &str, line: &str) -> String {
    let base = "name = \"one\"\ngravity = [0.0, 0.0, -9.81]\nlink_radii = [0.05]\n[[joints]]\na = 0.3\nalpha = 0.0\nd = 0.1\n\
                mass = 2.0\ncom = [0.1, 0.0, 0.0]\ninertia = [0.01, 0.01, 0.01, 0.0, 0.0, 0.0]\nlimits = [-3.0, 3.0]\n\
                max_velocity = 3.0\nmax_torque = 50.0\n[tool]\nxyz = [0.0, 0.0, 0.1]\nmass = 0.5\n";
    let mut found = false;
    let text: Vec<String> = base
        .lines()
        .map(|l| {
            if l.starts_with(&format!("{key} =")) && !found {
                found = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "{key}");
    text.join("\n") + "\n"
}

#[test]
fn robot_file_numbers_are_range_checked() {
    use scriber::model::robot_file::model_from_str;
    let load = |text: &str| {
        model_from_str(text, "one.toml")
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    load(&robot_file("mass", "mass = 2.0")).unwrap();
    for (key, inside, outside, words) in [
        (
            "mass",
            "mass = 9999.5",
            "mass = 1e308",
            &["joint 1", "mass", "10000 kg", "1e308"][..],
        ),
        (
            "a",
            "a = 9999",
            "a = 1e300",
            &["joint 1", "placement", "10000 m"][..],
        ),
        (
            "d",
            "d = -9999",
            "d = -10000.5",
            &["joint 1", "placement", "10000.5 m"][..],
        ),
        (
            "com",
            "com = [19999, 0, 0]",
            "com = [30000, 0, 0]",
            &["joint 1", "com", "20000 m"][..],
        ),
        (
            "inertia",
            "inertia = [9.9e11, 9.9e11, 9.9e11, 0, 0, 0]",
            "inertia = [1e300, 1e300, 1e300, 0, 0, 0]",
            &["joint 1", "inertia", "1000000000000 kg m^2"][..],
        ),
        (
            "limits",
            "limits = [-1000, 1000]",
            "limits = [-1e300, 1]",
            &["joint 1", "limits", "1000 rad"][..],
        ),
        (
            "max_velocity",
            "max_velocity = 1000",
            "max_velocity = 1e9",
            &["max_velocity", "1000 rad/s"][..],
        ),
        (
            "max_torque",
            "max_torque = 1e7",
            "max_torque = 1e300",
            &["max_torque", "10000000 N m"][..],
        ),
        (
            "gravity",
            "gravity = [0, 0, -100]",
            "gravity = [0, 0, -1e300]",
            &["gravity", "100 m/s^2"][..],
        ),
        (
            "link_radii",
            "link_radii = [2.0]",
            "link_radii = [1e300]",
            &["link_radii", "2 m"][..],
        ),
        (
            "xyz",
            "xyz = [0, 0, 9999]",
            "xyz = [0, 0, 1e300]",
            &["tool", "xyz", "10000 m"][..],
        ),
        ("mass", "mass = 2.0", "mass = 2.0", &[][..]),
    ] {
        load(&robot_file(key, inside)).unwrap_or_else(|e| panic!("{inside}: {e}"));
        if words.is_empty() {
            continue;
        }
        let err = load(&robot_file(key, outside)).expect_err(outside);
        for word in words {
            assert!(
                err.contains(word),
                "`{word}` missing from the error of {outside}: {err}"
            );
        }
        assert!(!err.contains("0000000000000000"), "{err}");
    }
    // The tool's own mass is named as the tool's.
    let tool_mass = robot_file("mass", "mass = 2.0").replace("mass = 0.5", "mass = 1e9");
    let err = load(&tool_mass).unwrap_err();
    assert!(
        err.contains("tool") && err.contains("mass") && err.contains("10000 kg"),
        "{err}"
    );
    // Fixed-length arrays in robot files too.
    let err = load(&robot_file("com", "com = [0.1, 0, 0, 0]")).unwrap_err();
    assert!(err.contains("exactly 3"), "{err}");
    let err = load(&robot_file("gravity", "gravity = [0, 0, -9.81, 1]")).unwrap_err();
    assert!(err.contains("exactly 3"), "{err}");
}

#[test]
fn urdf_numbers_are_range_checked() {
    use scriber::model::urdf::model_from_str;
    let urdf = |mass: &str, xyz: &str, effort: &str| {
        format!(
            r#"<robot name="r"><link name="base"/>
<link name="arm"><inertial><origin xyz="0.1 0 0"/><mass value="{mass}"/>
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="{xyz}"/>
<axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="3" effort="{effort}"/></joint></robot>"#
        )
    };
    let load = |text: &str| {
        model_from_str(text, "r.urdf", None)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    load(&urdf("10000", "0 0 9999", "1e7")).unwrap();
    for (text, words) in [
        (urdf("1e308", "0 0 0.1", "50"), ["`j1`", "mass", "10000 kg"]),
        (urdf("2", "0 0 1e300", "50"), ["`j1`", "placement", "10000 m"]),
        (
            urdf("2", "0 0 0.1", "1e300"),
            ["`j1`", "max_torque", "10000000 N m"],
        ),
    ] {
        let err = load(&text).unwrap_err();
        for word in words {
            assert!(err.contains(word), "`{word}` missing: {err}");
        }
    }
}
