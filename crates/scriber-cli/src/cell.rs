//! One run of a scenario file with overrides, as `scriber sweep` and `scriber place` make
//! many: the file's text read once, each run's scenario read from it with its overrides
//! exactly as `scriber draw --set ...` reads the file, then simulated in full with nothing
//! kept but the summary. A failure to build or simulate, or a panic, is the run's outcome,
//! not the end of the sweep.

use anyhow::Result;
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::simulate;
use scriber::task::summary::Summary;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A scenario file's text, read once, and what reading it needs.
pub struct ScenarioText {
    pub text: String,
    /// The path as given, which errors name.
    pub source_name: String,
    /// The folder relative paths in it start from.
    pub base: PathBuf,
    /// The scenario's name when the file gives none.
    pub default_name: String,
}

/// What one run gave, and how long it took.
pub struct CellRun<T> {
    /// What the caller made of the scenario and its summary, or why it could not be built or
    /// simulated (one line).
    pub outcome: std::result::Result<T, String>,
    /// Time to read and build the scenario, s.
    pub build_seconds: f64,
    /// Time to simulate it, s.
    pub simulate_seconds: f64,
}

impl ScenarioText {
    /// Reads the scenario file at `path` (bounded as `draw` reads it); `default_name` names
    /// a scenario without `name` (default: the file's stem).
    pub fn read(path: &Path, default_name: Option<&str>) -> Result<ScenarioText> {
        Ok(ScenarioText {
            text: scriber::io::read_text_file(path, "scenario", scriber::io::MAX_SCENARIO_BYTES)?,
            source_name: path.display().to_string(),
            base: path.parent().unwrap_or(Path::new(".")).to_path_buf(),
            default_name: match default_name {
                Some(name) => name.to_string(),
                None => path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
            },
        })
    }

    /// The scenario with `overrides`, read as [`Scenario::load_with`] reads the file.
    pub fn scenario(&self, overrides: &[Override]) -> scriber::error::Result<Scenario> {
        Scenario::from_str_with(
            &self.text,
            &self.source_name,
            &self.base,
            &self.default_name,
            overrides,
        )
    }

    /// Builds and simulates the scenario with `overrides`, and hands the scenario, its
    /// summary and the simulate time to `judge` (a panic there is the run's error too).
    pub fn run<T>(
        &self,
        overrides: &[Override],
        judge: impl FnOnce(&Scenario, Summary, f64) -> T,
    ) -> CellRun<T> {
        let started = Instant::now();
        let mut build_seconds = 0.0;
        let mut simulate_seconds = 0.0;
        let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let scenario = self.scenario(overrides);
            build_seconds = started.elapsed().as_secs_f64();
            let scenario = scenario.map_err(|e| error_text(&e))?;
            let simulating = Instant::now();
            let summary = simulate(&scenario.task, |_| ControlFlow::Continue(()));
            simulate_seconds = simulating.elapsed().as_secs_f64();
            let summary = summary.map_err(|e| error_text(&e))?;
            Ok(judge(&scenario, summary, simulate_seconds))
        }));
        let outcome = caught.unwrap_or_else(|panic| {
            let what = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("a panic");
            Err(format!(
                "internal error (a bug in scriber, please report it): {what}"
            ))
        });
        CellRun {
            outcome,
            build_seconds,
            simulate_seconds,
        }
    }
}

/// An error and its causes on one line.
pub fn error_text(e: &scriber::error::Error) -> String {
    let text = e.to_string();
    text.lines().map(str::trim).collect::<Vec<_>>().join(" ")
}
