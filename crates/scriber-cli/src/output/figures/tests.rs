//! Tests of both figures through [`write_torques`] and [`write_shape`]: how the files are
//! written and how writing fails, and odd, degenerate and big inputs.

use super::*;
use std::path::Path;

#[test]
fn rejects_empty_input_and_names_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("empty.svg");
    let png = dir.path().join("empty.png");
    let plot = TorquePlot {
        title: "empty",
        time: &[],
        series: &[],
        joint_labels: &[],
        units: &[],
        rated: &[],
        segment_boundaries: &[],
        stroke_starts: &[],
    };
    let err = format!("{:#}", write_torques(&svg, &png, &plot).unwrap_err());
    assert!(err.contains("empty.svg"), "{err}");
    let shape = ShapePlot {
        title: "empty",
        ideal: &[],
        drawn: &[],
        start: [0.0, 0.0],
        travel: &[],
        stroke_starts: &[],
    };
    assert!(write_shape(&svg, &png, &shape).is_err());
    assert!(!svg.exists() && !png.exists());
}

#[test]
fn survives_non_finite_and_constant_data() {
    let dir = tempfile::tempdir().unwrap();
    let time: Vec<f64> = (0..50).map(f64::from).collect();
    let nan = vec![vec![f64::NAN; 50]];
    let mut mixed = vec![vec![0.0; 50]];
    mixed[0][3] = f64::INFINITY;
    let series = [
        Series {
            label: "total",
            per_joint: &mixed,
        },
        Series {
            label: "nan",
            per_joint: &nan,
        },
    ];
    let plot = TorquePlot {
        title: "odd data",
        time: &time,
        series: &series,
        joint_labels: &["joint 1".to_string()],
        units: &["N"],
        rated: &[Some(f64::NAN)],
        segment_boundaries: &[f64::NAN, 10.0, 1e9],
        stroke_starts: &[],
    };
    let svg = dir.path().join("odd.svg");
    let png = dir.path().join("odd.png");
    write_torques(&svg, &png, &plot).unwrap();
    assert!(std::fs::read_to_string(&svg).unwrap().contains("force [N]"));

    let shape = ShapePlot {
        title: "single point",
        ideal: &[[5.0, 5.0]],
        drawn: &[[f64::NAN, f64::INFINITY]],
        start: [f64::NAN, 0.0],
        travel: &[],
        stroke_starts: &[],
    };
    write_shape(&svg, &png, &shape).unwrap();
    let all_nan = ShapePlot {
        title: "nan",
        ideal: &[[f64::NAN, 0.0]],
        drawn: &[],
        start: [f64::NAN, 0.0],
        travel: &[],
        stroke_starts: &[],
    };
    assert!(write_shape(&svg, &png, &all_nan).is_err());
}

#[test]
fn failure_leaves_no_file_behind() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("shape.svg");
    std::fs::write(&svg, "old").unwrap();
    let shape = ShapePlot {
        title: "x",
        ideal: &[[0.0, 0.0], [1.0, 1.0]],
        drawn: &[],
        start: [0.0, 0.0],
        travel: &[],
        stroke_starts: &[],
    };
    // The PNG cannot be written: the SVG must stay as it was, and no
    // temporary file may be left.
    let png = dir.path().join("missing").join("shape.png");
    assert!(write_shape(&svg, &png, &shape).is_err());
    assert_eq!(std::fs::read_to_string(&svg).unwrap(), "old");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // Once it can, both are replaced.
    write_shape(&svg, &dir.path().join("shape.png"), &shape).unwrap();
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
}

#[test]
fn missing_directory_is_an_error_naming_the_path() {
    let shape = ShapePlot {
        title: "x",
        ideal: &[[0.0, 0.0], [1.0, 1.0]],
        drawn: &[],
        start: [0.0, 0.0],
        travel: &[],
        stroke_starts: &[],
    };
    let svg = Path::new("/nonexistent-scriber-dir/shape.svg");
    let err = format!(
        "{:#}",
        write_shape(svg, &svg.with_extension("png"), &shape).unwrap_err()
    );
    assert!(err.contains("/nonexistent-scriber-dir"), "{err}");
}

#[test]
fn big_inputs_are_quick() {
    let dir = tempfile::tempdir().unwrap();
    let n = 1_000_000;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 1e-4).collect();
    let v = vec![time.iter().map(|t| (t * 3.0).sin()).collect::<Vec<f64>>()];
    let series = [Series {
        label: "total",
        per_joint: &v,
    }];
    let plot = TorquePlot {
        title: "big",
        time: &time,
        series: &series,
        joint_labels: &["joint 1".to_string()],
        units: &["N m"],
        rated: &[Some(1.5)],
        segment_boundaries: &[],
        stroke_starts: &[],
    };
    let start = std::time::Instant::now();
    write_torques(&dir.path().join("b.svg"), &dir.path().join("b.png"), &plot).unwrap();
    let path: Vec<[f64; 2]> = time.iter().map(|t| [t.cos() * 50.0, t.sin() * 50.0]).collect();
    let shape = ShapePlot {
        title: "big",
        ideal: &path,
        drawn: &path,
        start: path[0],
        travel: &[],
        stroke_starts: &[],
    };
    write_shape(&dir.path().join("s.svg"), &dir.path().join("s.png"), &shape).unwrap();
    let svg_len = std::fs::metadata(dir.path().join("s.svg")).unwrap().len();
    assert!(svg_len < 5_000_000, "SVG of {svg_len} bytes");
    // Generous: debug builds are slow, but not this slow.
    assert!(start.elapsed().as_secs() < 60);
}

/// Runs `work` on a thread and fails if it has not returned within `seconds`, so a
/// figure that would loop fails this test instead of hanging the suite.
fn returns_within(seconds: u64, what: &str, work: impl FnOnce() + Send + 'static) {
    let (done, finished) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        work();
        let _ = done.send(());
    });
    finished
        .recv_timeout(std::time::Duration::from_secs(seconds))
        .unwrap_or_else(|_| panic!("{what}: did not return within {seconds} s"));
}

/// A circle of `radius` mm about `center`, with a pen-up move across it.
fn degenerate_shape(center: f64, radius: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let circle = (0..=64)
        .map(|k| {
            let a = k as f64 / 64.0 * std::f64::consts::TAU;
            [center + radius * a.cos(), center + radius * a.sin()]
        })
        .collect();
    let travel = vec![[center - radius, center], [center + radius, center]];
    (circle, travel)
}

#[test]
fn shape_figures_return_on_any_finite_geometry() {
    // mm: a drawing scaled to 1e-310 (its points subnormal), a 5e-324 m line, a tiny drawing
    // far from the origin, a huge one, and a point.
    let cases: [(&str, f64, f64); 7] = [
        ("scaled to 1e-310", 0.0, 5e-309),
        ("a 5e-324 m line", 0.0, 5e-321),
        ("the smallest subnormal", 0.0, 5e-324),
        ("tiny far away", 1e6, 1e-12),
        ("huge", 0.0, 1e300),
        ("huge and far", 1e300, 1e290),
        ("a point", 3.0, 0.0),
    ];
    for (what, center, radius) in cases {
        returns_within(60, what, move || {
            let dir = tempfile::tempdir().unwrap();
            let (circle, travel) = degenerate_shape(center, radius);
            let shape = ShapePlot {
                title: what,
                ideal: &circle,
                drawn: &circle,
                start: circle[0],
                travel: &travel,
                stroke_starts: &[circle[0]],
            };
            let written = write_shape(&dir.path().join("s.svg"), &dir.path().join("s.png"), &shape);
            if let Ok(()) = written {
                let svg = std::fs::read_to_string(dir.path().join("s.svg")).unwrap();
                assert!(svg.len() < 5_000_000, "{what}: {} bytes of SVG", svg.len());
            }
        });
    }
}

#[test]
fn torque_figures_return_on_degenerate_ranges() {
    let cases: [(&str, f64, f64); 5] = [
        ("subnormal time and values", 5e-324, 5e-324),
        ("zero span", 0.0, 0.0),
        ("huge values", 1.0, 1e300),
        ("tiny values", 1.0, 1e-310),
        ("huge time", 1e300, 1.0),
    ];
    for (what, dt, amplitude) in cases {
        returns_within(60, what, move || {
            let dir = tempfile::tempdir().unwrap();
            let time: Vec<f64> = (0..100).map(|k| k as f64 * dt).collect();
            let v = vec![time
                .iter()
                .enumerate()
                .map(|(k, _)| amplitude * (k as f64 * 0.3).sin())
                .collect::<Vec<f64>>()];
            let series = [Series {
                label: "total",
                per_joint: &v,
            }];
            let boundaries = [time[50]];
            let plot = TorquePlot {
                title: what,
                time: &time,
                series: &series,
                joint_labels: &["joint 1".to_string()],
                units: &["N m"],
                rated: &[Some(amplitude)],
                segment_boundaries: &boundaries,
                stroke_starts: &[],
            };
            let _ = write_torques(&dir.path().join("t.svg"), &dir.path().join("t.png"), &plot);
        });
    }
}
