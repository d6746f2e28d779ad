//! scriber's SVG strokes against an independent SVG library: Python's `svgelements` read the
//! same drawings (its own parser, transforms and units, and exact elliptical arcs) and
//! sampled every subpath densely along its true curves, placed on the wall by the documented
//! rule (`scripts/svg-reference/make_reference.py`; output in `tests/data/svg/*.ref.json`).
//!
//! Each stroke must match its reference stroke both ways (every vertex near the true curve,
//! every point of the true curve near a chord) to
//! `tolerance + 3 * ARC_AS_CUBICS * largest arc radius + F32 * width + sampling sag`:
//! the chord tolerance under test; usvg's cubic arcs stray up to `2.8e-4 r` from the true
//! arcs (see `drawing/svg.rs`), once directly and, through the bounding box of those cubics
//! (which sets scale and centre), at most twice more; `f32` round-off in usvg; and the
//! reference's own chords, which the script checks sag under `1e-7` m.

use scriber::task::svg::{svg_strokes, SvgOptions};
use std::path::PathBuf;

const ARC_AS_CUBICS: f64 = 2.8e-4;
const F32: f64 = 1e-6;

fn distance_to_polyline(p: [f64; 2], line: &[[f64; 2]]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let length2 = dx * dx + dy * dy;
            let t = if length2 > 0.0 {
                (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

fn farthest(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter().map(|&p| distance_to_polyline(p, b)).fold(0.0, f64::max)
}

fn compare(reference_file: &str) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = root.join("crates/scriber/tests/data/svg").join(reference_file);
    let text = std::fs::read_to_string(&path).unwrap();
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let number = |key: &str| reference[key].as_f64().unwrap();
    let width = number("width");
    let tolerance = number("tolerance");
    let center = [
        reference["center"][0].as_f64().unwrap(),
        reference["center"][1].as_f64().unwrap(),
    ];
    let expected: Vec<Vec<[f64; 2]>> = serde_json::from_value(reference["strokes"].clone()).unwrap();

    let options = SvgOptions {
        width: Some(width),
        height: None,
        center,
        tolerance,
    };
    let strokes = svg_strokes(&root.join(reference["source"].as_str().unwrap()), &options).unwrap();
    let allowed =
        tolerance + 3.0 * ARC_AS_CUBICS * number("largest_arc_radius") + F32 * width + number("sampling_sag");
    assert_eq!(strokes.len(), expected.len(), "{reference_file}: stroke count");
    let mut worst = (0.0f64, 0.0f64);
    for (i, (ours, truth)) in strokes.iter().zip(&expected).enumerate() {
        let on_curve = farthest(ours, truth);
        let covered = farthest(truth, ours);
        assert!(
            on_curve <= allowed && covered <= allowed,
            "{reference_file} stroke {i}: vertices {on_curve:.3e} m from the curve, curve \
             {covered:.3e} m from the chords, allowed {allowed:.3e} m"
        );
        worst = (worst.0.max(on_curve), worst.1.max(covered));
        let closed_ours = ours.first() == ours.last();
        let closed_truth =
            (truth[0][0] - truth.last().unwrap()[0]).hypot(truth[0][1] - truth.last().unwrap()[1]) < 1e-9;
        assert_eq!(closed_ours, closed_truth, "{reference_file} stroke {i}: closed");
    }
    println!(
        "{reference_file}: {} strokes, {} points; vertices within {:.3e} m of the curves, curves \
         within {:.3e} m of the chords (allowed {allowed:.3e} m)",
        strokes.len(),
        strokes.iter().map(Vec::len).sum::<usize>(),
        worst.0,
        worst.1
    );
}

#[test]
fn every_kind_of_geometry_matches_svgelements() {
    compare("reference.ref.json");
}

#[test]
fn the_example_logo_matches_svgelements() {
    compare("logo.ref.json");
}
