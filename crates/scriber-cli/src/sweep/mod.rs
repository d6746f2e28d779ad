//! `scriber sweep`: one scenario run over a grid of key values.
//!
//! Each `--vary KEY=START:STOP:COUNT` (or `KEY=v1,v2,...`) is an [`Axis`]; the [`Grid`] is
//! every combination, the first axis varying slowest. Run `i` is the scenario file read with
//! the `--set` overrides and then cell `i`'s, exactly as `scriber draw SCENARIO --set ...`
//! reads it, and simulated in full with nothing kept but its summary ([`run`]). The rows
//! ([`rows`]) go to `sweep.csv` and `sweep.jsonl` in grid order whatever the number of jobs, and a heatmap
//! of the first two axes is drawn ([`heatmap`]).
//!
//! The grid is checked before the first run: every `--vary` must parse, no key may be varied
//! twice, and the number of runs is bounded ([`MAX_SWEEP_RUNS`], [`MAX_SWEEP_VALUES`] a key).

mod collect;
mod heatmap;
mod rows;
mod run;
mod shard;

use anyhow::{bail, Result};
use scriber::limits::{MAX_SWEEP_RUNS, MAX_SWEEP_VALUES};
use scriber::task::scenario::Override;

pub use run::run;

/// One varied key and the values it takes, as `--set` values (TOML text).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The key's dotted path, as `--set` writes it.
    pub key: String,
    /// Its values, in order.
    pub values: Vec<String>,
    /// The `--vary` as given (for messages).
    pub text: String,
}

/// Every combination of the axes' values: run `i`'s cell is `i` written in the mixed radix of
/// the axes' lengths, the last axis the fastest digit.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The varied keys, in the order of their `--vary`.
    pub axes: Vec<Axis>,
    /// How many runs: the product of the axes' lengths.
    pub runs: usize,
}

impl Grid {
    /// The grid of `--vary` arguments, checked: each parses, no key twice, at most
    /// [`MAX_SWEEP_RUNS`] runs.
    pub fn from_args(vary: &[String]) -> Result<Grid> {
        let mut axes: Vec<Axis> = Vec::with_capacity(vary.len());
        for text in vary {
            let axis = parse_vary(text)?;
            if axes.iter().any(|a| a.key == axis.key) {
                bail!(
                    "--vary {}: `{}` is varied twice; give all its values in one --vary",
                    scriber::limits::echo(text),
                    axis.key
                );
            }
            axes.push(axis);
        }
        if axes.is_empty() {
            bail!("--vary: expected at least one KEY=START:STOP:COUNT or KEY=v1,v2,...");
        }
        let mut runs: u64 = 1;
        for axis in &axes {
            runs = runs.saturating_mul(axis.values.len() as u64);
        }
        if runs > MAX_SWEEP_RUNS {
            let counts: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
            bail!(
                "--vary: {} runs ({}), more than the limit of {MAX_SWEEP_RUNS} runs a sweep; vary fewer values",
                runs,
                counts.join(" x ")
            );
        }
        Ok(Grid {
            axes,
            runs: runs as usize,
        })
    }

    /// Each axis's value index in run `index`.
    pub fn cell(&self, index: usize) -> Vec<usize> {
        let mut rest = index;
        let mut cell = vec![0; self.axes.len()];
        for (k, axis) in self.axes.iter().enumerate().rev() {
            let n = axis.values.len();
            cell[k] = rest % n;
            rest /= n;
        }
        cell
    }

    /// Run `index`'s overrides, one an axis (`KEY=VALUE`), in axis order.
    pub fn overrides(&self, index: usize) -> Vec<Override> {
        self.cell(index)
            .iter()
            .zip(&self.axes)
            .map(|(&i, axis)| {
                Override::parse(&format!("{}={}", axis.key, axis.values[i]))
                    .expect("the key was checked when the grid was made")
            })
            .collect()
    }

    /// Run `index`'s `KEY=VALUE` texts, as `--set` takes them.
    pub fn settings(&self, index: usize) -> Vec<String> {
        self.cell(index)
            .iter()
            .zip(&self.axes)
            .map(|(&i, axis)| format!("{}={}", axis.key, axis.values[i]))
            .collect()
    }
}

const FORMS: &str = "expected KEY=START:STOP:COUNT or KEY=v1,v2,..., such as \
     wall.point[0]=0.4:0.6:5 or robot=ur5e,ur10e";

/// One `--vary`: `KEY=START:STOP:COUNT` (COUNT values evenly spaced from START to STOP, both
/// included) or `KEY=v1,v2,...` (commas inside brackets or quotes belong to the value, so
/// `wall.point=[0.5,0,0.4],[0.6,0,0.4]` gives two points).
pub fn parse_vary(text: &str) -> Result<Axis> {
    let shown = scriber::limits::echo(text);
    let Some((key, spec)) = text.split_once('=') else {
        bail!("--vary {shown}: {FORMS}");
    };
    let key = key.trim();
    let spec = spec.trim();
    // The key as --set reads it: a dotted path with 0-based indices.
    let key = match Override::parse(&format!("{key}=0")) {
        Ok(o) => o.key,
        Err(scriber::error::Error::InvalidScenario { problem, .. }) => bail!("--vary {shown}: {problem}"),
        Err(e) => bail!("--vary {shown}: {e}"),
    };
    if spec.is_empty() {
        bail!("--vary {shown}: no values; {FORMS}");
    }
    let items = split_top_level(spec, ',');
    let values = if items.len() == 1 && split_top_level(spec, ':').len() > 1 {
        range_values(spec).map_err(|problem| anyhow::anyhow!("--vary {shown}: {problem}"))?
    } else {
        if items.iter().any(|v| v.trim().is_empty()) {
            bail!("--vary {shown}: an empty value in the list; {FORMS}");
        }
        if items.len() as u64 > MAX_SWEEP_VALUES {
            bail!(
                "--vary {shown}: {} values, more than the limit of {MAX_SWEEP_VALUES} values a key",
                items.len()
            );
        }
        items.iter().map(|v| v.trim().to_string()).collect()
    };
    Ok(Axis {
        key,
        values,
        text: text.to_string(),
    })
}

/// `START:STOP:COUNT` as value texts: the ends exact, the values between
/// `START + (STOP - START) * i / (COUNT - 1)` rounded to the fewest decimals within 10^-9 of
/// the span (`-0.1`, not the `-0.09999999999999998` of floating point), each written in its
/// shortest exact form (a whole number as an integer, which `--set` reads as a float where the
/// file has one). The text is the value the run is given.
fn range_values(spec: &str) -> std::result::Result<Vec<String>, String> {
    let parts: Vec<&str> = spec.split(':').map(str::trim).collect();
    let [start, stop, count] = parts[..] else {
        return Err(format!("{FORMS} (a range has three parts, got {})", parts.len()));
    };
    let number = |name: &str, text: &str| match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!(
            "{name} must be a finite number, got `{}`; {FORMS}",
            scriber::limits::echo(text)
        )),
    };
    let (start, stop) = (number("START", start)?, number("STOP", stop)?);
    let count: u64 = match count.parse::<u64>() {
        Ok(0) => return Err("COUNT must be at least 1".into()),
        Ok(n) if n > MAX_SWEEP_VALUES => {
            return Err(format!(
                "COUNT is {n}, more than the limit of {MAX_SWEEP_VALUES} values a key"
            ))
        }
        Ok(n) => n,
        Err(_) if count.starts_with('-') && count[1..].parse::<u64>().is_ok() => {
            return Err("COUNT must be at least 1".into())
        }
        Err(_) => {
            return Err(format!(
                "COUNT must be a whole number from 1 to {MAX_SWEEP_VALUES}, got `{}`",
                scriber::limits::echo(count)
            ))
        }
    };
    if count == 1 && start != stop {
        return Err(format!(
            "COUNT 1 gives one value, but START {} and STOP {} differ; give the value alone (KEY=v)",
            fmt_value(start),
            fmt_value(stop)
        ));
    }
    let last = (count - 1) as f64;
    Ok((0..count)
        .map(|i| {
            let v = if i == 0 {
                start
            } else if i + 1 == count {
                stop
            } else {
                nearest_short(start + (stop - start) * (i as f64 / last), (stop - start).abs())
            };
            fmt_value(v)
        })
        .collect())
}

/// `v` with the fewest decimals that stay within `span * 1e-9` of it.
fn nearest_short(v: f64, span: f64) -> f64 {
    for decimals in 0..=17 {
        if let Ok(short) = format!("{v:.decimals$}").parse::<f64>() {
            if (short - v).abs() <= span * 1e-9 {
                return short;
            }
        }
    }
    v
}

/// A number as TOML text in its shortest exact form (`0.45`, `8`, `1e-7`, `2.5e20`): a form
/// `--set` reads back to the same `f64`.
pub fn fmt_value(v: f64) -> String {
    // `show` writes huge and tiny magnitudes with an exponent, which TOML reads as a float
    // (a 20-digit integer would not fit TOML's 64-bit integers).
    let v = if v == 0.0 { 0.0 } else { v };
    scriber::limits::show(v)
}

/// `text` split at `separator` where it is outside brackets, braces and quotes.
fn split_top_level(text: &str, separator: char) -> Vec<&str> {
    let mut parts = Vec::new();
    let (mut depth, mut quote, mut start) = (0i32, None::<char>, 0);
    for (i, c) in text.char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '[' | '{') => depth += 1,
            (None, ']' | '}') => depth -= 1,
            (None, c) if c == separator && depth == 0 => {
                parts.push(&text[start..i]);
                start = i + c.len_utf8();
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(text: &str) -> Vec<String> {
        parse_vary(text).unwrap().values
    }

    #[test]
    fn ranges_include_both_ends_and_lists_keep_brackets_whole() {
        assert_eq!(values("wall.point[0]=0.4:0.6:3"), ["0.4", "0.5", "0.6"]);
        assert_eq!(values("a=10:20:3"), ["10", "15", "20"]);
        assert_eq!(values("a=1:1:1"), ["1"]);
        assert_eq!(values("a=-1:1:3"), ["-1", "0", "1"]);
        // Decimal steps stay decimal: -0.1, not -0.09999999999999998.
        assert_eq!(values("a=-0.4:0.2:5"), ["-0.4", "-0.25", "-0.1", "0.05", "0.2"]);
        assert_eq!(values("a=0:1:4"), ["0", "0.333333333", "0.666666667", "1"]);
        assert_eq!(values("robot=ur5e, ur10e"), ["ur5e", "ur10e"]);
        assert_eq!(
            values("wall.point=[0.5,0,0.4],[0.6, 0, 0.4]"),
            ["[0.5,0,0.4]", "[0.6, 0, 0.4]"]
        );
        assert_eq!(values("name=\"a,b\",c"), ["\"a,b\"", "c"]);
        assert_eq!(parse_vary(" wall.point[1] = 1,2").unwrap().key, "wall.point[1]");
    }

    #[test]
    fn bad_forms_name_the_flag_and_what_was_expected() {
        for (text, needle) in [
            ("wall.point[0]=0.5:0.4:0", "COUNT must be at least 1"),
            ("wall.point[0]=0.5:0.4:-2", "COUNT must be at least 1"),
            (
                "wall.point[0]=0.5:0.4",
                "expected KEY=START:STOP:COUNT or KEY=v1,v2,...",
            ),
            ("wall.point[0]", "expected KEY=START:STOP:COUNT or KEY=v1,v2,..."),
            ("wall.point[0]=", "no values"),
            ("wall.point[0]=1,,2", "an empty value"),
            ("wall.point[0]=a:1:3", "START must be a finite number"),
            ("wall.point[0]=0:inf:3", "STOP must be a finite number"),
            ("wall.point[0]=0:1:2.5", "COUNT must be a whole number"),
            ("wall.point[0]=0:1:10001", "more than the limit of 10000"),
            ("wall.point[0]=0:1:1", "COUNT 1 gives one value"),
            ("wall..point=1,2", "is not a key path"),
        ] {
            let err = parse_vary(text).unwrap_err().to_string();
            assert!(err.starts_with(&format!("--vary {text}: ")), "{text}: {err}");
            assert!(err.contains(needle), "{text}: {err}");
        }
    }

    #[test]
    fn grids_count_their_runs_and_refuse_too_many() {
        let grid = Grid::from_args(&["a=1,2,3".into(), "b=0:1:2".into()]).unwrap();
        assert_eq!(grid.runs, 6);
        // The first axis varies slowest.
        let cells: Vec<Vec<usize>> = (0..6).map(|i| grid.cell(i)).collect();
        assert_eq!(cells, [[0, 0], [0, 1], [1, 0], [1, 1], [2, 0], [2, 1]]);
        assert_eq!(grid.settings(3), ["a=2", "b=1"]);
        let err = Grid::from_args(&["a=0:1:1000".into(), "b=0:1:1000".into(), "c=0:1:2".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("2000000 runs (1000 x 1000 x 2)"), "{err}");
        assert!(err.contains(&MAX_SWEEP_RUNS.to_string()), "{err}");
        let err = Grid::from_args(&["a=1,2".into(), "a=3".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("varied twice"), "{err}");
    }
}
