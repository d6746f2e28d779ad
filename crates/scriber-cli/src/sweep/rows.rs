//! A sweep's rows: what a run gives ([`Metrics`], [`Row`]) and how rows are written to
//! `sweep.csv` and `sweep.jsonl` ([`Writer`]), numbers in their shortest round-trip form.

use super::Grid;
use crate::output::names;
use anyhow::{Context, Result};
use scriber::task::summary::ViolationKind;
use std::io::Write;
use std::path::Path;

/// The numbers of a run that was built and simulated (what `summary.json` says of it).
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    pub feasible: bool,
    /// The first violation's kind (`verdict.first_violations`' first key).
    pub first_violation: Option<&'static str>,
    pub limiting_joint: Option<usize>,
    pub limiting_share: Option<f64>,
    /// Infinite when no force would bring a joint to its rating.
    pub force_headroom_n: Option<f64>,
    pub headroom_joint: Option<usize>,
    pub min_link_wall_clearance_m: Option<f64>,
    pub max_tracking_error_m: f64,
    pub min_manipulability: f64,
    pub limiting_speed_share: Option<f64>,
    pub duration_s: f64,
}

/// One run's row.
#[derive(Debug, Clone)]
pub struct Row {
    /// Its place in the grid.
    pub index: usize,
    /// Its numbers, or why it could not be built or simulated.
    pub outcome: std::result::Result<Metrics, String>,
    /// The verdict's lines, as `summary.json`'s `verdict.lines`.
    pub lines: Vec<String>,
    pub build_seconds: f64,
    pub simulate_seconds: f64,
}

/// The rows' columns after the varied keys'.
pub const COLUMNS: [&str; 14] = [
    "feasible",
    "first_violation",
    "limiting_joint",
    "limiting_share",
    "force_headroom_n",
    "headroom_joint",
    "min_link_wall_clearance_m",
    "max_tracking_error_m",
    "min_manipulability",
    "limiting_speed_share",
    "duration_s",
    "error",
    "build_seconds",
    "simulate_seconds",
];

/// A float in its shortest round-trip form (`inf` for an unbounded headroom); none is empty.
fn number(v: Option<f64>) -> String {
    v.map(|v| format!("{v}")).unwrap_or_default()
}

fn whole(v: Option<usize>) -> String {
    v.map(|v| v.to_string()).unwrap_or_default()
}

/// A JSON number, or null for none or a non-finite number.
fn json_number(v: Option<f64>) -> serde_json::Value {
    v.and_then(serde_json::Number::from_f64)
        .map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// A `--vary` value as JSON: the number it reads as, or its text.
pub(super) fn json_value(text: &str) -> serde_json::Value {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => json_number(Some(v)),
        _ => serde_json::Value::String(text.to_string()),
    }
}

impl Row {
    /// Row `index` as `sweep.csv` wrote it (`record`, the varied keys' values first, `keys` of
    /// them) with its verdict lines from `sweep.jsonl`: every number read back to the bit, so
    /// writing the row again gives the same bytes. `Err` names the column that does not read.
    pub fn from_record(
        index: usize,
        record: &csv::StringRecord,
        keys: usize,
        lines: Vec<String>,
    ) -> std::result::Result<Row, String> {
        if record.len() != keys + COLUMNS.len() {
            return Err(format!(
                "{} columns, expected {}",
                record.len(),
                keys + COLUMNS.len()
            ));
        }
        let field = |name: &str| {
            let k = COLUMNS.iter().position(|c| *c == name).expect("a column");
            &record[keys + k]
        };
        let float = |name: &str| -> std::result::Result<Option<f64>, String> {
            match field(name) {
                "" => Ok(None),
                text => text
                    .parse::<f64>()
                    .map(Some)
                    .map_err(|_| format!("{name} `{}` is not a number", scriber::limits::echo(text))),
            }
        };
        let required = |name: &str| float(name)?.ok_or_else(|| format!("{name} is empty"));
        let whole = |name: &str| -> std::result::Result<Option<usize>, String> {
            match field(name) {
                "" => Ok(None),
                text => text
                    .parse::<usize>()
                    .map(Some)
                    .map_err(|_| format!("{name} `{}` is not a whole number", scriber::limits::echo(text))),
            }
        };
        let outcome = match field("feasible") {
            "" => Err(field("error").to_string()),
            feasible => {
                let feasible = match feasible {
                    "true" => true,
                    "false" => false,
                    other => {
                        return Err(format!(
                            "feasible `{}` is not true or false",
                            scriber::limits::echo(other)
                        ))
                    }
                };
                let first_violation = match field("first_violation") {
                    "" => None,
                    key => Some(
                        ViolationKind::ALL
                            .into_iter()
                            .find(|k| k.key() == key)
                            .ok_or_else(|| {
                                format!(
                                    "first_violation `{}` is no kind of violation",
                                    scriber::limits::echo(key)
                                )
                            })?
                            .key(),
                    ),
                };
                Ok(Metrics {
                    feasible,
                    first_violation,
                    limiting_joint: whole("limiting_joint")?,
                    limiting_share: float("limiting_share")?,
                    force_headroom_n: float("force_headroom_n")?,
                    headroom_joint: whole("headroom_joint")?,
                    min_link_wall_clearance_m: float("min_link_wall_clearance_m")?,
                    max_tracking_error_m: required("max_tracking_error_m")?,
                    min_manipulability: required("min_manipulability")?,
                    limiting_speed_share: float("limiting_speed_share")?,
                    duration_s: required("duration_s")?,
                })
            }
        };
        Ok(Row {
            index,
            outcome,
            lines,
            build_seconds: required("build_seconds")?,
            simulate_seconds: required("simulate_seconds")?,
        })
    }
}

/// `sweep.csv` and `sweep.jsonl`, written a row at a time.
pub struct Writer<'a> {
    grid: &'a Grid,
    csv: csv::Writer<std::io::BufWriter<std::fs::File>>,
    jsonl: std::io::BufWriter<std::fs::File>,
}

impl<'a> Writer<'a> {
    /// Creates both files in `dir`, the CSV with its header.
    pub fn create(dir: &Path, grid: &'a Grid) -> Result<Self> {
        let open = |name: &str| {
            std::fs::File::create(dir.join(name))
                .map(std::io::BufWriter::new)
                .with_context(|| {
                    format!(
                        "cannot create {}",
                        crate::output::set::shown(&dir.join(name)).display()
                    )
                })
        };
        let mut csv = csv::Writer::from_writer(open(names::SWEEP_CSV)?);
        let header: Vec<&str> = grid.axes.iter().map(|a| a.key.as_str()).chain(COLUMNS).collect();
        csv.write_record(&header)?;
        Ok(Writer {
            grid,
            csv,
            jsonl: open(names::SWEEP_JSONL)?,
        })
    }

    /// Writes `row` to both files.
    pub fn write(&mut self, row: &Row) -> Result<()> {
        let cell = self.grid.cell(row.index);
        let values: Vec<&str> = cell
            .iter()
            .zip(&self.grid.axes)
            .map(|(&i, a)| a.values[i].as_str())
            .collect();
        let mut record: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        let mut json = serde_json::Map::new();
        for (axis, v) in self.grid.axes.iter().zip(&values) {
            json.insert(axis.key.clone(), json_value(v));
        }
        let (m, error) = match &row.outcome {
            Ok(m) => (Some(m), None),
            Err(e) => (None, Some(e.as_str())),
        };
        let f = |get: fn(&Metrics) -> Option<f64>| m.and_then(get);
        let u = |get: fn(&Metrics) -> Option<usize>| m.and_then(get);
        let feasible = m.map(|m| m.feasible);
        let first = m.and_then(|m| m.first_violation);
        let floats: [(&str, Option<f64>); 7] = [
            ("limiting_share", f(|m| m.limiting_share)),
            ("force_headroom_n", f(|m| m.force_headroom_n)),
            ("min_link_wall_clearance_m", f(|m| m.min_link_wall_clearance_m)),
            ("max_tracking_error_m", f(|m| Some(m.max_tracking_error_m))),
            ("min_manipulability", f(|m| Some(m.min_manipulability))),
            ("limiting_speed_share", f(|m| m.limiting_speed_share)),
            ("duration_s", f(|m| Some(m.duration_s))),
        ];
        let float = |name: &str| floats.iter().find(|(n, _)| *n == name).and_then(|(_, v)| *v);
        record.extend([
            feasible.map(|b| b.to_string()).unwrap_or_default(),
            first.unwrap_or_default().to_string(),
            whole(u(|m| m.limiting_joint)),
            number(float("limiting_share")),
            number(float("force_headroom_n")),
            whole(u(|m| m.headroom_joint)),
            number(float("min_link_wall_clearance_m")),
            number(float("max_tracking_error_m")),
            number(float("min_manipulability")),
            number(float("limiting_speed_share")),
            number(float("duration_s")),
            error.unwrap_or_default().to_string(),
            number(Some(row.build_seconds)),
            number(Some(row.simulate_seconds)),
        ]);
        self.csv.write_record(&record)?;

        use serde_json::Value;
        json.insert("feasible".into(), feasible.map_or(Value::Null, Value::Bool));
        json.insert(
            "first_violation".into(),
            first.map_or(Value::Null, |k| Value::String(k.into())),
        );
        json.insert("limiting_joint".into(), u(|m| m.limiting_joint).into());
        json.insert("limiting_share".into(), json_number(float("limiting_share")));
        let headroom = float("force_headroom_n");
        json.insert("force_headroom_n".into(), json_number(headroom));
        json.insert(
            "force_headroom_status".into(),
            match (m, headroom) {
                (None, _) => Value::Null,
                (Some(_), None) => "none".into(),
                (Some(_), Some(h)) if h.is_infinite() => "unbounded".into(),
                (Some(_), Some(_)) => "bounded".into(),
            },
        );
        json.insert("headroom_joint".into(), u(|m| m.headroom_joint).into());
        for name in [
            "min_link_wall_clearance_m",
            "max_tracking_error_m",
            "min_manipulability",
            "limiting_speed_share",
            "duration_s",
        ] {
            json.insert(name.into(), json_number(float(name)));
        }
        json.insert("error".into(), error.map_or(Value::Null, |e| e.into()));
        json.insert("build_seconds".into(), json_number(Some(row.build_seconds)));
        json.insert("simulate_seconds".into(), json_number(Some(row.simulate_seconds)));
        json.insert("verdict_lines".into(), row.lines.clone().into());
        serde_json::to_writer(&mut self.jsonl, &Value::Object(json))?;
        self.jsonl.write_all(b"\n")?;
        Ok(())
    }

    /// Flushes both files.
    pub fn finish(mut self) -> Result<()> {
        self.csv.flush()?;
        let file = self.csv.into_inner().map_err(|e| e.into_error())?;
        file.into_inner().map_err(|e| e.into_error())?.sync_all()?;
        self.jsonl.flush()?;
        Ok(())
    }
}
