//! The sweep's runs on a local pool of worker threads, and the writer that puts their rows in
//! grid order.
//!
//! Workers take run indices in order from one counter, so the runs finish roughly in order;
//! the writer keeps the rows that finished early in a small reorder buffer and writes each row
//! as soon as every earlier one is written. A worker does not start a run more than
//! [`REORDER_WINDOW`] runs ahead of the writer, so the buffer, and the memory, stay the same
//! whatever the size of the grid (one slow run holds the others back instead).

use super::collect::{heatmap_for, print_best, Collector};
use super::rows::{Metrics, Row};
use super::shard::{Manifest, Shard};
use super::Grid;
use crate::cell::ScenarioText;
use crate::cli::{SweepAction, SweepArgs};
use crate::output::names;
use crate::output::run::DrawRun;
use crate::output::set::OutputSet;
use anyhow::{Context, Result};
use scriber::task::scenario::{Override, Scenario};
use std::collections::BTreeMap;
use std::ops::Range;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Condvar, Mutex};
use std::time::Instant;

/// How far ahead of the writer a worker may start a run: the most rows waiting in the
/// reorder buffer.
pub const REORDER_WINDOW: usize = 256;

/// What every run shares: the scenario's text, read once, the `--set` overrides and the grid.
struct Plan {
    scenario: ScenarioText,
    set: Vec<Override>,
    grid: Grid,
}

impl Plan {
    /// The overrides of run `index`: the `--set` ones, then the cell's.
    fn overrides(&self, index: usize) -> Vec<Override> {
        let mut overrides = self.set.clone();
        overrides.extend(self.grid.overrides(index));
        overrides
    }

    /// Builds and simulates run `index`; a failure, or a panic, is the row's error.
    fn run_one(&self, index: usize) -> Row {
        let run = self
            .scenario
            .run(&self.overrides(index), |scenario, summary, seconds| {
                let run = DrawRun::new(scenario, summary, seconds);
                (metrics(&run), run.verdict_lines())
            });
        let (outcome, lines) = match run.outcome {
            Ok((metrics, lines)) => (Ok(metrics), lines),
            Err(e) => (Err(e), Vec::new()),
        };
        Row {
            index,
            outcome,
            lines,
            build_seconds: run.build_seconds,
            simulate_seconds: run.simulate_seconds,
        }
    }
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
    let plan = Plan {
        scenario: ScenarioText::read(scenario_path, None)?,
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
            &plan.scenario.text,
            &plan.scenario.source_name,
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
        let read = plan.scenario.scenario(&overrides);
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
