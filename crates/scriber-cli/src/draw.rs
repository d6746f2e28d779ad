//! `scriber draw`: run a drawing scenario, write the trajectory, the summary and the plots.
//!
//! The files are written into a staging folder beside `--out` and swapped in together at the
//! end (see [`crate::output::set`]): a failed, interrupted or killed run leaves the previous
//! outputs as they were.

use crate::cli::DrawArgs;
use crate::output::figures::FigureRecorder;
use crate::output::{self, write_atomic, write_atomic_with};
use anyhow::{Context, Result};
use scriber::task::redundancy::worst_joint_limit_margin;
use scriber::task::scenario::Scenario;
use scriber::task::simulate::{simulate, Dynamics, Sample};
use scriber::task::summary::Summary;
use scriber::task::verdict::Verdict;
use std::io::Write;
use std::ops::ControlFlow;
use std::process::ExitCode;
use std::time::Instant;

fn print_summary(scenario: &Scenario, summary: &Summary) {
    let task = &scenario.task;
    println!(
        "scriber draw: {} on {} | {} samples over {:.1} s | solver {} | {} torques | {:.1} N into the wall",
        scenario.name,
        summary.robot,
        summary.samples,
        summary.duration,
        task.integrator.name(),
        if task.dynamics == Dynamics::Full {
            "full-dynamics"
        } else {
            "quasi-static"
        },
        task.contact.force
    );
    for note in &scenario.notes {
        println!("note: {note}");
    }
    println!();
    for line in Verdict::of(summary).lines(summary) {
        println!("{line}");
    }
    println!();
    println!(
        "{:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8} {:>10} {:>6}",
        "joint", "max", "min", "mean", "rms", "peak |t|", "rated", "margin", "use"
    );
    let (mean, rms, peak) = (summary.torque.mean(), summary.torque.rms(), summary.torque.peak());
    let (margin, usage) = (summary.torque_margin(), summary.torque_utilisation());
    for (i, joint) in task.model.joints().iter().enumerate() {
        let unit = joint.kind.effort_unit();
        println!(
            "{:>5} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>10.4} {:>8} {:>10} {:>6}  {unit}",
            i + 1,
            summary.torque.max[i],
            summary.torque.min[i],
            mean[i],
            rms[i],
            peak[i],
            summary.rated[i].map_or("-".into(), |r| format!("{r:.1}")),
            margin[i].map_or("-".into(), |m| format!("{m:.3}")),
            usage[i].map_or("-".into(), |u| format!("{:.1}%", u * 100.0)),
        );
    }
    println!();
    let closure = if summary.closed_path {
        format!("shape closure {:.4} mm", summary.closure_error * 1e3)
    } else {
        "open drawing".to_string()
    };
    println!(
        "tracking: max error {:.4} mm (t = {:.2} s), {closure}, end error {:.4} mm, orientation drift {:.4} deg",
        summary.max_tracking_error * 1e3,
        summary.max_tracking_error_time,
        summary.end_error * 1e3,
        summary.max_orientation_error.to_degrees()
    );
    if let Some((joint, margin)) = worst_joint_limit_margin(&task.model, summary) {
        let unit = task.model.joints()[joint - 1].kind.position_unit();
        println!(
            "joint limits: worst margin {margin:.4} {unit} (joint {joint}; negative: a limit was crossed)"
        );
    }
    if summary.strokes > 1 || summary.pen_up_travel > 0.0 {
        println!(
            "strokes: {} drawn, pen-up travel {:.1} mm ({:.1} mm in file order)",
            summary.strokes,
            summary.pen_up_travel * 1e3,
            summary.file_order_travel * 1e3
        );
    }
    for w in &summary.all_warnings() {
        eprintln!("warning: {w}");
    }
}

pub fn run(args: &DrawArgs) -> Result<ExitCode> {
    let scenario = match &args.scenario {
        Some(path) => Scenario::load(path)?,
        None => Scenario::report(),
    };
    let task = &scenario.task;
    let outputs = output::set::OutputSet::begin(&args.out, args.quiet)?;
    let out = outputs.dir().to_path_buf();
    let started = Instant::now();
    let samples = task.schedule.sample_count();
    let mut plots = FigureRecorder::new(samples, task.model.dof());
    let mut report = (!args.no_report).then(|| crate::output::report::ReportRecorder::new(&scenario));
    // A progress bar on a terminal for long runs; indicatif hides it when stderr is not one.
    let progress = if args.quiet || args.json || samples < 200_000 {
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
    let csv_path = out.join("trajectory.csv");
    let every = args.csv_every.max(1) as usize;
    let kept = |index: usize| index % every == 0 || index + 1 == samples;
    let mut observe = |sample: &Sample| {
        if sample.index % 4096 == 0 {
            progress.set_position(sample.index as u64);
        }
        let w = task.wall.to_wall(&sample.tcp);
        plots.add(sample, [w[0] * 1e3, w[1] * 1e3]);
        if let Some(report) = &mut report {
            report.add(sample);
        }
    };
    let summary = if args.no_csv {
        simulate(task, |sample| {
            observe(sample);
            ControlFlow::Continue(())
        })?
    } else {
        let header = output::csv::header(&task.model);
        let rows = samples.div_ceil(every) + usize::from((samples - 1) % every != 0);
        let estimate = rows as f64 * header.len() as f64 * output::csv::CSV_BYTES_PER_FIELD;
        if estimate > args.csv_warn_gb * 1e9 {
            eprintln!(
                "warning: trajectory.csv will be about {:.1} GB ({rows} rows of {} columns): \
                 keep fewer rows with --csv-every N (every Nth sample, the summary still uses all) or skip it with --no-csv",
                estimate / 1e9,
                header.len()
            );
        }
        let mut summary = None;
        write_atomic_with(&csv_path, |file| {
            let mut writer = csv::Writer::from_writer(file);
            writer.write_record(header)?;
            let mut row = csv::ByteRecord::new();
            let mut number = ryu::Buffer::new();
            let mut failure = None;
            let result = simulate(task, |sample| {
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
        summary.expect("the simulation ran")
    };
    progress.finish_and_clear();
    plots.finish();
    let seconds = started.elapsed().as_secs_f64();

    let value = output::json::SummaryJson::new(&scenario, &summary, seconds);
    let mut text = serde_json::to_string_pretty(&value)?;
    text.push('\n');
    write_atomic(&out.join("summary.json"), text.as_bytes())?;

    if !args.no_plots {
        // The figures name their temporary files; say which folder they were for.
        plots
            .write(&scenario, &out)
            .with_context(|| format!("cannot write the plots into {}", args.out.display()))?;
    }
    if let Some(report) = report {
        let page = report.finish(&scenario, &summary);
        crate::output::report::write_report(&out.join("report.html"), &page)?;
    }
    // An old trajectory.csv would pass for this run's: it goes with the previous set.
    let old_csv = args.out.join("trajectory.csv");
    let replaced_csv = args.no_csv && old_csv.exists();
    outputs.commit()?;
    if replaced_csv && !args.quiet {
        eprintln!("note: --no-csv: removed the old {}", old_csv.display());
    }
    if args.json {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{text}")?;
        for w in &summary.all_warnings() {
            eprintln!("warning: {w}");
        }
    } else if !args.quiet {
        print_summary(&scenario, &summary);
        println!(
            "wrote {} ({}summary.json{}{})",
            args.out.display(),
            if args.no_csv { "" } else { "trajectory.csv, " },
            if args.no_plots {
                ""
            } else {
                ", shape.svg/png, torques.svg/png"
            },
            if args.no_report { "" } else { ", report.html" }
        );
    } else {
        for w in &summary.all_warnings() {
            eprintln!("warning: {w}");
        }
    }
    if args.strict && !summary.violations.is_empty() {
        eprintln!(
            "error: --strict: {} limit(s) broken (see the warnings)",
            summary.violations.len()
        );
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}
