//! Plots for the scriber report: joint torques over time and the shape drawn
//! on the wall.
//!
//! Every figure is written twice, as SVG and as PNG. Text comes from DejaVu
//! Sans, which is embedded in the binary (see `assets/`), so the plots look the
//! same on a machine without any system font. Files are written atomically
//! ([`crate::output::Staged`]): a figure is rendered into temporary files next
//! to its destinations and both are renamed over them once both are written, so
//! a failed run never leaves half a file behind.
//!
//! Large inputs are decimated before drawing (min/max per bucket, so peaks
//! survive) and non-finite values are skipped: the line is broken where they
//! are. Every such decimation and thinning is in [`crate::output::decimate`].
//!
//! Where things are:
//!
//! - `torques.rs`: the joint-torque figure, [`write_torques`], with its input [`TorquePlot`]
//!   made of [`Series`].
//! - `shape.rs`: the shape figure, [`write_shape`], with its input [`ShapePlot`].
//! - `speed.rs`: the fastest timing's pen speed by binding limit, [`write_speed`], with its
//!   input [`SpeedPlot`].
//! - `recorder.rs`: [`FigureRecorder`], what the figures keep while a run streams its samples,
//!   and the two figures of the finished run.
//! - `chart/`, the toolkit both figures are drawn with: the font, text sizes and colours
//!   (`style.rs`), ranges, ticks and number formatting (`axis.rs`), where a legend goes
//!   (`legend.rs`), dashed and wide polylines (`lines.rs`), and rendering a figure to both files
//!   (`mod.rs`).
//! - `tests.rs`: tests of both figures through [`write_torques`] and [`write_shape`].

pub mod chart;
mod recorder;
mod shape;
mod speed;
#[cfg(test)]
mod tests;
mod torques;

pub use recorder::FigureRecorder;
pub use shape::{write_shape, ShapePlot};
pub use speed::{speed_svg, write_speed, SpeedPlot};
pub use torques::{write_torques, Series, TorquePlot};
