//! A sweep split over machines: `--shard I/N` runs the I-th of N equal slices of the grid,
//! and `scriber sweep merge` joins the shards' folders into exactly the files the unsharded
//! sweep writes.
//!
//! Shard `I` of `N` runs the grid's runs `(I - 1) * R / N` up to, not including,
//! `I * R / N` (integer division; `R` runs in all): the slices are contiguous, in grid order,
//! differ in size by at most one run, and together cover the grid once. A shard's folder holds
//! its rows (`sweep.csv`, `sweep.jsonl`) and a [`Manifest`] (`shard.json`) of what it ran.
//! The merge checks that the manifests describe one sweep (same scenario text, `--set`,
//! `--vary` and scriber version) and that every shard is there once, reads the rows back to
//! the bit and writes them through the sweep's own writer, heatmap included.

use super::collect::{heatmap_for, print_best, Collector};
use super::rows::{json_value, Row, COLUMNS};
use super::Grid;
use crate::cli::{HeatmapColor, MergeArgs, SweepArgs};
use crate::output::names;
use crate::output::set::OutputSet;
use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::io::BufRead;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// One slice of a grid: the `index`-th (from 1) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// `I/N` with `1 <= I <= N <= MAX_SWEEP_RUNS`.
    pub fn parse(text: &str) -> Result<Shard> {
        let shown = scriber::limits::echo(text);
        let expected = "expected I/N, the I-th of N slices with 1 <= I <= N, such as 2/8";
        let Some((i, n)) = text.split_once('/') else {
            bail!("--shard {shown}: {expected}");
        };
        let (Ok(index), Ok(count)) = (i.trim().parse::<u64>(), n.trim().parse::<u64>()) else {
            bail!("--shard {shown}: {expected}");
        };
        if count == 0 || count > scriber::limits::MAX_SWEEP_RUNS {
            bail!(
                "--shard {shown}: N must be from 1 to {}",
                scriber::limits::MAX_SWEEP_RUNS
            );
        }
        if index == 0 {
            bail!("--shard {shown}: shards count from 1 (the first of {count} is 1/{count})");
        }
        if index > count {
            bail!("--shard {shown}: I must be at most N ({count})");
        }
        Ok(Shard { index, count })
    }

    /// The run indices of this slice of a grid of `runs` runs.
    pub fn runs(&self, runs: usize) -> Range<usize> {
        let bound = |i: u64| (u128::from(i) * runs as u128 / u128::from(self.count)) as usize;
        bound(self.index - 1)..bound(self.index)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// What a shard ran, written as `shard.json` beside its rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Which scriber wrote it (shards of different versions may not give the same numbers).
    pub scriber_version: String,
    /// `I` of `--shard I/N`.
    pub shard: u64,
    /// `N` of `--shard I/N`.
    pub shards: u64,
    /// Runs in the whole grid.
    pub grid_runs: usize,
    /// The grid index (from 0) of this shard's first row.
    pub first_run: usize,
    /// Rows in this shard.
    pub rows: usize,
    /// The scenario file as given on the command line.
    pub scenario: String,
    /// The scenario file's text, which every shard must share.
    pub scenario_text: String,
    /// The `--set` arguments.
    pub set: Vec<String>,
    /// The `--vary` arguments.
    pub vary: Vec<String>,
    /// Whether the merged sweep draws a heatmap (no `--no-plots`), and its colour.
    pub heatmap: bool,
    pub color: HeatmapColor,
}

impl Manifest {
    /// The manifest of `shard` of a sweep of `grid`.
    pub fn new(
        text: &str,
        scenario: &str,
        set: &[String],
        vary: &[String],
        shard: Shard,
        grid: &Grid,
        args: &SweepArgs,
    ) -> Manifest {
        let runs = shard.runs(grid.runs);
        Manifest {
            scriber_version: env!("CARGO_PKG_VERSION").to_string(),
            shard: shard.index,
            shards: shard.count,
            grid_runs: grid.runs,
            first_run: runs.start,
            rows: runs.len(),
            scenario: scenario.to_string(),
            scenario_text: text.to_string(),
            set: set.to_vec(),
            vary: vary.to_vec(),
            heatmap: !args.no_plots,
            color: args.color,
        }
    }

    pub fn write(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self)? + "\n";
        std::fs::write(path, text)
            .with_context(|| format!("cannot write {}", crate::output::set::shown(path).display()))
    }

    /// The manifest in shard folder `dir`.
    fn read(dir: &Path) -> Result<Manifest> {
        let path = dir.join(names::SHARD_JSON);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
                "{}: no {} in it: not the folder of a `scriber sweep --shard I/N`",
                dir.display(),
                names::SHARD_JSON
            ),
            Err(e) => bail!("cannot read {}: {e}", path.display()),
        };
        serde_json::from_str(&text).with_context(|| {
            format!(
                "{}: not a shard manifest of this scriber ({})",
                path.display(),
                env!("CARGO_PKG_VERSION")
            )
        })
    }

    /// The first field in which two shards' manifests describe different sweeps.
    fn differs_from(&self, other: &Manifest) -> Option<&'static str> {
        [
            ("scriber_version", self.scriber_version == other.scriber_version),
            ("shards (N of --shard I/N)", self.shards == other.shards),
            (
                "scenario_text (the scenario file's text)",
                self.scenario_text == other.scenario_text,
            ),
            ("set (the --set arguments)", self.set == other.set),
            ("vary (the --vary arguments)", self.vary == other.vary),
            ("heatmap (--no-plots)", self.heatmap == other.heatmap),
            ("color (--color)", self.color == other.color),
        ]
        .into_iter()
        .find(|(_, same)| !same)
        .map(|(name, _)| name)
    }
}

/// `scriber sweep merge DIR...`: the shards' rows, in grid order, through the sweep's writer.
pub fn merge(args: &MergeArgs) -> Result<ExitCode> {
    let mut shards: Vec<(Manifest, PathBuf)> = Vec::with_capacity(args.shards.len());
    for dir in &args.shards {
        let manifest = Manifest::read(dir)?;
        if let Some((first, first_dir)) = shards.first() {
            if let Some(field) = first.differs_from(&manifest) {
                bail!(
                    "{} and {} are shards of different sweeps: their {} differ",
                    first_dir.display(),
                    dir.display(),
                    field
                );
            }
        }
        if let Some((_, seen)) = shards.iter().find(|(m, _)| m.shard == manifest.shard) {
            bail!(
                "{} and {} are both shard {}/{}",
                seen.display(),
                dir.display(),
                manifest.shard,
                manifest.shards
            );
        }
        shards.push((manifest, dir.clone()));
    }
    shards.sort_by_key(|(m, _)| m.shard);
    let first = shards[0].0.clone();
    let missing: Vec<String> = (1..=first.shards)
        .filter(|i| !shards.iter().any(|(m, _)| m.shard == *i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(20).cloned().collect();
        bail!(
            "sweep merge: {} of the {} shards missing: {}{}",
            missing.len(),
            first.shards,
            shown.join(", "),
            if missing.len() > shown.len() { ", ..." } else { "" }
        );
    }
    let grid = Grid::from_args(&first.vary)
        .with_context(|| format!("{}: its --vary", shards[0].1.join(names::SHARD_JSON).display()))?;
    for (m, dir) in &shards {
        let expected = Shard {
            index: m.shard,
            count: m.shards,
        }
        .runs(grid.runs);
        if m.grid_runs != grid.runs || m.first_run != expected.start || m.rows != expected.len() {
            bail!(
                "{}: shard {}/{} of {} runs should hold runs {} to {} of {}, but says it holds {} from run {} of {}",
                dir.join(names::SHARD_JSON).display(),
                m.shard,
                m.shards,
                grid.runs,
                expected.start + 1,
                expected.end,
                grid.runs,
                m.rows,
                m.first_run + 1,
                m.grid_runs
            );
        }
    }

    let outputs = OutputSet::begin_for(&args.out, args.quiet, &names::SWEEP_ALL)?;
    let dir = outputs.dir().to_path_buf();
    let heatmap = heatmap_for(&grid, first.heatmap, first.color, args.quiet);
    let mut collector = Collector::new(&dir, &grid, heatmap)?;
    for (m, shard_dir) in &shards {
        read_rows(shard_dir, m, &grid, &mut |row| collector.add(&row))?;
    }
    let (feasible, failed, runs) = (collector.feasible, collector.failed, collector.rows);
    let (written, best) = collector.finish(&dir, &args.out)?;
    outputs.commit()?;
    if args.quiet {
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "merged {} shards: {runs} runs, {feasible} feasible, {} not feasible, {failed} could not be built or simulated",
        shards.len(),
        runs - feasible - failed
    );
    print_best(best, &grid, &first.scenario, &first.set);
    println!("wrote {} ({})", args.out.display(), written.join(", "));
    Ok(ExitCode::SUCCESS)
}

/// Hands the rows of the shard in `dir` to `take` in order, each checked against the grid
/// (its varied keys' values are its cell's) and read back to the bit.
fn read_rows(
    dir: &Path,
    manifest: &Manifest,
    grid: &Grid,
    take: &mut dyn FnMut(Row) -> Result<()>,
) -> Result<()> {
    let csv_path = dir.join(names::SWEEP_CSV);
    let jsonl_path = dir.join(names::SWEEP_JSONL);
    let mut csv =
        csv::Reader::from_path(&csv_path).with_context(|| format!("cannot read {}", csv_path.display()))?;
    let jsonl =
        std::fs::File::open(&jsonl_path).with_context(|| format!("cannot read {}", jsonl_path.display()))?;
    let header: Vec<String> = csv
        .headers()
        .with_context(|| format!("cannot read the header of {}", csv_path.display()))?
        .iter()
        .map(str::to_string)
        .collect();
    let expected: Vec<String> = grid
        .axes
        .iter()
        .map(|a| a.key.clone())
        .chain(COLUMNS.iter().map(|c| c.to_string()))
        .collect();
    if header != expected {
        bail!(
            "{}: its header is not the sweep's: expected {}",
            csv_path.display(),
            expected.join(",")
        );
    }
    let mut lines = std::io::BufReader::new(jsonl).lines();
    let mut records = csv.records();
    for k in 0..manifest.rows {
        let index = manifest.first_run + k;
        let at = |path: &Path| format!("{}, row {} (run {})", path.display(), k + 1, index + 1);
        let record = match records.next() {
            Some(r) => r.with_context(|| format!("cannot read {}", at(&csv_path)))?,
            None => bail!(
                "{}: {k} rows, but its shard.json says {}: the shard did not finish, or the file was cut",
                csv_path.display(),
                manifest.rows
            ),
        };
        let line = match lines.next() {
            Some(l) => l.with_context(|| format!("cannot read {}", at(&jsonl_path)))?,
            None => bail!(
                "{}: {k} lines, but its shard.json says {}: the shard did not finish, or the file was cut",
                jsonl_path.display(),
                manifest.rows
            ),
        };
        let json: serde_json::Map<String, serde_json::Value> =
            serde_json::from_str(&line).with_context(|| format!("{}: not a JSON object", at(&jsonl_path)))?;
        let cell = grid.cell(index);
        for (column, (axis, &i)) in grid.axes.iter().zip(&cell).enumerate() {
            let value = &axis.values[i];
            if record.get(column) != Some(value.as_str()) || json.get(&axis.key) != Some(&json_value(value)) {
                bail!(
                    "{}: {} is not {} there: the rows are not this grid's",
                    at(&csv_path),
                    axis.key,
                    value
                );
            }
        }
        let verdict_lines = match json.get("verdict_lines") {
            Some(serde_json::Value::Array(items)) => items
                .iter()
                .map(|v| v.as_str().map(str::to_string))
                .collect::<Option<Vec<String>>>(),
            _ => None,
        }
        .with_context(|| format!("{}: no verdict_lines list of texts", at(&jsonl_path)))?;
        let row = Row::from_record(index, &record, grid.axes.len(), verdict_lines)
            .map_err(|problem| anyhow::anyhow!("{}: {problem}", at(&csv_path)))?;
        take(row)?;
    }
    if records.next().is_some() || lines.next().is_some() {
        bail!(
            "{}: more rows than the {} its shard.json says",
            dir.display(),
            manifest.rows
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slices cover the grid once, in order, and differ in size by at most one run, for
    /// grids smaller, equal to and larger than the number of shards.
    #[test]
    fn the_slices_cover_the_grid_once_in_order() {
        for runs in [0usize, 1, 2, 7, 10, 100, 101] {
            for count in [1u64, 2, 3, 7, 10, 64] {
                let slices: Vec<Range<usize>> = (1..=count)
                    .map(|index| Shard { index, count }.runs(runs))
                    .collect();
                let joined: Vec<usize> = slices.iter().flat_map(|r| r.clone()).collect();
                assert_eq!(
                    joined,
                    (0..runs).collect::<Vec<_>>(),
                    "{runs} runs, {count} shards"
                );
                let sizes: Vec<usize> = slices.iter().map(|r| r.len()).collect();
                let (lo, hi) = (sizes.iter().min().unwrap(), sizes.iter().max().unwrap());
                assert!(hi - lo <= 1, "{runs} runs, {count} shards: {sizes:?}");
            }
        }
    }

    #[test]
    fn shards_parse_from_one() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { index: 2, count: 3 });
        assert_eq!(Shard::parse("1/1").unwrap(), Shard { index: 1, count: 1 });
        for (bad, says) in [
            ("0/3", "shards count from 1"),
            ("4/3", "at most N"),
            ("1/0", "N must be from 1"),
            ("2", "expected I/N"),
            ("a/3", "expected I/N"),
            ("-1/3", "expected I/N"),
        ] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(
                e.contains(says) && e.starts_with(&format!("--shard {bad}")),
                "{bad}: {e}"
            );
        }
    }
}
