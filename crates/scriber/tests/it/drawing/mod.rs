//! Drawings: SVG files against hand-worked geometry and an independent SVG library, text,
//! drawings of several strokes, and the stroke order against vpype's.

mod fill;
mod order_vpype;
mod strokes;
mod svg;
mod svg_reference;
mod text;
