//! `scriber draw`: run a drawing scenario, write the trajectory, the summary and the plots.
//!
//! The arguments are checked once into a [`DrawConfig`]; the run streams its samples to the
//! CSV and to the one [`RunRecorder`]; the finished run is one typed record
//! ([`DrawRun`], verdict computed once) of which every output is a view.
//!
//! The files are written into a staging folder beside `--out` and swapped in together at the
//! end (see [`crate::output::set`]): a failed, interrupted or killed run leaves the previous
//! outputs as they were.

use crate::cli::DrawArgs;
use crate::output::recorder::RunRecorder;
use crate::output::run::DrawRun;
use crate::output::{self, names, terminal, write_atomic, write_atomic_with};
use anyhow::{Context, Result};
use scriber::task::scenario::{Override, Scenario};
use scriber::task::simulate::{replay, simulate, Sample};
use scriber::task::summary::Summary;
use std::io::Write;
use std::ops::ControlFlow;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// What the terminal shows of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Terminal {
    /// The tables and the warnings.
    Tables,
    /// `summary.json` on standard output, the warnings on standard error.
    Json,
    /// Only the warnings.
    Quiet,
}

/// `scriber draw`'s arguments, checked once: what to run, where to write it and what.
struct DrawConfig {
    scenario: Scenario,
    out: PathBuf,
    /// Every how many samples a CSV row is kept; `None`: no CSV.
    csv_every: Option<usize>,
    /// Warn when the CSV would exceed this many bytes.
    csv_warn_bytes: f64,
    plots: bool,
    report: bool,
    terminal: Terminal,
    /// Exit with 1 when a limit is broken.
    strict: bool,
    /// Hide the progress bar.
    quiet: bool,
    /// `--joints`: the joints of every sample to replay, sample after sample.
    joints: Option<Vec<f64>>,
}

impl DrawConfig {
    fn from_args(args: &DrawArgs) -> Result<DrawConfig> {
        let overrides = args
            .set
            .iter()
            .map(|o| Override::parse(o))
            .collect::<scriber::error::Result<Vec<_>>>()?;
        let mut scenario =
            match &args.scenario {
                Some(path) => Scenario::load_with(path, &overrides)?,
                None if overrides.is_empty() => Scenario::report(),
                None => return Err(scriber::error::Error::InvalidScenario {
                    field: overrides[0].describe(),
                    problem:
                        "--set edits a scenario file: give one (the built-in default is examples/report.toml)"
                            .into(),
                }
                .into()),
            };
        if !overrides.is_empty() {
            let set: Vec<String> = overrides
                .iter()
                .map(|o| format!("{}={}", o.key, o.value))
                .collect();
            scenario
                .notes
                .push(format!("set from the command line: {}", set.join(", ")));
        }
        let joints = match &args.joints {
            Some(path) => {
                let (joints, note) = crate::replay::read_joints(path, &scenario.task)?;
                scenario.notes.push(note);
                Some(joints)
            }
            None => None,
        };
        let terminal = if args.json {
            Terminal::Json
        } else if args.quiet {
            Terminal::Quiet
        } else {
            Terminal::Tables
        };
        Ok(DrawConfig {
            scenario,
            out: args.out.clone(),
            // clap refuses 0 (`--csv-every` is at least 1).
            csv_every: (!args.no_csv).then_some(args.csv_every as usize),
            csv_warn_bytes: args.csv_warn_gb * 1e9,
            plots: !args.no_plots,
            report: !args.no_report,
            terminal,
            strict: args.strict,
            quiet: args.quiet,
            joints,
        })
    }

    /// The run: the scenario simulated, or the `--joints` replayed.
    fn simulate(&self, sink: impl FnMut(&Sample) -> ControlFlow<()>) -> scriber::error::Result<Summary> {
        match &self.joints {
            Some(joints) => replay(&self.scenario.task, joints, sink),
            None => simulate(&self.scenario.task, sink),
        }
    }

    /// The files this run writes, as the closing line lists them.
    fn written(&self) -> String {
        let mut files = Vec::new();
        if self.csv_every.is_some() {
            files.push(names::TRAJECTORY.to_string());
        }
        files.push(names::SUMMARY.to_string());
        if self.plots {
            // `shape.svg/png`: each figure in both formats.
            files.extend([names::SHAPE_SVG, names::TORQUES_SVG].map(|svg| format!("{svg}/png")));
            if self.scenario.fastest.is_some() {
                files.push(format!("{}/png", names::SPEED_SVG));
            }
        }
        if self.report {
            files.push(names::REPORT.to_string());
        }
        files.join(", ")
    }
}

pub fn run(args: &DrawArgs) -> Result<ExitCode> {
    let config = DrawConfig::from_args(args)?;
    let scenario = &config.scenario;
    let task = &scenario.task;
    let outputs = output::set::OutputSet::begin(&config.out, config.quiet)?;
    let out = outputs.dir().to_path_buf();
    let started = Instant::now();
    let samples = task.schedule.sample_count();
    let mut recorder = RunRecorder::new(scenario, config.report);
    // A progress bar on a terminal for long runs; indicatif hides it when stderr is not one.
    let progress = if config.terminal != Terminal::Tables || samples < 200_000 {
        indicatif::ProgressBar::hidden()
    } else {
        let bar = indicatif::ProgressBar::new(samples as u64);
        if let Ok(style) =
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} samples, {eta} left")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_message(format!("scriber draw {}", scenario.name));
        bar
    };
    let mut observe = |sample: &Sample| {
        if sample.index % 4096 == 0 {
            progress.set_position(sample.index as u64);
        }
        recorder.add(sample);
    };
    let summary = match config.csv_every {
        None => config.simulate(|sample| {
            observe(sample);
            ControlFlow::Continue(())
        })?,
        Some(every) => simulate_to_csv(&config, &out.join(names::TRAJECTORY), every, &mut observe)?,
    };
    progress.finish_and_clear();
    let mut recording = recorder.finish();
    let run = DrawRun::new(scenario, summary, started.elapsed().as_secs_f64());

    let mut text = serde_json::to_string_pretty(&output::json::SummaryJson::new(&run))?;
    text.push('\n');
    write_atomic(&out.join(names::SUMMARY), text.as_bytes())?;
    if config.plots {
        // The figures name their temporary files; say which folder they were for.
        recording
            .write_figures(scenario, &out)
            .with_context(|| format!("cannot write the plots into {}", config.out.display()))?;
    }
    if let Some(page) = recording.report_data(&run) {
        output::report::write_report(&out.join(names::REPORT), &page)?;
    }
    // An old trajectory.csv would pass for this run's: it goes with the previous set.
    let old_csv = config.out.join(names::TRAJECTORY);
    let replaced_csv = config.csv_every.is_none() && old_csv.exists();
    outputs.commit()?;
    if replaced_csv && !config.quiet {
        eprintln!("note: --no-csv: removed the old {}", old_csv.display());
    }
    match config.terminal {
        Terminal::Json => {
            writeln!(std::io::stdout().lock(), "{text}")?;
            terminal::print_warnings(&run);
        }
        Terminal::Tables => {
            terminal::print_summary(&run);
            println!("wrote {} ({})", config.out.display(), config.written());
        }
        Terminal::Quiet => terminal::print_warnings(&run),
    }
    let broken = run.summary.violations.len();
    if config.strict && broken > 0 {
        eprintln!("error: --strict: {broken} limit(s) broken (see the warnings)");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs the simulation, writing every `every`-th sample (and the last) to the CSV at `path`
/// and handing every sample to `observe`.
fn simulate_to_csv(
    config: &DrawConfig,
    path: &std::path::Path,
    every: usize,
    observe: &mut impl FnMut(&Sample),
) -> Result<Summary> {
    let task = &config.scenario.task;
    let samples = task.schedule.sample_count();
    let kept = |index: usize| index % every == 0 || index + 1 == samples;
    let header = output::csv::header(&task.model);
    let rows = samples.div_ceil(every) + usize::from((samples - 1) % every != 0);
    let estimate = rows as f64 * header.len() as f64 * output::csv::CSV_BYTES_PER_FIELD;
    if estimate > config.csv_warn_bytes {
        eprintln!(
            "warning: {} will be about {:.1} GB ({rows} rows of {} columns): \
             keep fewer rows with --csv-every N (every Nth sample, the summary still uses all) or skip it with --no-csv",
            names::TRAJECTORY,
            estimate / 1e9,
            header.len()
        );
    }
    let mut summary = None;
    write_atomic_with(path, |file| {
        let mut writer = csv::Writer::from_writer(file);
        writer.write_record(header)?;
        let mut row = csv::ByteRecord::new();
        let mut number = ryu::Buffer::new();
        let mut failure = None;
        let result = config.simulate(|sample| {
            if kept(sample.index) {
                output::csv::row(sample, &mut row, &mut number);
                if let Err(e) = writer.write_byte_record(&row) {
                    failure = Some(e);
                    return ControlFlow::Break(());
                }
            }
            observe(sample);
            ControlFlow::Continue(())
        })?;
        if let Some(e) = failure {
            return Err(e.into());
        }
        writer.flush()?;
        summary = Some(result);
        Ok(())
    })?;
    Ok(summary.expect("the simulation ran"))
}
