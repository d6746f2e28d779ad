//! The `[drawing]` section: shapes placed at `origin` with `scale`, strokes ordered and
//! joined by pen-up moves.

use super::check::*;
use super::file::*;
use crate::error::Result;
use crate::limits;
use crate::task::drawing::{Path, PenUpMoves, Segment, Shape, DEFAULT_CLEARANCE};
use crate::task::order::{Order, PenStart};
use crate::task::report_replica::report_arch;
use std::path::Path as FsPath;

/// The placed strokes in file order; `svg` files are resolved relative to `base`.
pub(super) fn drawing_strokes(drawing: &DrawingFile, base: &FsPath) -> Result<Vec<Vec<Segment>>> {
    let shapes: Vec<Shape> = match &drawing.shapes {
        Some(list) => list
            .iter()
            .cloned()
            .map(|shape| match shape {
                Shape::Svg {
                    file,
                    width,
                    height,
                    center,
                    tolerance,
                    fill,
                } => Shape::Svg {
                    file: base.join(file),
                    width,
                    height,
                    center,
                    tolerance,
                    fill,
                },
                other => other,
            })
            .collect(),
        None => vec![report_arch()],
    };
    let origin = drawing.origin.unwrap_or([0.0, 0.0]);
    let scale = drawing.scale.unwrap_or(1.0);
    Path::strokes_from_shapes(&shapes, origin, scale).map_err(|e| e.within("drawing"))
}

/// The strokes joined by pen-up moves in the order `drawing.order` asks for.
pub(super) fn drawing_path(
    drawing: &DrawingFile,
    strokes: Vec<Vec<Segment>>,
    start: PenStart,
) -> Result<Path> {
    let orders = Order::ALL.map(|o| (o, o.name()));
    let order = choice(
        "drawing.order",
        drawing.order.as_deref(),
        Order::Shortest,
        &orders,
    )?;
    let clearance = positive_at_most(
        "drawing.clearance",
        drawing.clearance.unwrap_or(DEFAULT_CLEARANCE),
        limits::MAX_CLEARANCE_M,
        " m",
    )?;
    Path::from_strokes(
        strokes,
        &PenUpMoves {
            clearance,
            order,
            start,
        },
    )
    .map_err(|e| e.within("drawing"))
}
