//! The typed record of one `scriber draw` run: every output (the terminal's tables,
//! `summary.json`, the report page, the figures) is a view of it, and the verdict in it is
//! computed once.

use scriber::task::scenario::Scenario;
use scriber::task::summary::Summary;
use scriber::task::verdict::{verdict_lines, Verdict, VerdictDetail};

/// A finished run of a scenario.
pub struct DrawRun<'a> {
    /// The scenario run.
    pub scenario: &'a Scenario,
    /// What the run added up.
    pub summary: Summary,
    /// What a person acts on.
    pub verdict: Verdict,
    /// The verdict's headline, `FEASIBLE: ...` or `NOT FEASIBLE: ...`.
    pub headline: String,
    /// The verdict's items, in the terminal's order.
    pub details: Vec<VerdictDetail>,
    /// Wall-clock time of the simulation and the trajectory, s.
    pub compute_seconds: f64,
}

impl<'a> DrawRun<'a> {
    /// The record of `scenario`'s run that gave `summary` in `compute_seconds`.
    pub fn new(scenario: &'a Scenario, summary: Summary, compute_seconds: f64) -> Self {
        let verdict = Verdict::of(&summary);
        let headline = verdict.headline(&summary);
        let details = verdict.details(&summary);
        DrawRun {
            scenario,
            summary,
            verdict,
            headline,
            details,
            compute_seconds,
        }
    }

    /// The verdict as the terminal prints it: `verdict: ` and the headline, then each detail
    /// indented (what [`Verdict::lines`] gives).
    pub fn verdict_lines(&self) -> Vec<String> {
        verdict_lines(&self.headline, &self.details)
    }
}
