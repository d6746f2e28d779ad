//! The founding report's script, its two mistakes included, to explain its summary table.
//!
//! The report's numbers come out only with two mistakes in its script:
//! 1. the angular rows of its Jacobian use the z axes of DH frames `1..6` instead of `0..5`
//!    (joint `i` turns about z of frame `i-1`); the linear rows are right;
//! 2. segments 2 to 5 pass segment 1's linear velocity (the first quarter arc's velocity
//!    expression, evaluated at the run's time, 40 s to 200 s) in as the angular velocity,
//!    instead of zero, so the pen does not keep its
//!    orientation (it turns by more than 100 degrees) while the tip still traces the shape.
//!
//! [`run`] integrates exactly that (Euler, `q += J_faulty^-1 xd dt`, torques `g(q) -
//! J^T F`) and returns the report's per-joint max, min and mean; `docs/report.md` sets them
//! beside the correct run's.

use super::drawing::{Path, Shape};
use super::timing::Timing;
use super::Wall;
use crate::algorithm;
use crate::catalog;
use crate::error::Result;
use crate::math::{Jacobian, Vec3};
use crate::model::Data;
use nalgebra::{Matrix6, Vector6};

/// The report's summary table: max, min and mean torque per joint, N m, as printed.
pub const REPORT_TABLE: [[f64; 3]; 6] = [
    [-1.69, -2.19, -1.9394],
    [-11.78, -22.32, -17.6579],
    [-11.25, -11.78, -11.4905],
    [0.22, -0.0, 0.1462],
    [0.6, -0.0, 0.4846],
    [0.0, 0.0, 0.0],
];

/// What the faulty script produces.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplicaResult {
    /// `[max, min, mean]` torque per joint, N m.
    pub table: Vec<[f64; 3]>,
    /// Largest distance of the pen tip from the ideal arch, m.
    pub max_tracking_error: f64,
    /// Largest rotation of the pen away from its start orientation, rad.
    pub max_pen_rotation: f64,
    /// Number of samples.
    pub samples: usize,
}

/// The report's start joints, rad.
pub fn report_start() -> [f64; 6] {
    let d = f64::to_radians;
    [0.0, 0.0, d(90.0), d(-90.0), 0.0, 0.0]
}

/// The report's arch with its top at the origin of wall coordinates.
pub fn report_arch() -> Shape {
    Shape::Arch {
        center: [0.0, -0.05],
        radius: 0.05,
        height: Some(0.05),
    }
}

/// Runs the report's script with its mistakes (`faulty = true`), or with both fixed
/// (`faulty = false`, which then equals scriber's default open-loop run up to the linear
/// solve used).
///
/// # Errors
/// Only if the built-in `ur3-report` model failed to load.
pub fn run(faulty: bool) -> Result<ReplicaResult> {
    let model = catalog::load("ur3-report")?;
    let mut data = Data::new(&model);
    let mut q = report_start().to_vec();
    let start = *algorithm::forward_kinematics(&model, &mut data, &q);
    let wall = Wall::new(start.translation, Vec3::x(), Vec3::z())?;
    let path = Path::from_shapes(&[report_arch()], [0.0, 0.0], 1.0)?;
    let schedule = Timing::report().schedule(&path)?;
    let wrench = [5.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut table = vec![[f64::NEG_INFINITY, f64::INFINITY, 0.0]; 6];
    let mut samples = 0usize;
    let mut max_tracking_error: f64 = 0.0;
    let mut max_pen_rotation: f64 = 0.0;
    let mut jacobian = Jacobian::zeros(6);
    let mut record = |q: &[f64], ideal: Vec3, data: &mut Data, jacobian: &mut Jacobian| {
        algorithm::forward_kinematics(&model, data, q);
        script_jacobian(data, faulty, jacobian);
        let g = algorithm::gravity(&model, data, q).clone();
        for i in 0..6 {
            let tau = g[i] - jacobian[(0, i)] * wrench[0];
            table[i][0] = table[i][0].max(tau);
            table[i][1] = table[i][1].min(tau);
            table[i][2] += tau;
        }
        let tcp = data.base_from_tcp;
        max_tracking_error = max_tracking_error.max((tcp.translation - ideal).norm());
        let cos = (((start.rotation.transpose() * tcp.rotation).trace() - 1.0) / 2.0).clamp(-1.0, 1.0);
        max_pen_rotation = max_pen_rotation.max(cos.acos());
        samples += 1;
    };
    record(&q, wall.to_base([0.0, 0.0]), &mut data, &mut jacobian);
    for (k, segment) in schedule.segments.iter().enumerate() {
        let dt = segment.dt();
        for j in 0..segment.steps {
            let t = j as f64 * dt;
            let linear = wall.direction_to_base(schedule.state(&path, k, t).velocity);
            let angular = if faulty && k > 0 {
                wall.direction_to_base(first_arc_velocity(segment.start_time + t))
            } else {
                Vec3::zeros()
            };
            let xd = Vector6::new(linear.x, linear.y, linear.z, angular.x, angular.y, angular.z);
            algorithm::forward_kinematics(&model, &mut data, &q);
            script_jacobian(&data, faulty, &mut jacobian);
            let qd = solve(&jacobian, &xd);
            for i in 0..6 {
                q[i] += qd[i] * dt;
            }
            let ideal = wall.to_base(schedule.state(&path, k, t + dt).position);
            record(&q, ideal, &mut data, &mut jacobian);
        }
    }
    for row in &mut table {
        row[2] /= samples as f64;
    }
    Ok(ReplicaResult {
        table,
        max_tracking_error,
        max_pen_rotation,
        samples,
    })
}

/// The velocity of the report's first segment, `d/dt (R cos(w t + pi/2), R sin(w t + pi/2))`
/// with `R = 0.05` m and `w = (pi / 2) / 40 s`, at time `t` (wall coordinates, m/s). The
/// script evaluates it at the run's time, also past the 40 s of segment 1.
fn first_arc_velocity(t: f64) -> [f64; 2] {
    let (radius, omega) = (0.05, std::f64::consts::FRAC_PI_2 / 40.0);
    let angle = omega * t + std::f64::consts::FRAC_PI_2;
    [-radius * omega * angle.sin(), radius * omega * angle.cos()]
}

/// The script's Jacobian: linear rows `z_{i-1} x (p - o_{i-1})`, angular rows `z_i`
/// (faulty) or `z_{i-1}` (right). Needs forward kinematics in `data`.
fn script_jacobian(data: &Data, faulty: bool, out: &mut Jacobian) {
    let p = data.base_from_tcp.translation;
    for i in 0..6 {
        // Frame i-1 is the base for i = 0, else link frame i-1; joint i turns about its z.
        let (z_prev, o_prev) = if i == 0 {
            (Vec3::z(), Vec3::zeros())
        } else {
            let f = &data.base_from_link[i - 1];
            (f.rotation.column(2).into_owned(), f.translation)
        };
        let linear = z_prev.cross(&(p - o_prev));
        let angular: Vec3 = if faulty {
            data.base_from_link[i].rotation.column(2).into_owned()
        } else {
            z_prev
        };
        out.fixed_view_mut::<3, 1>(0, i).copy_from(&linear);
        out.fixed_view_mut::<3, 1>(3, i).copy_from(&angular);
    }
}

/// `J^-1 xd` by LU, falling back to the minimum-norm least-squares solution when `J` is
/// singular (as the right Jacobian is on the whole path).
fn solve(jacobian: &Jacobian, xd: &Vector6<f64>) -> Vector6<f64> {
    let square = Matrix6::from_iterator(jacobian.iter().copied());
    let lu = square.lu();
    if let Some(x) = lu
        .solve(xd)
        .filter(|x| x.iter().all(|v| v.is_finite()) && lu.determinant().abs() > 1e-12)
    {
        return x;
    }
    let svd = square.svd(true, true);
    svd.solve(xd, 1e-9).unwrap_or_else(|_| Vector6::zeros())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The report prints 2 decimals for max and min and 4 for the mean (and `-0.0` for tiny
    /// negatives): a reproduction must round to the printed digits.
    #[test]
    fn faulty_script_reproduces_the_report_table() {
        let result = run(true).unwrap();
        assert_eq!(result.samples, 5001);
        for (j, (got, want)) in result.table.iter().zip(REPORT_TABLE.iter()).enumerate() {
            assert!(
                (got[0] - want[0]).abs() <= 0.005 + 1e-9,
                "joint {} max {} vs {}",
                j + 1,
                got[0],
                want[0]
            );
            assert!(
                (got[1] - want[1]).abs() <= 0.005 + 1e-9,
                "joint {} min {} vs {}",
                j + 1,
                got[1],
                want[1]
            );
            assert!(
                (got[2] - want[2]).abs() <= 0.00005 + 1e-9,
                "joint {} mean {} vs {}",
                j + 1,
                got[2],
                want[2]
            );
        }
        assert!(result.max_pen_rotation.to_degrees() > 100.0, "{result:?}");
        assert!(result.max_tracking_error < 1e-3, "{result:?}");
    }
}
