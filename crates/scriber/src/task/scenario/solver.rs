//! The `[contact]` and `[solver]` sections: pressing force and friction, the integrator
//! and its gains, the damped solve, and the null-space term of redundant arms.

use super::check::*;
use super::file::*;
use crate::error::Result;
use crate::limits;
use crate::model::Model;
use crate::task::ik::DampedSolve;
use crate::task::redundancy::NullSpace;
use crate::task::simulate::{Contact, Integrator};
use crate::task::timing::Schedule;

pub(super) fn contact(file: &ContactFile) -> Result<Contact> {
    Ok(Contact {
        force: in_range(
            "contact.force",
            file.force.unwrap_or(5.0),
            0.0,
            limits::MAX_FORCE_N,
            " N",
        )?,
        friction: in_range(
            "contact.friction",
            file.friction.unwrap_or(0.0),
            0.0,
            limits::MAX_FRICTION,
            "",
        )?,
    })
}

/// The `[solver]` section: the damped solve, the integrator (its gains checked against the
/// smallest step of `schedule`) and the tracking tolerance.
pub(super) fn solver(s: &SolverFile, schedule: &Schedule) -> Result<(DampedSolve, Integrator, f64)> {
    let defaults = DampedSolve::default();
    let cutoff = s.cutoff.unwrap_or(defaults.cutoff);
    if !(cutoff > 0.0 && cutoff < 1.0) {
        return Err(invalid(
            "solver.cutoff",
            format!(
                "must be a relative rank cutoff above 0 and below 1, got {}",
                limits::show(cutoff)
            ),
        ));
    }
    let solve = DampedSolve {
        cutoff,
        singular_threshold: in_range(
            "solver.singular_threshold",
            s.singular_threshold.unwrap_or(defaults.singular_threshold),
            0.0,
            limits::MAX_SINGULAR_VALUE,
            "",
        )?,
        damping: in_range(
            "solver.damping",
            s.damping.unwrap_or(defaults.damping),
            0.0,
            limits::MAX_SINGULAR_VALUE,
            "",
        )?,
    };
    let methods = Integrator::METHODS.map(|m| (m, m.name()));
    let default = Integrator::METHODS[1];
    let integrator = match choice("solver.method", s.method.as_deref(), default, &methods)? {
        Integrator::ClosedLoop { .. } => {
            let gain = |field: &str, value: Option<f64>| {
                in_range(field, value.unwrap_or(5.0), 0.0, limits::MAX_GAIN_PER_S, " 1/s")
            };
            let position_gain = gain("solver.position_gain", s.position_gain)?;
            let orientation_gain = gain("solver.orientation_gain", s.orientation_gain)?;
            let smallest_dt = schedule
                .segments
                .iter()
                .map(|seg| seg.dt())
                .fold(f64::INFINITY, f64::min);
            let gain = position_gain.max(orientation_gain);
            if gain * smallest_dt >= 1.0 {
                return Err(invalid(
                    "solver.position_gain",
                    format!(
                        "gain x step = {:.3} must stay below 1 for the discrete feedback to converge \
                         without overshoot (step {smallest_dt} s): lower the gains or sample faster",
                        gain * smallest_dt
                    ),
                ));
            }
            Integrator::ClosedLoop {
                position_gain,
                orientation_gain,
            }
        }
        method => method,
    };
    if (s.position_gain.is_some() || s.orientation_gain.is_some())
        && !matches!(integrator, Integrator::ClosedLoop { .. })
    {
        return Err(invalid(
            "solver",
            "position_gain and orientation_gain apply to method = \"closed-loop\" only",
        ));
    }
    let tracking_tolerance = in_range(
        "solver.tracking_tolerance",
        s.tracking_tolerance.unwrap_or(1e-3),
        limits::MIN_TRACKING_TOLERANCE_M,
        limits::MAX_TRACKING_TOLERANCE_M,
        " m",
    )?;
    Ok((solve, integrator, tracking_tolerance))
}

/// The `[solver]` null-space keys: `None` when `null_space = false`; the gain checked
/// against the smallest step of `schedule` for arms of more than six joints.
pub(super) fn null_space(s: &SolverFile, model: &Model, schedule: &Schedule) -> Result<Option<NullSpace>> {
    let defaults = NullSpace::default();
    let weight = |field: &str, value: Option<f64>, default: f64| {
        in_range(field, value.unwrap_or(default), 0.0, limits::MAX_WEIGHT, "")
    };
    let settings = NullSpace {
        gain: in_range(
            "solver.null_space_gain",
            s.null_space_gain.unwrap_or(defaults.gain),
            0.0,
            limits::MAX_GAIN_PER_S,
            " 1/s",
        )?,
        limit_weight: weight(
            "solver.null_space_limit_weight",
            s.null_space_limit_weight,
            defaults.limit_weight,
        )?,
        posture_weight: weight(
            "solver.null_space_posture_weight",
            s.null_space_posture_weight,
            defaults.posture_weight,
        )?,
    };
    if s.null_space == Some(false)
        && (s.null_space_gain.is_some()
            || s.null_space_limit_weight.is_some()
            || s.null_space_posture_weight.is_some())
    {
        return Err(invalid(
            "solver.null_space",
            "is false, so null_space_gain and the null_space weights would have no effect: remove them",
        ));
    }
    let null_space = s.null_space.unwrap_or(true).then_some(settings);
    if let Some(settings) = null_space.filter(|_| model.dof() > 6) {
        // The descent of H is a discrete gradient step: it overshoots once gain * dt times
        // H's largest curvature reaches 1.
        let curvature = settings.stiffness(model);
        let smallest_dt = schedule
            .segments
            .iter()
            .map(|seg| seg.dt())
            .fold(f64::INFINITY, f64::min);
        if settings.gain * curvature * smallest_dt >= 1.0 {
            return Err(invalid(
                "solver.null_space_gain",
                format!(
                    "gain x largest curvature x step = {:.3} must stay below 1 for the null-space descent \
                     to converge without overshoot (step {smallest_dt} s): lower the gain or sample faster",
                    settings.gain * curvature * smallest_dt
                ),
            ));
        }
    }
    Ok(null_space)
}
