//! `scriber draw --joints FILE.csv`: the joints to replay, read from a CSV and put at the
//! scenario's sample times.

use anyhow::{bail, Context, Result};
use scriber::task::simulate::Task;
use std::path::Path;

/// The joints of every sample of `task`'s schedule, sample after sample, from the CSV at
/// `path`, and a note saying how they were placed. Rows whose times are the schedule's
/// (to 1 ns) are taken as they are; otherwise each joint is interpolated linearly between
/// the rows around each sample's time, which must lie within the file's.
///
/// # Errors
/// The file cannot be read; no `time_s` column or not one `q<i>_rad`/`q<i>_m` column a
/// joint; a value that is not a finite number (naming the row and column); times that do
/// not increase; a file that does not span the scenario's duration.
pub fn read_joints(path: &Path, task: &Task) -> Result<(Vec<f64>, String)> {
    let shown = path.display();
    let n = task.model.dof();
    let text = std::fs::read_to_string(path).with_context(|| format!("--joints {shown}: cannot read it"))?;
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .with_context(|| format!("--joints {shown}: no CSV header"))?
        .iter()
        .map(str::to_string)
        .collect();
    let find = |names: &[String]| header.iter().position(|h| names.contains(h));
    let Some(time_column) = find(&["time_s".to_string()]) else {
        bail!(
            "--joints {shown}: no `time_s` column (columns: {})",
            header.join(", ")
        );
    };
    let mut q_columns = Vec::with_capacity(n);
    for j in 1..=n {
        match find(&[format!("q{j}_rad"), format!("q{j}_m")]) {
            Some(c) => q_columns.push(c),
            None => bail!(
                "--joints {shown}: no column `q{j}_rad` (or `q{j}_m`) for joint {j} of {}'s {n}",
                task.model.name()
            ),
        }
    }
    let mut times = Vec::new();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (r, record) in reader.records().enumerate() {
        let record = record.with_context(|| format!("--joints {shown}: row {}", r + 1))?;
        let value = |c: usize| -> Result<f64> {
            let text = record.get(c).unwrap_or("");
            match text.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => bail!(
                    "--joints {shown}: row {}, column `{}`: `{text}` is not a finite number",
                    r + 1,
                    header[c]
                ),
            }
        };
        let t = value(time_column)?;
        if let Some(&last) = times.last() {
            if t <= last {
                bail!(
                    "--joints {shown}: row {}: time {t} s does not increase (after {last} s)",
                    r + 1
                );
            }
        }
        times.push(t);
        rows.push(q_columns.iter().map(|&c| value(c)).collect::<Result<_>>()?);
    }
    let mut targets = vec![0.0];
    targets.extend(
        task.schedule
            .sample_points()
            .map(|(k, local)| task.schedule.segments[k].start_time + local),
    );
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9;
    if rows.len() == targets.len() && times.iter().zip(&targets).all(|(a, b)| same(*a, *b)) {
        let note = format!(
            "joints replayed from {shown}: {} rows at the scenario's sample times",
            rows.len()
        );
        return Ok((rows.concat(), note));
    }
    let (Some(&first), Some(&last)) = (times.first(), times.last()) else {
        bail!("--joints {shown}: no rows");
    };
    let end = *targets.last().expect("a sample");
    if first > 1e-9 || last < end - 1e-9 {
        bail!(
            "--joints {shown}: its times run from {first} s to {last} s; the scenario's run from 0 s to {end} s (give rows that span it)"
        );
    }
    let mut joints = Vec::with_capacity(targets.len() * n);
    let mut i = 0;
    for &t in &targets {
        while i + 2 < times.len() && times[i + 1] < t {
            i += 1;
        }
        let (t0, t1) = (times[i], times[(i + 1).min(times.len() - 1)]);
        let w = if t1 > t0 {
            ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (&rows[i], &rows[(i + 1).min(rows.len() - 1)]);
        joints.extend((0..n).map(|j| a[j] + w * (b[j] - a[j])));
    }
    let note = format!(
        "joints replayed from {shown}: {} rows interpolated linearly at the scenario's {} sample times",
        rows.len(),
        targets.len()
    );
    Ok((joints, note))
}
