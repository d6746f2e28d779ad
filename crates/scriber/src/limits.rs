//! The bounds every input is checked against, in one place.
//!
//! Every count, size, duration and physical value a scenario or robot file gives is checked
//! against a bound below before any work is sized from it, so no input, however absurd,
//! makes scriber loop, allocate without end or overflow an integer: it is refused with an
//! error naming the key and the limit. The bounds are wide: each is far beyond any real
//! robot or drawing task (the reason is beside each constant), so they only stop mistakes
//! (a unit slip, a typo of ten zeros) and hostile files.
//!
//! | what | bound | why |
//! | --- | --- | --- |
//! | samples of a run (all segments, pen-up moves included) | [`MAX_TOTAL_SAMPLES`] = 10^7 | 10x the largest run documented (10^6); a CSV of about 3 GB |
//! | duration of a run, and of one segment | [`MAX_DURATION_S`] = 86 400 s (1 day) | a drawing or polishing task takes minutes to hours |
//! | sample rate (`rate`, `travel_rate`; per-segment timing: `duration / samples` at least 1/[`MAX_RATE_HZ`] = 10 us) | [`MAX_RATE_HZ`] = 100 kHz | 10x the fastest robot control loops (1-10 kHz) |
//! | speed (`speed`, `travel_speed`) | [`MAX_SPEED_M_S`] = 10 m/s | the fastest arms move their tool at a few m/s |
//! | acceleration (`acceleration`, `travel_acceleration`) | [`MAX_ACCELERATION_M_S2`] = 1000 m/s^2 | 100 g, beyond any arm |
//! | corner blend tolerance (`corner_tolerance`) | [`MAX_CORNER_TOLERANCE_M`] = 0.01 m | a blend that cuts a corner by more than a centimetre redraws the drawing |
//! | shapes in a drawing | [`MAX_SHAPES`] = 100 000 | a hand-written file has tens |
//! | strokes of a drawing | [`MAX_STROKES`] = 100 000 | stroke ordering is about linear beyond 2000 strokes, so this stays seconds |
//! | segments of a drawing (drawn and pen-up) | [`MAX_SEGMENTS`] = 10^6 | each segment takes at least one sample |
//! | polygon sides | [`MAX_POLYGON_SIDES`] = 100 000 | a circle is better drawn as a `circle` |
//! | passes (lines) or loops (spiral) of one fill | [`MAX_FILL_PASSES`] = 100 000 | 1 mm passes across 100 m |
//! | edge tests of one fill (each edge against the lines its pen-widened span crosses; a spiral: loops x edges^2) | [`MAX_FILL_WORK`] = 10^7 | a fraction of a second; a 1000-edge outline at 1000 passes |
//! | shape angles (`start_deg`, `sweep_deg`) | `abs` up to [`MAX_ANGLE_DEG`] = 3600 deg | ten turns: an arc of more retraces itself for nothing |
//! | polyline points | [`MAX_SEGMENTS`] | as segments |
//! | text length | [`MAX_TEXT_CHARS`] = 10 000 characters | a page of text |
//! | SVG and text curve pieces | [`crate::task::svg::MAX_POINTS`] = 10^6 points, [`crate::task::svg::MAX_ARC_CUBICS`] a single arc | see [`crate::task::svg`] |
//! | drawing size (largest side of its bounding box, after `scale`) | [`MIN_DRAWING_SIZE_M`] = 1 um to [`MAX_DRAWING_SIZE_M`] = 100 m | below a micrometre the pen cannot draw; no arm reaches 100 m |
//! | `drawing.scale` | [`MIN_SCALE`] = 1e-9 to [`MAX_SCALE`] = 1e9 | a drawing given in nanometres or in kilometres still places |
//! | coordinates (`wall.point`, `drawing.origin`, shape points and centres after scale) | [`MAX_COORDINATE_M`] = 1000 m | robots stand within metres of their work |
//! | `drawing.clearance` | up to [`MAX_CLEARANCE_M`] = 1 m | pen-up moves lift millimetres to centimetres |
//! | link radii | up to [`MAX_LINK_RADIUS_M`] = 2 m | the thickest industrial arm links are under 0.5 m |
//! | `contact.force` | up to [`MAX_FORCE_N`] = 10 kN | heavy-payload arms press at most a few kN |
//! | `contact.friction` | up to [`MAX_FRICTION`] = 2 | rubber on dry surfaces is about 1 |
//! | joint values (start, guess, `eval --q`) | `abs(q)` up to [`MAX_JOINT_VALUE`] = 1000 rad (or m) | 160 turns: continuous joints turn a few |
//! | closed-loop and null-space gains | up to [`MAX_GAIN_PER_S`] = 10^4 1/s | also stay below 1 / step, checked with the schedule |
//! | null-space weights | up to [`MAX_WEIGHT`] = 10^6 | relative weights |
//! | `solver.cutoff` | above 0 and below 1 | a relative rank cutoff |
//! | `solver.singular_threshold`, `solver.damping` | up to [`MAX_SINGULAR_VALUE`] = 10 | a Jacobian's singular values are about the arm's reach in m |
//! | `solver.tracking_tolerance` | [`MIN_TRACKING_TOLERANCE_M`] = 1 nm to [`MAX_TRACKING_TOLERANCE_M`] = 1 m | finer than the integration's rounding, or coarser than the drawing, means nothing |
//! | robot lengths (joint placements from DH `a`, `d` or URDF origins, the TCP offset) | `abs` up to [`MAX_ROBOT_LENGTH_M`] = 10 km a coordinate; centres of mass within twice that of their joint | the largest arms reach a few m, and a robot written in millimetres by mistake must still load for `scriber robot compare` to say so |
//! | link and tool masses | up to [`MAX_MASS_KG`] = 10 000 kg | the heaviest industrial arms weigh 5 t in all |
//! | inertia components | up to [`MAX_INERTIA_KG_M2`] = 10^12 kg m^2 | what 10 t at 10 km gives: no body within the mass and length bounds is refused |
//! | gravity | up to [`MAX_GRAVITY_M_S2`] = 100 m/s^2 | 10 g |
//! | joint limits (positions) | `abs` up to [`MAX_JOINT_VALUE`] | as joint values |
//! | speed limits | up to [`MAX_JOINT_SPEED`] = 1000 rad/s (or m/s) | motors spin at most a few hundred rad/s |
//! | acceleration limits | up to [`MAX_JOINT_ACCELERATION`] = 10^5 rad/s^2 (or m/s^2) | a few hundred rad/s^2 is fast for an arm joint |
//! | rated torques | up to [`MAX_TORQUE_N_M`] = 10^7 N m (or N) | the largest arms' joints carry 10^5 N m |
//! | runs of a `scriber sweep` (the product of its `--vary` counts) | [`MAX_SWEEP_RUNS`] = 10^6 | a million runs of the default scenario take days on a workstation |
//! | values of one `--vary` key | [`MAX_SWEEP_VALUES`] = 10 000 | a heatmap has a few hundred pixels a side |
//! | values echoed in messages | [`MAX_ECHO_CHARS`] = 60 characters; parser message lines [`MAX_MESSAGE_LINE_CHARS`] = 200 ([`cut_lines`]) | a pasted 200 KB value gives a short message |

/// Largest number of samples of a run (the start plus one after every step, pen-up moves
/// included).
pub const MAX_TOTAL_SAMPLES: u64 = 10_000_000;
/// Longest run, and longest segment, s (one day).
pub const MAX_DURATION_S: f64 = 86_400.0;
/// Highest sample rate, Hz.
pub const MAX_RATE_HZ: f64 = 100_000.0;
/// Highest pen speed, m/s.
pub const MAX_SPEED_M_S: f64 = 10.0;
/// Highest pen acceleration, m/s^2.
pub const MAX_ACCELERATION_M_S2: f64 = 1000.0;
/// Largest distance a corner's blend arc may pass from its vertex, m.
pub const MAX_CORNER_TOLERANCE_M: f64 = 0.01;
/// Most shapes in a drawing.
pub const MAX_SHAPES: usize = 100_000;
/// Most strokes in a drawing.
pub const MAX_STROKES: usize = 100_000;
/// Most segments (drawn and pen-up) in a drawing, and most points in a polyline.
pub const MAX_SEGMENTS: usize = 1_000_000;
/// Largest magnitude of a shape's angle (`start_deg`, `sweep_deg`), degrees: ten turns.
pub const MAX_ANGLE_DEG: f64 = 3600.0;
/// Most sides of a regular polygon.
pub const MAX_POLYGON_SIDES: usize = 100_000;
/// Most passes (lines) or loops (spiral) of one fill.
pub const MAX_FILL_PASSES: usize = 100_000;
/// Most edge tests of one fill: each edge of the outline against each line its span,
/// widened by half the pen width, crosses (a spiral: loops times edges squared).
pub const MAX_FILL_WORK: usize = 10_000_000;
/// Longest text of a `text` shape, characters.
pub const MAX_TEXT_CHARS: usize = 10_000;
/// Smallest drawing (largest side of its bounding box), m.
pub const MIN_DRAWING_SIZE_M: f64 = 1e-6;
/// Largest drawing (largest side of its bounding box), m.
pub const MAX_DRAWING_SIZE_M: f64 = 100.0;
/// Smallest `drawing.scale`.
pub const MIN_SCALE: f64 = 1e-9;
/// Largest `drawing.scale`.
pub const MAX_SCALE: f64 = 1e9;
/// Largest coordinate of a point in a scenario (wall point, drawing origin, placed shapes), m.
pub const MAX_COORDINATE_M: f64 = 1000.0;
/// Largest pen-up clearance, m.
pub const MAX_CLEARANCE_M: f64 = 1.0;
/// Largest link radius for the wall clearance check, m.
pub const MAX_LINK_RADIUS_M: f64 = 2.0;
/// Largest pressing force, N.
pub const MAX_FORCE_N: f64 = 10_000.0;
/// Largest Coulomb friction coefficient.
pub const MAX_FRICTION: f64 = 2.0;
/// Largest magnitude of a joint value (start joints, IK guess, `eval`'s joint values, joint
/// limits), rad or m.
pub const MAX_JOINT_VALUE: f64 = 1000.0;
/// Largest feedback gain (closed-loop position and orientation, null space), 1/s.
pub const MAX_GAIN_PER_S: f64 = 10_000.0;
/// Largest null-space weight.
pub const MAX_WEIGHT: f64 = 1e6;
/// Largest singular threshold and damping of the damped solve.
pub const MAX_SINGULAR_VALUE: f64 = 10.0;
/// Smallest tracking tolerance, m.
pub const MIN_TRACKING_TOLERANCE_M: f64 = 1e-9;
/// Largest tracking tolerance, m.
pub const MAX_TRACKING_TOLERANCE_M: f64 = 1.0;
/// Largest magnitude of a coordinate of a robot's joint placements and TCP offset, m. Far
/// beyond any arm (a few m) so that a robot written in millimetres by mistake still loads
/// and `scriber robot compare` can say so (a 3 m arm is 3000 "m" then).
pub const MAX_ROBOT_LENGTH_M: f64 = 10_000.0;
/// Largest mass of a link or tool, kg.
pub const MAX_MASS_KG: f64 = 10_000.0;
/// Largest magnitude of an inertia component, kg m^2: about what the mass and length bounds
/// allow (10 t, 10 km), so it refuses only values of overflow scale, never a body the other
/// bounds accept.
pub const MAX_INERTIA_KG_M2: f64 = 1e12;
/// Largest gravity magnitude, m/s^2.
pub const MAX_GRAVITY_M_S2: f64 = 100.0;
/// Largest joint speed limit, rad/s or m/s.
pub const MAX_JOINT_SPEED: f64 = 1000.0;
/// Highest joint acceleration limit, rad/s^2 (or m/s^2).
pub const MAX_JOINT_ACCELERATION: f64 = 1e5;
/// Largest rated joint torque, N m (or force, N).
pub const MAX_TORQUE_N_M: f64 = 1e7;
/// Most runs of one `scriber sweep`: the product of its `--vary` counts.
pub const MAX_SWEEP_RUNS: u64 = 1_000_000;
/// Most values one `scriber sweep --vary` key takes (its `COUNT`, or its list's length).
pub const MAX_SWEEP_VALUES: u64 = 10_000;
/// Longest value echoed in a message, characters.
pub const MAX_ECHO_CHARS: usize = 60;

/// A number for a message: plain for ordinary magnitudes, `1.5e300`-style (shortest exact
/// form) for huge or tiny ones, so no message prints a 300-digit number.
pub fn show(value: f64) -> String {
    let magnitude = value.abs();
    if !value.is_finite() || value == 0.0 || (1e-4..1e15).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// Text for a message, cut to [`MAX_ECHO_CHARS`] characters with an ellipsis.
pub fn echo(text: &str) -> String {
    match text.char_indices().nth(MAX_ECHO_CHARS) {
        None => text.to_string(),
        Some((cut, _)) => format!("{}... ({} characters)", &text[..cut], text.chars().count()),
    }
}

/// Longest line of a message from a parser (a TOML error's snippet echoes the file's line).
pub const MAX_MESSAGE_LINE_CHARS: usize = 200;

/// `message` with every line cut to [`MAX_MESSAGE_LINE_CHARS`] characters (with an
/// ellipsis): for parser messages that echo the input, such as TOML's snippet of the line
/// and serde's ``unknown variant `...` ``.
pub fn cut_lines(message: &str) -> String {
    message
        .split('\n')
        .map(|line| match line.char_indices().nth(MAX_MESSAGE_LINE_CHARS) {
            None => line.to_string(),
            Some((cut, _)) => format!("{}...", &line[..cut]),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// `Err(problem)` unless `value` is finite and within `[low, high]`; the problem names the
/// range and the value (the caller adds the key and the unit).
pub fn check_range(value: f64, low: f64, high: f64, unit: &str) -> std::result::Result<f64, String> {
    if value.is_finite() && (low..=high).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "must be a finite number from {} to {}{unit}, got {}",
            show(low),
            show(high),
            show(value)
        ))
    }
}

/// `Err(problem)` unless `value` is finite, above 0 and at most `high`.
pub fn check_positive(value: f64, high: f64, unit: &str) -> std::result::Result<f64, String> {
    if value.is_finite() && value > 0.0 && value <= high {
        Ok(value)
    } else {
        Err(format!(
            "must be a finite number > 0 and at most {}{unit}, got {}",
            show(high),
            show(value)
        ))
    }
}

/// Fixed-length arrays in files: exactly `N` numbers, so `[1, 0, 0, 5]` for a 3-vector is an
/// error instead of being cut to 3. Use as `#[serde(deserialize_with = "exact")]` (with
/// [`exact::exact_option`] and [`exact::exact_list`] for `Option` and `Vec` fields).
pub mod exact {
    use serde::de::{Deserialize, Deserializer, Error, IgnoredAny, SeqAccess, Visitor};
    use std::fmt;

    struct Exact<const N: usize>([f64; N]);

    struct ExactVisitor<const N: usize>;

    impl<'de, const N: usize> Visitor<'de> for ExactVisitor<N> {
        type Value = Exact<N>;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "an array of exactly {N} numbers")
        }

        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Exact<N>, A::Error> {
            let mut values = [0.0; N];
            for (k, value) in values.iter_mut().enumerate() {
                *value = seq
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(k, &self))?;
            }
            let mut found = N;
            while seq.next_element::<IgnoredAny>()?.is_some() {
                found += 1;
            }
            if found != N {
                return Err(A::Error::invalid_length(found, &self));
            }
            Ok(Exact(values))
        }
    }

    impl<'de, const N: usize> Deserialize<'de> for Exact<N> {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_seq(ExactVisitor::<N>)
        }
    }

    /// Exactly `N` numbers.
    ///
    /// # Errors
    /// The deserializer's error, saying how many numbers were found and expected.
    pub fn exact<'de, D: Deserializer<'de>, const N: usize>(deserializer: D) -> Result<[f64; N], D::Error> {
        Exact::<N>::deserialize(deserializer).map(|e| e.0)
    }

    /// An optional array of exactly `N` numbers (use with `#[serde(default)]`).
    ///
    /// # Errors
    /// As [`exact`].
    pub fn exact_option<'de, D: Deserializer<'de>, const N: usize>(
        deserializer: D,
    ) -> Result<Option<[f64; N]>, D::Error> {
        Option::<Exact<N>>::deserialize(deserializer).map(|e| e.map(|e| e.0))
    }

    /// A list of arrays of exactly `N` numbers each.
    ///
    /// # Errors
    /// As [`exact`].
    pub fn exact_list<'de, D: Deserializer<'de>, const N: usize>(
        deserializer: D,
    ) -> Result<Vec<[f64; N]>, D::Error> {
        Vec::<Exact<N>>::deserialize(deserializer).map(|v| v.into_iter().map(|e| e.0).collect())
    }
}

/// Sample counts in files: a whole number, with a message that says so (and gives the
/// range, 1 to [`MAX_TOTAL_SAMPLES`]) for a float (`1e12`) or a negative number. The range
/// itself is checked by the reader, which knows the key's full name. Use as
/// `#[serde(default, deserialize_with = "samples::option")]` (or `samples::list`).
pub mod samples {
    use super::MAX_TOTAL_SAMPLES;
    use serde::de::{Deserialize, Deserializer, Error, Unexpected, Visitor};
    use std::fmt;

    struct Samples(usize);

    struct SamplesVisitor;

    impl<'de> Visitor<'de> for SamplesVisitor {
        type Value = Samples;

        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(
                f,
                "a whole number of samples from 1 to the limit of {MAX_TOTAL_SAMPLES}"
            )
        }

        fn visit_u64<E: Error>(self, value: u64) -> Result<Samples, E> {
            // Saturates on 32-bit targets; the reader's range check refuses it then.
            Ok(Samples(usize::try_from(value).unwrap_or(usize::MAX)))
        }

        fn visit_i64<E: Error>(self, value: i64) -> Result<Samples, E> {
            match u64::try_from(value) {
                Ok(value) => self.visit_u64(value),
                Err(_) => Err(E::invalid_value(Unexpected::Signed(value), &self)),
            }
        }

        fn visit_f64<E: Error>(self, value: f64) -> Result<Samples, E> {
            Err(E::invalid_type(Unexpected::Float(value), &self))
        }
    }

    impl<'de> Deserialize<'de> for Samples {
        fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
            deserializer.deserialize_u64(SamplesVisitor)
        }
    }

    /// An optional sample count.
    ///
    /// # Errors
    /// The deserializer's error, saying what was found and the range expected.
    pub fn option<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<usize>, D::Error> {
        Option::<Samples>::deserialize(deserializer).map(|s| s.map(|s| s.0))
    }

    /// An optional list of sample counts.
    ///
    /// # Errors
    /// As [`option`].
    pub fn list<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<Vec<usize>>, D::Error> {
        Option::<Vec<Samples>>::deserialize(deserializer)
            .map(|s| s.map(|v| v.into_iter().map(|s| s.0).collect()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(show(5.0), "5");
        assert_eq!(show(0.001), "0.001");
        assert_eq!(show(1e300), "1e300");
        assert_eq!(show(-1e-310), "-1e-310");
        assert_eq!(show(f64::MAX), "1.7976931348623157e308");
        assert_eq!(show(123456.0), "123456");
        assert_eq!(show(f64::NAN), "NaN");
    }

    #[test]
    fn echoed_text_is_cut() {
        assert_eq!(echo("circle"), "circle");
        let long = "x".repeat(200_000);
        let cut = echo(&long);
        assert!(cut.len() < 100 && cut.contains("200000 characters"), "{cut}");
        // Never cuts inside a character.
        let wide = "é".repeat(100);
        assert!(echo(&wide).starts_with(&"é".repeat(MAX_ECHO_CHARS)));
    }

    #[test]
    fn long_message_lines_are_cut() {
        let snippet = format!("line 2\n  | shape = \"{}\"\n  |   ^^^", "q".repeat(200_000));
        let cut = cut_lines(&snippet);
        assert_eq!(cut.lines().count(), 3);
        assert!(
            cut.lines()
                .all(|l| l.chars().count() <= MAX_MESSAGE_LINE_CHARS + 3),
            "{cut}"
        );
        assert_eq!(cut_lines("short\nlines"), "short\nlines");
    }

    #[test]
    fn ranges_are_inclusive_and_refuse_non_finite() {
        assert_eq!(check_range(10.0, 0.0, 10.0, " N"), Ok(10.0));
        assert!(check_range(10.000001, 0.0, 10.0, " N")
            .unwrap_err()
            .contains("from 0 to 10 N"));
        assert!(check_range(f64::NAN, 0.0, 10.0, "").is_err());
        assert!(check_positive(0.0, 1.0, " m").is_err());
        assert_eq!(check_positive(1.0, 1.0, " m"), Ok(1.0));
        assert!(check_positive(1e308, 1.0, " m").unwrap_err().contains("1e308"));
    }

    #[derive(Debug, serde::Deserialize)]
    struct Arrays {
        #[serde(default, deserialize_with = "exact::exact_option")]
        normal: Option<[f64; 3]>,
        #[serde(default, deserialize_with = "exact::exact_list")]
        points: Vec<[f64; 2]>,
    }

    #[derive(Debug, serde::Deserialize)]
    struct Counts {
        #[serde(default, deserialize_with = "samples::option")]
        n: Option<usize>,
        #[serde(default, deserialize_with = "samples::list")]
        list: Option<Vec<usize>>,
    }

    #[test]
    fn sample_counts_are_whole_and_bounded() {
        let ok: Counts = toml::from_str("n = 10000000\nlist = [1, 2]").unwrap();
        assert_eq!((ok.n, ok.list), (Some(10_000_000), Some(vec![1, 2])));
        // Out of range but whole: left to the reader, which names the key.
        let big: Counts = toml::from_str("n = 10000001").unwrap();
        assert_eq!(big.n, Some(10_000_001));
        for text in ["n = 1e12", "n = -3", "n = 10.0", "list = [5, 1.5]"] {
            let err = toml::from_str::<Counts>(text).unwrap_err().to_string();
            assert!(
                err.contains("a whole number of samples from 1 to the limit of 10000000"),
                "{text}: {err}"
            );
        }
    }

    #[test]
    fn arrays_have_their_exact_length() {
        let ok: Arrays = toml::from_str("normal = [1, 0, 0]\npoints = [[0, 1], [2, 3]]").unwrap();
        assert_eq!(ok.normal, Some([1.0, 0.0, 0.0]));
        assert_eq!(ok.points, vec![[0.0, 1.0], [2.0, 3.0]]);
        assert_eq!(toml::from_str::<Arrays>("").unwrap().normal, None);
        for (text, found) in [
            ("normal = [1, 0, 0, 5]", "4"),
            ("normal = [1, 0]", "2"),
            ("points = [[0, 1, 2]]", "3"),
        ] {
            let err = toml::from_str::<Arrays>(text).unwrap_err().to_string();
            assert!(
                err.contains(&format!("invalid length {found}")) && err.contains("exactly"),
                "{text}: {err}"
            );
        }
    }
}
