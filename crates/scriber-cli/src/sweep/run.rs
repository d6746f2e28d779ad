//! The sweep's runs on a local pool of worker threads, and the writer that puts their rows in
//! grid order.
//!
//! Workers take run indices in order from one counter, so the runs finish roughly in order;
//! the writer keeps the rows that finished early in a small reorder buffer and writes each row
//! as soon as every earlier one is written. A worker does not start a run more than
//! [`REORDER_WINDOW`] runs ahead of the writer, so the buffer, and the memory, stay the same
//! whatever the size of the grid (one slow run holds the others back instead).

use super::heatmap::{Heatmap, MAX_HEATMAP_CELLS};
use super::rows::{Metrics, Row, Writer};
use super::shard::{Manifest, Shard};
use super::Grid;
use crate::cli::{HeatmapColor, SweepAction, SweepArgs};
use crate::output::names;
use crate::output::run::DrawRun;
use crate::output::set::OutputSet;
use anyhow::{Context, Result};
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use std::collections::BTreeMap;
use std::ops::{ControlFlow, Range};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Condvar, Mutex};
use std::time::Instant;

/// How far ahead of the writer a worker may start a run: the most rows waiting in the
/// reorder buffer.
pub const REORDER_WINDOW: usize = 256;

/// What every run shares: the scenario's text, read once, the `--set` overrides and the grid.
struct Plan {
    text: String,
    source_name: String,
    base: PathBuf,
    default_name: String,
    set: Vec<Override>,
    grid: Grid,
}

impl Plan {
    /// The scenario of run `index`: the text with the `--set` overrides, then the cell's, read
    /// as [`Scenario::load_with`] reads the file.
    fn scenario(&self, index: usize) -> scriber::error::Result<Scenario> {
        let mut overrides = self.set.clone();
        overrides.extend(self.grid.overrides(index));
        Scenario::from_str_with(
            &self.text,
            &self.source_name,
            &self.base,
            &self.default_name,
            &overrides,
        )
    }

    /// Builds and simulates run `index`; a failure, or a panic, is the row's error.
    fn run_one(&self, index: usize) -> Row {
        let started = Instant::now();
        let mut row = Row {
            index,
            outcome: Err(String::new()),
            lines: Vec::new(),
            build_seconds: 0.0,
            simulate_seconds: 0.0,
        };
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let scenario = match self.scenario(index) {
                Ok(s) => s,
                Err(e) => {
                    row.build_seconds = started.elapsed().as_secs_f64();
                    return Err(error_text(&e));
                }
            };
            row.build_seconds = started.elapsed().as_secs_f64();
            let simulating = Instant::now();
            let summary = simulate(&scenario.task, |_| ControlFlow::Continue(()));
            row.simulate_seconds = simulating.elapsed().as_secs_f64();
            let summary = summary.map_err(|e| error_text(&e))?;
            let run = DrawRun::new(&scenario, summary, row.simulate_seconds);
            row.lines = run.verdict_lines();
            Ok(metrics(&run))
        }));
        row.outcome = match caught {
            Ok(outcome) => outcome,
            Err(panic) => {
                let what = panic
                    .downcast_ref::<String>()
                    .map(String::as_str)
                    .or_else(|| panic.downcast_ref::<&str>().copied())
                    .unwrap_or("a panic");
                Err(format!(
                    "internal error (a bug in scriber, please report it): {what}"
                ))
            }
        };
        row
    }
}

/// An error and its causes on one line.
fn error_text(e: &scriber::error::Error) -> String {
    let text = e.to_string();
    text.lines().map(str::trim).collect::<Vec<_>>().join(" ")
}

/// The row's numbers, as `summary.json` gives them.
fn metrics(run: &DrawRun) -> Metrics {
    let (v, s) = (&run.verdict, &run.summary);
    Metrics {
        feasible: v.feasible,
        first_violation: v.first_violations.first().map(|x| x.kind.key()),
        limiting_joint: v.limiting_joint.as_ref().map(|j| j.joint),
        limiting_share: v.limiting_joint.as_ref().map(|j| j.share),
        force_headroom_n: v.headroom.and_then(|h| h.force),
        headroom_joint: v.headroom.map(|h| h.joint),
        min_link_wall_clearance_m: v.link_clearance.map(|c| c.distance),
        max_tracking_error_m: s.max_tracking_error,
        min_manipulability: s.min_manipulability,
        limiting_speed_share: v.limiting_speed.map(|x| x.share),
        duration_s: s.duration,
    }
}

/// Runs `run_one` for every index of `runs` on `jobs` threads and hands the rows to
/// `consume` in index order. The first error of `consume` stops the runs and is returned.
fn run_all(
    runs: Range<usize>,
    jobs: usize,
    run_one: impl Fn(usize) -> Row + Sync,
    mut consume: impl FnMut(Row) -> Result<()>,
) -> Result<()> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("scriber-sweep-{i}"))
        .build()
        .context("cannot start the worker threads")?;
    let (start, end) = (runs.start, runs.end);
    let next = AtomicUsize::new(start);
    let stop = AtomicBool::new(false);
    // How many rows are written, for the workers' window.
    let written = (Mutex::new(0usize), Condvar::new());
    let (sender, receiver) = mpsc::channel::<Row>();
    std::thread::scope(|scope| {
        let (next, stop, written, run_one) = (&next, &stop, &written, &run_one);
        scope.spawn(move || {
            pool.scope(|s| {
                for _ in 0..jobs {
                    let sender = sender.clone();
                    s.spawn(move |_| loop {
                        let index = next.fetch_add(1, Ordering::Relaxed);
                        if index >= end {
                            break;
                        }
                        {
                            let (count, changed) = written;
                            let mut count = count.lock().unwrap_or_else(|p| p.into_inner());
                            while index - start >= *count + REORDER_WINDOW && !stop.load(Ordering::Relaxed) {
                                count = changed.wait(count).unwrap_or_else(|p| p.into_inner());
                            }
                        }
                        if stop.load(Ordering::Relaxed) || sender.send(run_one(index)).is_err() {
                            break;
                        }
                    });
                }
                drop(sender);
            });
        });
        let mut pending: BTreeMap<usize, Row> = BTreeMap::new();
        let mut want = start;
        let mut result = Ok(());
        'rows: for row in receiver.iter() {
            pending.insert(row.index, row);
            while let Some(row) = pending.remove(&want) {
                if let Err(e) = consume(row) {
                    result = Err(e);
                    break 'rows;
                }
                want += 1;
                let (count, changed) = written;
                *count.lock().unwrap_or_else(|p| p.into_inner()) = want - start;
                changed.notify_all();
            }
        }
        if result.is_err() {
            stop.store(true, Ordering::Relaxed);
            let (count, changed) = written;
            let _guard = count.lock().unwrap_or_else(|p| p.into_inner());
            changed.notify_all();
        }
        drop(receiver);
        if result.is_ok() && want != end {
            result = Err(anyhow::anyhow!(
                "internal error (a bug in scriber, please report it): the sweep wrote {} of its {} rows",
                want - start,
                end - start
            ));
        }
        result
    })
}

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

/// `scriber sweep`: checks the arguments and the grid, runs every cell (or the shard's),
/// writes the rows (and the heatmap) into a staging folder swapped in at the end, prints the
/// count of feasible runs and the best one.
pub fn run(args: &SweepArgs) -> Result<ExitCode> {
    if let Some(SweepAction::Merge(merge)) = &args.action {
        return super::shard::merge(merge);
    }
    let scenario_path = args
        .scenario
        .as_ref()
        .context("sweep: expected a scenario file")?;
    let set = args
        .set
        .iter()
        .map(|o| Override::parse(o))
        .collect::<scriber::error::Result<Vec<_>>>()?;
    let grid = Grid::from_args(&args.vary)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    // The file with the --set overrides must read as a scenario file: a missing file, a
    // syntax error or an unknown key is bad input, not a failed run. Its values may still be
    // refused (a gain too high for the file's step) when a varied key makes them right.
    if let Err(e @ (scriber::error::Error::Read(_) | scriber::error::Error::Toml(_))) =
        Scenario::load_with(scenario_path, &set)
    {
        return Err(e.into());
    }
    let path = scenario_path;
    let plan = Plan {
        text: scriber::io::read_text_file(path, "scenario", scriber::io::MAX_SCENARIO_BYTES)?,
        source_name: path.display().to_string(),
        base: path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        default_name: path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        set,
        grid,
    };
    check_keys(&plan)?;
    let grid = &plan.grid;
    let runs = match shard {
        Some(shard) => shard.runs(grid.runs),
        None => 0..grid.runs,
    };
    let jobs = match args.jobs {
        Some(n) => usize::from(n),
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    let outputs = OutputSet::begin_for(&args.out, args.quiet, &names::SWEEP_ALL)?;
    let dir = outputs.dir().to_path_buf();
    // A shard's heatmap would show a slice; the merge draws the whole one.
    let heatmap = match shard {
        Some(_) => None,
        None => heatmap_for(grid, !args.no_plots, args.color, args.quiet),
    };
    let mut collector = Collector::new(&dir, grid, heatmap)?;
    let progress = if args.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        // indicatif draws nothing when standard error is not a terminal.
        let bar = indicatif::ProgressBar::new(runs.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {pos}/{len} runs, {elapsed} elapsed, {eta} left",
        ) {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(format!("scriber sweep on {jobs} job(s)"));
        bar
    };
    let started = Instant::now();
    run_all(
        runs.clone(),
        jobs,
        |i| plan.run_one(i),
        |row| {
            collector.add(&row)?;
            progress.inc(1);
            Ok(())
        },
    )?;
    progress.finish_and_clear();
    let (feasible, failed, simulate_total) =
        (collector.feasible, collector.failed, collector.simulate_seconds);
    let (mut written, best) = collector.finish(&dir, &args.out)?;
    if let Some(shard) = shard {
        let manifest = Manifest::new(
            &plan.text,
            &plan.source_name,
            &args.set,
            &args.vary,
            shard,
            grid,
            args,
        );
        manifest.write(&dir.join(names::SHARD_JSON))?;
        written.push(names::SHARD_JSON.to_string());
    }
    let wall = started.elapsed().as_secs_f64();
    outputs.commit()?;
    if failed == runs.len() && !runs.is_empty() {
        eprintln!(
            "warning: none of the {} runs could be built or simulated: see the error column of {}",
            runs.len(),
            args.out.join(names::SWEEP_CSV).display()
        );
    }
    if args.quiet {
        return Ok(ExitCode::SUCCESS);
    }
    let of_shard = match shard {
        Some(shard) => format!(
            " (shard {shard} of the grid's {}: runs {} to {})",
            grid.runs,
            runs.start + 1,
            runs.end
        ),
        None => String::new(),
    };
    println!(
        "{} runs{of_shard} on {jobs} job(s) in {wall:.2} s ({simulate_total:.2} s simulating): {feasible} feasible, {} not feasible, {failed} could not be built or simulated",
        runs.len(),
        runs.len() - feasible - failed
    );
    print_best(best, grid, &scenario_path.display().to_string(), &args.set);
    println!("wrote {} ({})", args.out.display(), written.join(", "));
    Ok(ExitCode::SUCCESS)
}

/// Refuses a varied key the file cannot take (unknown, or of a type no value of the list has):
/// its first value with the `--set` overrides is read, and an error of the file's structure
/// (as opposed to a value out of range, or an arm that cannot reach) is bad input.
fn check_keys(plan: &Plan) -> Result<()> {
    for axis in &plan.grid.axes {
        let mut overrides = plan.set.clone();
        overrides.push(
            Override::parse(&format!("{}={}", axis.key, axis.values[0])).expect("checked with the grid"),
        );
        let read = Scenario::from_str_with(
            &plan.text,
            &plan.source_name,
            &plan.base,
            &plan.default_name,
            &overrides,
        );
        if let Err(e @ scriber::error::Error::Toml(_)) = read {
            return Err(anyhow::Error::new(e).context(format!(
                "--vary {}: the scenario cannot take this key or this kind of value",
                scriber::limits::echo(&axis.text)
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(index: usize) -> Row {
        Row {
            index,
            outcome: Err(String::new()),
            lines: Vec::new(),
            build_seconds: 0.0,
            simulate_seconds: 0.0,
        }
    }

    /// Rows come out in index order although the first finishes last, and while it runs the
    /// other worker starts no run more than the window ahead: the reorder buffer stays small
    /// whatever the number of runs. The runs are a shard's, not starting at 0.
    #[test]
    fn rows_come_in_order_and_workers_stay_within_the_window() {
        let runs = 4 * REORDER_WINDOW;
        let first = 1000;
        let first_done = AtomicBool::new(false);
        let furthest = AtomicUsize::new(0);
        let mut seen = Vec::new();
        run_all(
            first..first + runs,
            2,
            |i| {
                if i == first {
                    // Long enough for the other worker to run to the end of the grid, were it
                    // not held back.
                    std::thread::sleep(std::time::Duration::from_millis(300));
                    first_done.store(true, Ordering::SeqCst);
                } else if !first_done.load(Ordering::SeqCst) {
                    furthest.fetch_max(i - first, Ordering::SeqCst);
                }
                row(i)
            },
            |r| {
                seen.push(r.index);
                Ok(())
            },
        )
        .unwrap();
        assert_eq!(seen, (first..first + runs).collect::<Vec<_>>());
        let furthest = furthest.load(Ordering::SeqCst);
        assert!(
            furthest < REORDER_WINDOW,
            "a run {furthest} started while run 0 was running"
        );
    }

    /// An error while writing stops the runs and is returned.
    #[test]
    fn a_write_error_stops_the_sweep() {
        let started = AtomicUsize::new(0);
        let result = run_all(
            0..100_000,
            2,
            |i| {
                started.fetch_add(1, Ordering::SeqCst);
                row(i)
            },
            |r| {
                if r.index == 10 {
                    anyhow::bail!("disk full")
                } else {
                    Ok(())
                }
            },
        );
        assert_eq!(result.unwrap_err().to_string(), "disk full");
        assert!(started.load(Ordering::SeqCst) < 100_000);
    }
}
