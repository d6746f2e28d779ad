//! Text drawings against the geometry of the letters and the layout rules: a capital `H`
//! is exactly the cap height tall, the block's bounding box is centred where asked, lines
//! stack 1.6 cap heights apart and are centred on each other, letters advance by their
//! published Hershey widths, and letters have the strokes their shapes need (an `H` is two
//! uprights and a bar, an `O` one closed loop). Layout is scaling and shifting, so positions
//! agree to round-off (`1e-12` m for drawings under a metre).

use scriber::task::svg::Polyline;
use scriber::task::text::{text_strokes, TextOptions, LINE_SPACING};
use scriber::Error;

const ROUND_OFF: f64 = 1e-12;

fn options(height: f64, center: [f64; 2]) -> TextOptions {
    TextOptions {
        height,
        center,
        ..TextOptions::default()
    }
}

/// `[min x, min y, max x, max y]` of all points.
fn bounds(strokes: &[Polyline]) -> [f64; 4] {
    strokes
        .iter()
        .flatten()
        .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |[a, b, c, d], p| {
            [a.min(p[0]), b.min(p[1]), c.max(p[0]), d.max(p[1])]
        })
}

#[test]
fn capitals_are_the_cap_height_tall() {
    for letter in ["H", "E", "T", "L"] {
        let [_, y0, _, y1] = bounds(&text_strokes(letter, &options(0.04, [0.0, 0.0])).unwrap());
        assert!((y1 - y0 - 0.04).abs() < ROUND_OFF, "{letter}: {}", y1 - y0);
    }
    // Lowercase x-height is 2/3 of the cap height in Roman Simplex.
    let [_, y0, _, y1] = bounds(&text_strokes("x", &options(0.03, [0.0, 0.0])).unwrap());
    assert!((y1 - y0 - 0.02).abs() < ROUND_OFF);
}

#[test]
fn the_block_is_centred_at_center() {
    let center = [0.3, -0.2];
    for text in ["Hello", "scriber draws\nHI", "g"] {
        let [x0, y0, x1, y1] = bounds(&text_strokes(text, &options(0.05, center)).unwrap());
        assert!(((x0 + x1) / 2.0 - center[0]).abs() < ROUND_OFF, "{text}");
        assert!(((y0 + y1) / 2.0 - center[1]).abs() < ROUND_OFF, "{text}");
    }
}

#[test]
fn lines_stack_and_are_centred_on_each_other() {
    let height = 0.05;
    let one = text_strokes("H", &options(height, [0.0, 0.0])).unwrap();
    let two = text_strokes("H\nH", &options(height, [0.0, 0.0])).unwrap();
    assert_eq!(two.len(), 2 * one.len());
    let [_, y0, _, y1] = bounds(&two);
    assert!((y1 - y0 - (LINE_SPACING + 1.0) * height).abs() < ROUND_OFF);
    // The second H is the first moved down by the line spacing.
    for (a, b) in two[..3].iter().zip(&two[3..]) {
        for (p, q) in a.iter().zip(b) {
            assert!((p[0] - q[0]).abs() < ROUND_OFF);
            assert!((p[1] - LINE_SPACING * height - q[1]).abs() < ROUND_OFF);
        }
    }
    // A short line under a long one shares its centre; \r\n is a line break too.
    let block = text_strokes("HHHH\r\nH", &options(height, [0.0, 0.0])).unwrap();
    let (first, second) = block.split_at(12);
    let centre = |s: &[Polyline]| {
        let [x0, _, x1, _] = bounds(s);
        (x0 + x1) / 2.0
    };
    assert!((centre(first) - centre(second)).abs() < ROUND_OFF);
}

#[test]
fn letters_advance_by_their_hershey_widths() {
    // Roman Simplex `H` is 22 units wide (bearings -11..11) with a cap height of 21 units,
    // so in "HH" the second letter sits 22/21 cap heights right of the first.
    let height = 0.021;
    let pair = text_strokes("HH", &options(height, [0.0, 0.0])).unwrap();
    for (a, b) in pair[..3].iter().zip(&pair[3..]) {
        for (p, q) in a.iter().zip(b) {
            assert!((q[0] - p[0] - 0.022).abs() < ROUND_OFF && (q[1] - p[1]).abs() < ROUND_OFF);
        }
    }
    // A space is 16 units: "H H" is that much wider than "HH".
    let [a0, _, a1, _] = bounds(&pair);
    let [b0, _, b1, _] = bounds(&text_strokes("H H", &options(height, [0.0, 0.0])).unwrap());
    assert!((b1 - b0 - (a1 - a0) - 0.016).abs() < ROUND_OFF);
}

#[test]
fn letters_have_the_strokes_of_their_shapes() {
    // Two uprights and a bar; one loop; stem and bar; stem and three arms; stem and dot;
    // two legs and a bar; two diagonals; an exclamation's bar and dot.
    for (letter, count) in [
        ("H", 3),
        ("O", 1),
        ("T", 2),
        ("E", 4),
        ("i", 2),
        ("A", 3),
        ("X", 2),
        ("!", 2),
    ] {
        let strokes = text_strokes(letter, &options(0.05, [0.0, 0.0])).unwrap();
        assert_eq!(strokes.len(), count, "{letter}");
        assert!(strokes.iter().all(|s| s.len() >= 2));
    }
    let o = text_strokes("O", &options(0.05, [0.0, 0.0])).unwrap();
    assert_eq!(o[0].first(), o[0].last(), "an O closes");
    // Strokes come in reading order: "TH" starts with the T's strokes, left of the H's.
    let th = text_strokes("TH", &options(0.05, [0.0, 0.0])).unwrap();
    assert_eq!(th.len(), 5);
    assert!(bounds(&th[..2])[2] < bounds(&th[2..])[0]);
}

fn field_and_problem(text: &str, options: &TextOptions) -> (String, String) {
    match text_strokes(text, options) {
        Err(Error::InvalidScenario { field, problem }) => (field, problem),
        other => panic!("expected an error, got {other:?}"),
    }
}

#[test]
fn unknown_characters_and_bad_options_are_clear_errors() {
    let ok = options(0.05, [0.0, 0.0]);
    let (field, problem) = field_and_problem("Hé", &ok);
    assert_eq!(field, "text");
    assert!(problem.contains("'é' (U+00E9) at line 1, column 2"), "{problem}");
    let (_, problem) = field_and_problem("AB\nC\tD", &ok);
    assert!(
        problem.contains("'\\t' (U+0009) at line 2, column 2"),
        "{problem}"
    );
    let (_, problem) = field_and_problem(" \n  ", &ok);
    assert!(problem.contains("nothing to draw"), "{problem}");
    assert_eq!(field_and_problem("", &ok).0, "text");
    for height in [0.0, -0.01, f64::INFINITY] {
        assert_eq!(field_and_problem("H", &options(height, [0.0, 0.0])).0, "height");
    }
    let rough = TextOptions {
        tolerance: 0.0,
        ..ok.clone()
    };
    assert_eq!(field_and_problem("H", &rough).0, "tolerance");
    assert_eq!(
        field_and_problem("H", &options(0.05, [f64::NAN, 0.0])).0,
        "center"
    );
    let (_, problem) = field_and_problem(&"8".repeat(40_000), &ok);
    assert!(problem.contains("limit of 1000000 points"), "{problem}");
}
