//! Where a sweep's rows go, in grid order, whether they come from its runs or from the
//! shards being merged: `sweep.csv` and `sweep.jsonl`, the counts, the best run and the
//! heatmap, and the closing lines that name the best run.

use super::heatmap::{Heatmap, MAX_HEATMAP_CELLS};
use super::rows::{Metrics, Row, Writer};
use super::Grid;
use crate::cli::HeatmapColor;
use crate::output::names;
use anyhow::{Context, Result};
use std::path::Path;

/// The best feasible run so far: the largest force headroom, ties to the smaller limiting
/// share, then to the earlier run.
#[derive(Default)]
struct Best {
    best: Option<BestRun>,
}

/// A sweep's best run: its index, its force headroom (`-inf` for none) and its limiting share.
pub(super) type BestRun = (usize, f64, f64);

impl Best {
    /// The ordering key of a feasible run: headroom (none is the least), share (none is 0).
    fn key(m: &Metrics) -> (f64, f64) {
        (
            m.force_headroom_n.unwrap_or(f64::NEG_INFINITY),
            m.limiting_share.unwrap_or(0.0),
        )
    }

    fn add(&mut self, row: &Row) {
        let Ok(m) = &row.outcome else { return };
        if !m.feasible {
            return;
        }
        let (h, s) = Self::key(m);
        let better = match self.best {
            None => true,
            Some((_, bh, bs)) => h > bh || (h == bh && s < bs),
        };
        if better {
            self.best = Some((row.index, h, s));
        }
    }
}

/// `text` as one shell word.
fn shell_word(text: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "._-+=/:,@%".contains(c);
    if !text.is_empty() && text.chars().all(plain) {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}

/// The heatmap a sweep of `grid` draws: of its first two keys, unless `--no-plots`, or the
/// grid has one key, or the two make too many cells (said on stderr unless `quiet`).
pub(super) fn heatmap_for(grid: &Grid, plots: bool, color: HeatmapColor, quiet: bool) -> Option<Heatmap> {
    if grid.axes.len() < 2 || !plots {
        return None;
    }
    let cells = Heatmap::cells_of(grid);
    if cells <= MAX_HEATMAP_CELLS {
        return Some(Heatmap::new(grid, color));
    }
    if !quiet {
        eprintln!(
            "note: no heatmap: the first two varied keys make {cells} cells, more than the {MAX_HEATMAP_CELLS} a heatmap draws"
        );
    }
    None
}

/// Where a sweep's rows go, in grid order: both files, the counts, the best run and the
/// heatmap. `scriber sweep` and `scriber sweep merge` write through the same one, so a merged
/// sweep is the sweep.
pub(super) struct Collector<'a> {
    writer: Writer<'a>,
    heatmap: Option<Heatmap>,
    best: Best,
    /// Rows taken.
    pub rows: usize,
    pub feasible: usize,
    /// Rows of runs that could not be built or simulated.
    pub failed: usize,
    pub simulate_seconds: f64,
}

impl<'a> Collector<'a> {
    /// Creates `sweep.csv` and `sweep.jsonl` in `dir`.
    pub fn new(dir: &Path, grid: &'a Grid, heatmap: Option<Heatmap>) -> Result<Self> {
        Ok(Collector {
            writer: Writer::create(dir, grid)?,
            heatmap,
            best: Best::default(),
            rows: 0,
            feasible: 0,
            failed: 0,
            simulate_seconds: 0.0,
        })
    }

    /// Takes the next row.
    pub fn add(&mut self, row: &Row) -> Result<()> {
        self.writer.write(row)?;
        match &row.outcome {
            Ok(m) if m.feasible => self.feasible += 1,
            Ok(_) => {}
            Err(_) => self.failed += 1,
        }
        self.rows += 1;
        self.simulate_seconds += row.simulate_seconds;
        self.best.add(row);
        if let Some(h) = &mut self.heatmap {
            h.add(row);
        }
        Ok(())
    }

    /// Flushes the files and draws the heatmap into `dir`; the names written, and the best
    /// run: its index, headroom and share.
    pub fn finish(self, dir: &Path, out: &Path) -> Result<(Vec<String>, Option<BestRun>)> {
        self.writer.finish()?;
        let mut written = vec![names::SWEEP_CSV.to_string(), names::SWEEP_JSONL.to_string()];
        if let Some(h) = &self.heatmap {
            h.write(
                &dir.join(names::HEATMAP_SVG),
                &dir.join(names::HEATMAP_PNG),
                self.best.best.map(|b| b.0),
            )
            .with_context(|| format!("cannot write the heatmap into {}", out.display()))?;
            written.push("heatmap.svg/png".into());
        }
        Ok((written, self.best.best))
    }
}

/// The lines after a sweep (or a merge): the best run, and the `scriber draw` that repeats it.
pub(super) fn print_best(best: Option<BestRun>, grid: &Grid, scenario: &str, set: &[String]) {
    match best {
        Some((index, headroom, share)) => {
            let headroom = if headroom == f64::NEG_INFINITY {
                "none".to_string()
            } else {
                format!("{headroom:.1} N")
            };
            println!(
                "best: run {} ({}): force headroom {headroom}, limiting share {:.1}%",
                index + 1,
                grid.settings(index).join(", "),
                share * 100.0
            );
            let mut line = format!("  scriber draw {}", shell_word(scenario));
            for s in set.iter().cloned().chain(grid.settings(index)) {
                line.push_str(&format!(" --set {}", shell_word(&s)));
            }
            println!("{line}");
        }
        None => println!("best: no run is feasible"),
    }
}
