//! What a run is given and what it hands out: the [`Task`] (robot, start, wall, path,
//! timing, contact, solver, torque model) and each [`Sample`] of the run.

use crate::algorithm;
use crate::math::{Vec3, Wrench};
use crate::model::{Data, Model};
use crate::task::drawing::Path;
use crate::task::ik::{DampedSolve, SolveInfo, SolveScratch};
use crate::task::redundancy::NullSpace;
use crate::task::timing::{PathState, Schedule};
use crate::task::Wall;
use nalgebra::Vector6;

/// How joint rates are integrated along the path (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Open-loop explicit Euler, the report's method.
    Euler,
    /// Resolved rate with feedback on the position and orientation error.
    ClosedLoop {
        /// Position feedback gain `kp`, 1/s.
        position_gain: f64,
        /// Orientation feedback gain `ko`, 1/s.
        orientation_gain: f64,
    },
    /// Open-loop classical fourth-order Runge-Kutta.
    Rk4,
}

impl Integrator {
    /// Every method, in the order messages list them; the closed loop's gains are placeholders
    /// (0) for the scenario's to replace.
    pub const METHODS: [Integrator; 3] = [
        Integrator::Euler,
        Integrator::ClosedLoop {
            position_gain: 0.0,
            orientation_gain: 0.0,
        },
        Integrator::Rk4,
    ];

    /// The name scenario files (`[solver] method`) and `summary.json` (`solver`) use.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::ClosedLoop { .. } => "closed-loop",
            Integrator::Rk4 => "rk4",
        }
    }
}

/// Serialises as [`Integrator::name`]; the gains are the scenario's, reported beside it.
impl serde::Serialize for Integrator {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

/// Which torque model is used. Serialises as the name scenario files use (`dynamics = ...`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Dynamics {
    /// `tau = g(q) - J^T F` (the report's).
    QuasiStatic,
    /// Full inverse dynamics along the trajectory.
    Full,
}

impl Dynamics {
    /// Every torque model, in the order messages list them.
    pub const ALL: [Dynamics; 2] = [Dynamics::QuasiStatic, Dynamics::Full];

    /// The name scenario files and `summary.json` use: `"quasi-static"` or `"full"`.
    pub fn name(self) -> &'static str {
        match self {
            Dynamics::QuasiStatic => "quasi-static",
            Dynamics::Full => "full",
        }
    }
}

/// The pen's contact with the wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Force with which the pen presses into the wall, N (0: drawing in the air).
    pub force: f64,
    /// Coulomb friction coefficient between pen and wall (0: frictionless).
    pub friction: f64,
}

/// A complete drawing task, ready to simulate.
#[derive(Debug, Clone)]
pub struct Task {
    /// The robot.
    pub model: Model,
    /// Joint positions at the start, rad or m.
    pub start: Vec<f64>,
    /// The wall.
    pub wall: Wall,
    /// The drawing, wall coordinates.
    pub path: Path,
    /// Its timing.
    pub schedule: Schedule,
    /// Pen-wall contact.
    pub contact: Contact,
    /// How joint rates are integrated.
    pub integrator: Integrator,
    /// The damped least-squares settings.
    pub solve: DampedSolve,
    /// The null-space term for arms with more than six joints (`None`: minimum-norm rates).
    pub null_space: Option<NullSpace>,
    /// Torque model.
    pub dynamics: Dynamics,
    /// Distance from the ideal path beyond which the path counts as not followed, m.
    pub tracking_tolerance: f64,
}

/// One sample of a run, handed to the callback of [`simulate`](super::simulate).
#[derive(Debug, Clone)]
pub struct Sample<'a> {
    /// 0-based sample index.
    pub index: usize,
    /// Time, s.
    pub time: f64,
    /// 1-based segment the sample ends (the start counts as segment 1).
    pub segment: usize,
    /// 1-based stroke of that segment (a pen-up move counts to the stroke it leads to).
    pub stroke: usize,
    /// Whether the pen touches the wall (the segment the sample ends is drawn, not a
    /// pen-up move); the wrench is zero otherwise.
    pub pen_down: bool,
    /// Joint positions, rad or m.
    pub q: &'a [f64],
    /// Joint rates, rad/s or m/s: quasi-static, the rate of the step leaving this sample
    /// (`q_{k+1} = q_k + dt qd_k`); full dynamics, the three-point derivative at this
    /// sample that the torques use (see the module docs).
    pub qd: &'a [f64],
    /// Joint accelerations: quasi-static `(qd_k - qd_{k-1}) / dt`; full dynamics the
    /// three-point second derivative at this sample.
    pub qdd: &'a [f64],
    /// TCP position, base frame, m.
    pub tcp: Vec3,
    /// Ideal position on the path, base frame, m.
    pub ideal: Vec3,
    /// `|tcp - ideal|`, m.
    pub tracking_error: f64,
    /// Rotation angle between the TCP orientation and the start orientation, rad.
    pub orientation_error: f64,
    /// The wall's wrench on the pen, base frame, N and N m.
    pub wrench: Wrench,
    /// Total joint torque, N m.
    pub tau: &'a [f64],
    /// Gravity part `g(q)`.
    pub tau_gravity: &'a [f64],
    /// Contact part `-J^T F`.
    pub tau_contact: &'a [f64],
    /// Inertial + Coriolis part.
    pub tau_inertial: &'a [f64],
    /// `sqrt(det(J J^T))`.
    pub manipulability: f64,
    /// Smallest singular value of `J`.
    pub sigma_min: f64,
    /// Rank of `J` (singular values above the solver's cutoff).
    pub rank: usize,
}

impl Task {
    pub(super) fn state(&self, segment: usize, local: f64) -> PathState {
        self.schedule.state(&self.path, segment, local)
    }

    pub(super) fn xd_open_loop(&self, state: &PathState) -> Vector6<f64> {
        let v = self.wall.direction_to_base(state.velocity) + self.wall.normal * state.height_velocity;
        Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0)
    }

    /// The ideal pen position of `state` in the base frame: on the wall, or above it by the
    /// state's height during pen-up moves.
    pub(super) fn ideal_position(&self, state: &PathState) -> Vec3 {
        self.wall.to_base(state.position) + self.wall.normal * state.height
    }

    /// The wall's wrench on the pen when travelling with `velocity` (base frame, m/s).
    pub fn contact_wrench(&self, velocity: &Vec3) -> Wrench {
        let mut f = self.wall.normal * self.contact.force;
        if let Some(direction) = velocity.try_normalize(1e-15) {
            f -= direction * (self.contact.friction * self.contact.force);
        }
        [f.x, f.y, f.z, 0.0, 0.0, 0.0]
    }

    /// The null-space term in force: set and with spare joints to use it.
    pub(super) fn active_null_space(&self) -> Option<&NullSpace> {
        self.null_space.as_ref().filter(|_| self.model.dof() > 6)
    }

    /// Joint rates for the TCP rates `xd` with the Jacobian in `data` (see the module
    /// docs); `null_motion` is scratch of one value a joint.
    pub(super) fn rate(
        &self,
        data: &Data,
        scratch: &mut SolveScratch,
        q: &[f64],
        xd: &Vector6<f64>,
        null_motion: &mut [f64],
        out: &mut [f64],
    ) -> SolveInfo {
        match self.active_null_space() {
            None => self.solve.solve(&data.jacobian, xd, out, scratch),
            Some(null_space) => {
                null_space.motion(&self.model, &self.start, q, null_motion);
                self.solve
                    .solve_with_null_space(&data.jacobian, xd, null_motion, out, scratch)
            }
        }
    }

    /// Rates of the open-loop ODE at `q` where the path is at `state`, using `data` as
    /// scratch.
    pub(super) fn open_loop_rate(
        &self,
        data: &mut Data,
        scratch: &mut SolveScratch,
        q: &[f64],
        state: &PathState,
        null_motion: &mut [f64],
        out: &mut [f64],
    ) {
        algorithm::jacobian(&self.model, data, q);
        self.rate(data, scratch, q, &self.xd_open_loop(state), null_motion, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    pub(super) fn solver_and_dynamics_serialise_as_the_scenario_files_spell_them() {
        let closed = Integrator::ClosedLoop {
            position_gain: 5.0,
            orientation_gain: 5.0,
        };
        for (integrator, name) in [
            (Integrator::Euler, "euler"),
            (closed, "closed-loop"),
            (Integrator::Rk4, "rk4"),
        ] {
            assert_eq!(serde_json::to_value(integrator).unwrap(), name);
            assert_eq!(integrator.name(), name);
        }
        for (dynamics, name) in [(Dynamics::QuasiStatic, "quasi-static"), (Dynamics::Full, "full")] {
            assert_eq!(serde_json::to_value(dynamics).unwrap(), name);
            assert_eq!(dynamics.name(), name);
        }
    }
}
