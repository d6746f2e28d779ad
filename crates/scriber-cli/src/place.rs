//! `scriber place`: where to put the board. Searches placement keys (or any scenario keys)
//! within ranges for the placement with the most force headroom (or the smallest share of
//! any rating) with every limit met: a coarse grid over the ranges, run on all cores, then
//! Nelder-Mead (argmin) from the best cells, each evaluation the full simulation of the
//! scenario with the keys set as `--set` sets them.
//!
//! Writes `best.toml` (the scenario with the found values written in, runnable by `scriber
//! draw`) and `candidates.csv` (every placement tried, in the order tried) into `--out`,
//! replaced as a whole, and prints the five best.

use crate::cell::ScenarioText;
use crate::cli::{PlaceArgs, PlaceObjective};
use crate::output::names;
use crate::output::set::OutputSet;
use crate::output::write_atomic;
use anyhow::{bail, Context, Result};
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use scriber::task::scenario::{Override, Scenario};
use scriber::task::verdict::Verdict;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Mutex;

/// Cells of the coarse grid at most (grid points per key ^ keys).
const MAX_GRID_CELLS: usize = 100_000;
/// What an infeasible placement costs above any feasible one (objectives are minimised).
const INFEASIBLE: f64 = 1e6;
/// What a placement that cannot be built or run costs.
const FAILED: f64 = 1e12;

/// One key searched within `[low, high]`.
#[derive(Debug, Clone)]
struct Range {
    key: String,
    low: f64,
    high: f64,
}

/// One placement tried.
#[derive(Debug, Clone)]
struct Candidate {
    phase: &'static str,
    values: Vec<f64>,
    objective: f64,
    feasible: bool,
    headroom: Option<f64>,
    share: Option<f64>,
    first_violation: String,
    error: String,
}

/// The default keys and their ranges about the file's wall: 10 cm along the normal and
/// across, 15 deg of yaw and tilt.
fn default_ranges(scenario: &Scenario) -> Vec<Range> {
    let p = scenario.task.wall.point;
    let range = |key: &str, low: f64, high: f64| Range {
        key: key.into(),
        low,
        high,
    };
    vec![
        range("wall.distance", -0.1, 0.1),
        range("wall.point[1]", p.y - 0.1, p.y + 0.1),
        range("wall.point[2]", p.z - 0.1, p.z + 0.1),
        range("wall.yaw_deg", -15.0, 15.0),
        range("wall.tilt_deg", -15.0, 15.0),
    ]
}

fn parse_range(text: &str) -> Result<Range> {
    let expected = || format!("--search {text}: expected KEY=LOW:HIGH, such as wall.distance=-0.1:0.1");
    let (key, span) = text.split_once('=').with_context(expected)?;
    let (low, high) = span.split_once(':').with_context(expected)?;
    let number = |s: &str| -> Result<f64> {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .with_context(|| format!("--search {text}: `{s}` is not a finite number"))
    };
    let (low, high) = (number(low)?, number(high)?);
    if low >= high {
        bail!("--search {text}: LOW must be below HIGH");
    }
    // The key must read as an override key.
    Override::parse(&format!("{key}=0")).map_err(|e| anyhow::anyhow!("--search {text}: {e}"))?;
    Ok(Range {
        key: key.trim().to_string(),
        low,
        high,
    })
}

/// Everything an evaluation needs, shared by the workers.
struct Search<'a> {
    scenario: &'a ScenarioText,
    fixed: &'a [Override],
    ranges: &'a [Range],
    objective: PlaceObjective,
    tried: Mutex<Vec<Candidate>>,
}

impl Search<'_> {
    fn overrides(&self, values: &[f64]) -> Vec<Override> {
        search_overrides(self.fixed, self.ranges, values)
    }

    /// Runs the scenario at `values` (clamped into the ranges) and records the candidate.
    fn evaluate(&self, phase: &'static str, values: &[f64]) -> Candidate {
        let values: Vec<f64> = values
            .iter()
            .zip(self.ranges)
            .map(|(v, r)| v.clamp(r.low, r.high))
            .collect();
        let mut candidate = Candidate {
            phase,
            values: values.clone(),
            objective: FAILED,
            feasible: false,
            headroom: None,
            share: None,
            first_violation: String::new(),
            error: String::new(),
        };
        let run = self
            .scenario
            .run(&self.overrides(&values), |_, summary, _| Verdict::of(&summary));
        match run.outcome {
            Err(e) => candidate.error = e,
            Ok(verdict) => {
                candidate.feasible = verdict.feasible;
                candidate.share = verdict.limiting_joint.as_ref().map(|j| j.share);
                candidate.headroom = verdict.headroom.and_then(|h| h.force);
                candidate.first_violation = verdict
                    .first_violations
                    .first()
                    .map_or(String::new(), |v| v.kind.key().to_string());
                let share = candidate.share.unwrap_or(0.0);
                let score = match (self.objective, candidate.headroom) {
                    // Unbounded headroom: as good as it gets, ties broken by the share.
                    (PlaceObjective::Headroom, Some(f)) if f.is_infinite() => -1e9 + share,
                    (PlaceObjective::Headroom, Some(f)) => -f,
                    _ => share,
                };
                candidate.objective = if verdict.feasible {
                    score
                } else {
                    INFEASIBLE + share
                };
            }
        }
        self.tried
            .lock()
            .expect("no worker panics")
            .push(candidate.clone());
        candidate
    }
}

/// Nelder-Mead's view of a search: the objective at a point.
struct Local<'s, 'a>(&'s Search<'a>);

impl CostFunction for Local<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        Ok(self.0.evaluate("local", p).objective)
    }
}

/// Better first: the smaller objective, ties (a headroom that one joint sets wherever the
/// board is) broken by the smaller limiting share.
fn ranking(a: &Candidate, b: &Candidate) -> std::cmp::Ordering {
    let share = |c: &Candidate| c.share.unwrap_or(f64::INFINITY);
    a.objective
        .total_cmp(&b.objective)
        .then(share(a).total_cmp(&share(b)))
}

/// The grid points of `range`: `count` evenly spaced, ends included.
fn grid_points(range: &Range, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![0.5 * (range.low + range.high)];
    }
    (0..count)
        .map(|k| range.low + (range.high - range.low) * k as f64 / (count - 1) as f64)
        .collect()
}

pub fn run(args: &PlaceArgs) -> Result<ExitCode> {
    let file = ScenarioText::read(&args.scenario, Some("place"))?;
    let (text, base) = (&file.text, file.base.as_path());
    let fixed = args
        .set
        .iter()
        .map(|o| Override::parse(o))
        .collect::<scriber::error::Result<Vec<_>>>()?;
    let scenario = file.scenario(&fixed)?;
    let ranges = if args.search.is_empty() {
        default_ranges(&scenario)
    } else {
        args.search
            .iter()
            .map(|s| parse_range(s))
            .collect::<Result<Vec<_>>>()?
    };
    if args.grid == 0 {
        bail!("--grid: at least 1 point a key");
    }
    let cells = ranges
        .iter()
        .try_fold(1usize, |n, _| n.checked_mul(args.grid))
        .filter(|&n| n <= MAX_GRID_CELLS)
        .with_context(|| {
            format!(
                "--grid {} over {} keys is more than {MAX_GRID_CELLS} runs: lower --grid or search fewer keys",
                args.grid,
                ranges.len()
            )
        })?;
    let search = Search {
        scenario: &file,
        fixed: &fixed,
        ranges: &ranges,
        objective: args.objective,
        tried: Mutex::new(Vec::new()),
    };
    let outputs = OutputSet::begin_for(&args.out, args.quiet, &names::PLACE_ALL)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let axes: Vec<Vec<f64>> = ranges.iter().map(|r| grid_points(r, args.grid)).collect();
    let cell = |mut index: usize| -> Vec<f64> {
        // The last key varies fastest.
        let mut values = vec![0.0; axes.len()];
        for (k, axis) in axes.iter().enumerate().rev() {
            values[k] = axis[index % axis.len()];
            index /= axis.len();
        }
        values
    };
    let mut grid: Vec<Candidate> = pool.install(|| {
        (0..cells)
            .into_par_iter()
            .map(|i| search.evaluate("grid", &cell(i)))
            .collect()
    });
    grid.sort_by(ranking);
    // Nelder-Mead from the best cells, in parallel; each start's simplex spans half a grid
    // step along each key.
    let starts: Vec<Vec<f64>> = grid
        .iter()
        .filter(|c| c.error.is_empty())
        .take(args.starts)
        .map(|c| c.values.clone())
        .collect();
    pool.install(|| {
        starts.par_iter().for_each(|start| {
            let mut simplex = vec![start.clone()];
            for (k, range) in ranges.iter().enumerate() {
                let step = 0.5 * (range.high - range.low) / args.grid.max(2) as f64;
                let mut vertex = start.clone();
                vertex[k] = if vertex[k] + step <= range.high {
                    vertex[k] + step
                } else {
                    vertex[k] - step
                };
                simplex.push(vertex);
            }
            if let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-6) {
                let _ = Executor::new(Local(&search), solver)
                    .configure(|state| state.max_iters(args.iterations))
                    .run();
            }
        })
    });
    let tried = search.tried.into_inner().expect("no worker panics");
    let mut ranked: Vec<&Candidate> = tried.iter().collect();
    ranked.sort_by(|a, b| ranking(a, b));
    let out = outputs.dir().to_path_buf();
    write_candidates(&out.join(names::PLACE_CANDIDATES), &ranges, &tried)?;
    let best = ranked.first().copied().filter(|c| c.error.is_empty());
    if let Some(best) = best {
        let mut overrides = search_overrides(&fixed, &ranges, &best.values);
        overrides.extend(absolute_paths(text, base)?);
        let best_text = Scenario::overridden_text(text, &overrides)?;
        write_atomic(&out.join(names::PLACE_BEST), best_text.as_bytes())?;
    }
    outputs.commit()?;
    print_top(&ranges, &ranked, cells, tried.len(), args);
    Ok(match best {
        Some(b) if b.feasible => ExitCode::SUCCESS,
        _ => ExitCode::from(1),
    })
}

/// The scenario's file names made absolute (`robot` when it names a file, each shape's
/// `file`), so that `best.toml`, written elsewhere, reads the same files.
fn absolute_paths(text: &str, base: &Path) -> Result<Vec<Override>> {
    let table: toml::Table = toml::from_str(text).context("the scenario as TOML")?;
    let absolute = |key: String, name: &str| -> Result<Option<Override>> {
        let path = base.join(name);
        if Path::new(name).is_absolute() || !path.exists() {
            return Ok(None);
        }
        let full = std::fs::canonicalize(&path).unwrap_or(path);
        let quoted = toml::Value::String(full.display().to_string()).to_string();
        Ok(Some(Override::parse(&format!("{key}={quoted}"))?))
    };
    let mut out = Vec::new();
    if let Some(robot) = table.get("robot").and_then(toml::Value::as_str) {
        // A built-in name is not a file beside the scenario.
        out.extend(absolute("robot".into(), robot)?);
    }
    let shapes = table
        .get("drawing")
        .and_then(|d| d.get("shapes"))
        .and_then(toml::Value::as_array);
    for (i, shape) in shapes.into_iter().flatten().enumerate() {
        if let Some(file) = shape.get("file").and_then(toml::Value::as_str) {
            out.extend(absolute(format!("drawing.shapes[{i}].file"), file)?);
        }
    }
    Ok(out)
}

/// The fixed overrides, then each searched key at its value.
fn search_overrides(fixed: &[Override], ranges: &[Range], values: &[f64]) -> Vec<Override> {
    let mut all = fixed.to_vec();
    for (range, value) in ranges.iter().zip(values) {
        // `{:?}`: the shortest text that reads back as the same float.
        all.push(Override::parse(&format!("{}={value:?}", range.key)).expect("checked keys"));
    }
    all
}

fn write_candidates(path: &Path, ranges: &[Range], tried: &[Candidate]) -> Result<()> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["phase".to_string()];
    header.extend(ranges.iter().map(|r| r.key.clone()));
    header.extend(
        [
            "objective",
            "feasible",
            "force_headroom_n",
            "limiting_share",
            "first_violation",
            "error",
        ]
        .map(String::from),
    );
    writer.write_record(&header)?;
    let number = |x: Option<f64>| x.map_or(String::new(), |x| format!("{x:?}"));
    for c in tried {
        let mut row = vec![c.phase.to_string()];
        row.extend(c.values.iter().map(|v| format!("{v:?}")));
        row.extend([
            format!("{:?}", c.objective),
            c.feasible.to_string(),
            number(c.headroom),
            number(c.share),
            c.first_violation.clone(),
            c.error.clone(),
        ]);
        writer.write_record(&row)?;
    }
    let bytes = writer.into_inner().context("the candidates CSV")?;
    write_atomic(path, &bytes)
}

fn print_top(ranges: &[Range], ranked: &[&Candidate], cells: usize, tried: usize, args: &PlaceArgs) {
    if args.quiet {
        return;
    }
    let feasible = ranked.iter().filter(|c| c.feasible).count();
    println!(
        "scriber place: {tried} placements tried ({cells} on the grid), {feasible} feasible; objective: {}",
        match args.objective {
            PlaceObjective::Headroom => "largest force headroom",
            PlaceObjective::Share => "smallest share of a rating",
        }
    );
    // Placements that print alike are shown once (the local search comes back near a
    // point it tried).
    let mut shown: Vec<String> = Vec::new();
    let distinct = ranked.iter().filter_map(|c| {
        let set: Vec<String> = ranges
            .iter()
            .zip(&c.values)
            .map(|(r, v)| format!("{}={v:.4}", r.key))
            .collect();
        let set = set.join(" ");
        (!shown.contains(&set)).then(|| {
            shown.push(set.clone());
            (set, c)
        })
    });
    for (rank, (set, c)) in distinct.take(5).enumerate() {
        let what = if !c.error.is_empty() {
            format!("not run: {}", c.error)
        } else {
            format!(
                "{}, headroom {}, limiting share {}",
                if c.feasible {
                    "feasible".to_string()
                } else {
                    format!("NOT feasible ({})", c.first_violation)
                },
                c.headroom.map_or("-".into(), |f| if f.is_finite() {
                    format!("{f:.3} N")
                } else {
                    "unbounded".into()
                }),
                c.share.map_or("-".into(), |s| format!("{:.1}%", 100.0 * s)),
            )
        };
        println!("{:>2}. {set}: {what}", rank + 1);
    }
    println!("wrote {} (best.toml, candidates.csv)", args.out.display());
}
