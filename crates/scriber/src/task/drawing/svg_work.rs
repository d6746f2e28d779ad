//! The work an SVG would make, bounded before any library is given it: how deep its
//! elements nest (the XML and SVG libraries recurse once a level) and how many cubics its
//! arcs would flatten into (their time grows with the square of that count).

/// Most points a drawing may flatten into; more is refused (raise the tolerance).
pub const MAX_POINTS: usize = 1_000_000;

/// The deepest nesting of elements an SVG may have; real drawings nest a few dozen levels,
/// and the SVG library recurses once a level.
pub const MAX_SVG_DEPTH: usize = 256;

/// The tolerance, in user units, at which usvg (and svgtypes) turn arcs into cubics.
const PARSER_ARC_TOLERANCE: f64 = 0.1;
/// Most cubics the SVG parser may make of one arc (1,000 is a radius of about 1e17 user
/// units; a 1 m circle in `mm` makes 11): its time grows with the square of this count.
pub const MAX_ARC_CUBICS: usize = 1_000;
/// Largest user-unit size of one unit of length (`1in` = 96 user units).
const LARGEST_UNIT: f64 = 96.0;

/// How many cubics the parser makes of an arc of radius `radius` sweeping `sweep` rad:
/// kurbo's `Arc::append_iter` formula, which usvg's arcs go through.
fn parser_arc_cubics(radius: f64, sweep: f64) -> f64 {
    let per_turn = (1.1163 * radius / PARSER_ARC_TOLERANCE)
        .powf(1.0 / 6.0)
        .max(3.999_999);
    let count = (per_turn * sweep.abs() / std::f64::consts::TAU).ceil();
    // kurbo's `as usize` turns NaN into no cubics at all.
    if count.is_nan() {
        0.0
    } else {
        count
    }
}

/// Refuses a document whose arcs would make the SVG parser build more than
/// [`MAX_ARC_CUBICS`] cubics of one arc or [`MAX_POINTS`] in all (it does so before scriber
/// sees any geometry), naming the first element at fault.
pub(super) fn check_arc_work(document: &usvg::roxmltree::Document) -> Result<(), String> {
    let mut total = 0.0;
    for node in document.descendants().filter(|n| n.is_element()) {
        let length = |key: &str| {
            node.attribute(key)
                .and_then(|value| value.parse::<svgtypes::Length>().ok())
                .map(|length| length.number.abs() * LARGEST_UNIT)
        };
        let (count, largest) = match node.tag_name().name() {
            "path" => node.attribute("d").map_or((0.0, 0.0), path_arc_cubics),
            name @ ("circle" | "ellipse" | "rect") => {
                // Four quarter turns of the largest radius given, at the largest unit (usvg
                // clamps a rectangle's corners to half its size): an upper bound.
                let mut radius = ["r", "rx", "ry"]
                    .iter()
                    .filter_map(|key| length(key))
                    .fold(0.0, f64::max);
                if name == "rect" {
                    let size = length("width")
                        .unwrap_or(0.0)
                        .max(length("height").unwrap_or(0.0));
                    radius = radius.min(size / 2.0);
                }
                if radius > 0.0 {
                    let quarter = parser_arc_cubics(radius, std::f64::consts::FRAC_PI_2);
                    (4.0 * quarter, quarter)
                } else {
                    (0.0, 0.0)
                }
            }
            _ => (0.0, 0.0),
        };
        total += count;
        // Never NaN (`parser_arc_cubics` maps it to 0), so `>` also catches infinities.
        let problem = if largest > MAX_ARC_CUBICS as f64 {
            format!("one of its arcs would make about {largest:.3e} curve pieces, more than the limit of {MAX_ARC_CUBICS} an arc")
        } else if total > MAX_POINTS as f64 {
            format!("its arcs would make about {count:.3e} curve pieces, more than the limit of {MAX_POINTS} for the whole drawing")
        } else {
            continue;
        };
        let position = document.text_pos_at(node.range().start);
        return Err(format!(
            "<{}> at line {}, column {}: {problem} (an arc radius far beyond the drawing's size?)",
            node.tag_name().name(),
            position.row,
            position.col
        ));
    }
    Ok(())
}

/// The cubics the parser makes of the arcs in path data `d`, following the current point as
/// svgtypes does (a parse error ends the path there, as in usvg): the total and the largest
/// for one arc.
fn path_arc_cubics(d: &str) -> (f64, f64) {
    use svgtypes::PathSegment as S;
    let (mut at, mut start) = (kurbo::Point::ZERO, kurbo::Point::ZERO);
    let (mut total, mut largest) = (0.0, 0.0f64);
    for segment in svgtypes::PathParser::from(d) {
        let Ok(segment) = segment else { break };
        let relative = |x: f64, y: f64, abs: bool| {
            if abs {
                kurbo::Point::new(x, y)
            } else {
                kurbo::Point::new(at.x + x, at.y + y)
            }
        };
        at = match segment {
            S::MoveTo { abs, x, y } => {
                start = relative(x, y, abs);
                start
            }
            S::LineTo { abs, x, y }
            | S::SmoothQuadratic { abs, x, y }
            | S::Quadratic { abs, x, y, .. }
            | S::SmoothCurveTo { abs, x, y, .. }
            | S::CurveTo { abs, x, y, .. } => relative(x, y, abs),
            S::HorizontalLineTo { abs, x } => kurbo::Point::new(if abs { x } else { at.x + x }, at.y),
            S::VerticalLineTo { abs, y } => kurbo::Point::new(at.x, if abs { y } else { at.y + y }),
            S::EllipticalArc {
                abs,
                rx,
                ry,
                x_axis_rotation,
                large_arc,
                sweep,
                x,
                y,
            } => {
                let to = relative(x, y, abs);
                let arc = kurbo::SvgArc {
                    from: at,
                    to,
                    radii: kurbo::Vec2::new(rx, ry),
                    x_rotation: x_axis_rotation.to_radians(),
                    large_arc,
                    sweep,
                };
                if let Some(arc) = kurbo::Arc::from_svg_arc(&arc) {
                    let count = parser_arc_cubics(arc.radii.x.max(arc.radii.y), arc.sweep_angle);
                    total += count;
                    largest = largest.max(count);
                }
                to
            }
            S::ClosePath { .. } => start,
        };
    }
    (total, largest)
}

/// Refuses elements nested deeper than [`MAX_SVG_DEPTH`] before any XML or SVG library sees
/// the text: both recurse once a level, and 20,000 nested groups overflowed the stack. A
/// plain scan of the tags (comments, CDATA, processing instructions and the DOCTYPE skipped,
/// quoted attribute values honoured); a malformed document is left to the XML parser.
pub(super) fn check_nesting(svg: &str) -> std::result::Result<(), String> {
    let bytes = svg.as_bytes();
    let skip_to = |from: usize, end: &str| {
        svg[from..]
            .find(end)
            .map_or(bytes.len(), |k| from + k + end.len())
    };
    let (mut at, mut depth) = (0usize, 0usize);
    while let Some(k) = svg.get(at..).and_then(|rest| rest.find('<')) {
        let start = at + k;
        let rest = &svg[start..];
        at = if rest.starts_with("<!--") {
            skip_to(start, "-->")
        } else if rest.starts_with("<![CDATA[") {
            skip_to(start, "]]>")
        } else if rest.starts_with("<?") {
            skip_to(start, "?>")
        } else if rest.starts_with("<!") {
            // A DOCTYPE, with its internal subset in brackets when it has one.
            match (rest.find('['), rest.find('>')) {
                (Some(open), Some(close)) if open < close => skip_to(start, "]>"),
                _ => skip_to(start, ">"),
            }
        } else if rest.starts_with("</") {
            depth = depth.saturating_sub(1);
            skip_to(start, ">")
        } else {
            // An opening tag: to its `>`, outside quoted values; `/>` closes it at once.
            let (mut end, mut quote) = (start + 1, None);
            while end < bytes.len() {
                match (quote, bytes[end]) {
                    (None, b'"' | b'\'') => quote = Some(bytes[end]),
                    (Some(q), c) if c == q => quote = None,
                    (None, b'>') => break,
                    _ => {}
                }
                end += 1;
            }
            if bytes.get(end - 1) != Some(&b'/') {
                depth += 1;
                if depth > MAX_SVG_DEPTH {
                    let line = svg[..start].matches('\n').count() + 1;
                    let column = start - svg[..start].rfind('\n').map_or(0, |n| n + 1) + 1;
                    let name: String = rest[1..]
                        .chars()
                        .take_while(|c| !c.is_whitespace() && *c != '>' && *c != '/')
                        .collect();
                    return Err(format!(
                        "elements nested more than {MAX_SVG_DEPTH} deep (at <{}>, line {line}, column {column}): \
                         flatten the groups in the editor (Inkscape: Edit > Select All, Object > Ungroup)",
                        crate::limits::echo(&name)
                    ));
                }
            }
            (end + 1).min(bytes.len())
        };
    }
    Ok(())
}
