//! The summary's per-sample accumulation: every statistic, peak, headroom interval and
//! violation of a run is added here, one sample at a time, and closed by
//! [`Summary::finish`] into the run's warnings.

use super::summary::{LinkClearance, Peak, Summary, ViolationKind, When, RATING_ROUND_OFF};
use super::warning::Warning;
use crate::model::Data;
use crate::task::simulate::{Dynamics, Sample, Task};
use crate::task::wall::clearance::closest_link;

impl Summary {
    /// Adds one sample of `task`'s run; `data` holds the sample's joint frames.
    pub(crate) fn add_sample(&mut self, task: &Task, sample: &Sample, data: &Data) {
        let model = &task.model;
        let when = When {
            time: sample.time,
            segment: sample.segment,
            stroke: sample.stroke,
        };
        self.add_verdict_parts(task, sample, data, when);
        self.samples += 1;
        self.torque.add(sample.tau);
        self.gravity.add(sample.tau_gravity);
        self.contact.add(sample.tau_contact);
        self.inertial.add(sample.tau_inertial);
        self.position.add(sample.q);
        self.velocity.add(sample.qd);
        if sample.tracking_error > self.max_tracking_error {
            self.max_tracking_error = sample.tracking_error;
            self.max_tracking_error_time = sample.time;
        }
        if sample.pen_down {
            self.max_wall_distance = self.max_wall_distance.max(task.wall.distance(&sample.tcp).abs());
        }
        self.max_orientation_error = self.max_orientation_error.max(sample.orientation_error);
        if sample.sigma_min < self.min_singular_value {
            self.min_singular_value = sample.sigma_min;
            self.min_singular_value_time = sample.time;
        }
        if sample.sigma_min < task.solve.singular_threshold {
            self.singular_samples += 1;
        }
        self.min_rank = self.min_rank.min(sample.rank);
        self.min_manipulability = self.min_manipulability.min(sample.manipulability);
        for (i, joint) in model.joints().iter().enumerate() {
            if let Some([lo, hi]) = joint.limits {
                let q = sample.q[i];
                if q < lo || q > hi {
                    self.record(
                        ViolationKind::PositionLimit,
                        i + 1,
                        when,
                        q,
                        if q < lo { lo } else { hi },
                    );
                }
            }
            if let Some(limit) = joint.max_velocity {
                if sample.qd[i].abs() > limit {
                    self.record(ViolationKind::VelocityLimit, i + 1, when, sample.qd[i], limit);
                }
            }
            if let Some(limit) = joint.max_acceleration {
                if sample.qdd[i].abs() > limit {
                    self.record(
                        ViolationKind::AccelerationLimit,
                        i + 1,
                        when,
                        sample.qdd[i],
                        limit,
                    );
                }
            }
            if let Some(limit) = joint.max_torque {
                if sample.tau[i].abs() > limit {
                    self.record(ViolationKind::RatedTorque, i + 1, when, sample.tau[i], limit);
                }
            }
        }
        if sample.tracking_error > task.tracking_tolerance {
            self.record(
                ViolationKind::Tracking,
                0,
                when,
                sample.tracking_error,
                task.tracking_tolerance,
            );
        }
    }

    /// The verdict's running parts: torque peaks, force headroom, link clearance, reach.
    fn add_verdict_parts(&mut self, task: &Task, sample: &Sample, data: &Data, when: When) {
        for (peak, &tau) in self.torque_peaks.iter_mut().zip(sample.tau) {
            if tau.abs() > peak.value.abs() || self.samples == 0 {
                *peak = Peak { value: tau, at: when };
            }
        }
        for (peak, &qd) in self.speed_peaks.iter_mut().zip(sample.qd) {
            if qd.abs() > peak.value.abs() || self.samples == 0 {
                *peak = Peak { value: qd, at: when };
            }
        }
        for (peak, &qdd) in self.acceleration_peaks.iter_mut().zip(sample.qdd) {
            if qdd.abs() > peak.value.abs() || self.samples == 0 {
                *peak = Peak { value: qdd, at: when };
            }
        }
        for (i, peak) in self.peaks_without_inertia.iter_mut().enumerate() {
            *peak = peak.max((sample.tau[i] - sample.tau_inertial[i]).abs());
        }
        // tau = (tau - contact) + f * (contact / f): exact in f, see `verdict`'s module docs.
        let force = task.contact.force;
        if force > 0.0 {
            let ratings = task.model.joints().iter().map(|j| j.max_torque);
            for (i, (interval, rated)) in self.headroom.iter_mut().zip(ratings).enumerate() {
                if let (Some(interval), Some(rated)) = (interval, rated) {
                    let per_newton = sample.tau_contact[i] / force;
                    let within = rated * (1.0 - RATING_ROUND_OFF);
                    interval.add(sample.tau[i] - sample.tau_contact[i], per_newton, within, when);
                }
            }
        }
        if let Some((link, distance)) = closest_link(&task.model, &data.base_from_joint, &task.wall) {
            if self.link_clearance.is_none_or(|c| distance < c.distance) {
                self.link_clearance = Some(LinkClearance {
                    link,
                    distance,
                    at: when,
                });
            }
            if distance < 0.0 {
                self.record(ViolationKind::WallCrossing, link, when, distance, 0.0);
            }
        }
        // Off the path because the arm cannot get there: singular with the lost direction mostly
        // a pen translation (stretched out). A wrist singularity, which leaves the pen free to
        // move, does not count.
        if sample.tracking_error > task.tracking_tolerance
            && sample.sigma_min < task.solve.singular_threshold
            && deficient_direction_linear_share(data) > 0.5
        {
            self.record(
                ViolationKind::Reach,
                0,
                when,
                sample.tracking_error,
                task.tracking_tolerance,
            );
        }
    }

    /// Closes the run: the force the headroom is relative to, and the warnings.
    pub(crate) fn finish(&mut self, task: &Task) {
        self.force = task.contact.force;
        if task.contact.force <= 0.0 {
            self.headroom.iter_mut().for_each(|h| *h = None);
        }
        let threshold = task.solve.singular_threshold;
        if self.singular_samples > 0 {
            self.warnings.push(Warning::Singular {
                sigma_min: self.min_singular_value,
                threshold,
                rank: self.min_rank,
                full_rank: task.model.dof().min(6),
                samples: self.singular_samples,
                total_samples: self.samples,
                first_time: self.min_singular_value_time,
            });
        }
        if task.dynamics == Dynamics::Full {
            if let Some(first) = task.schedule.segments.first() {
                let jumps = task.schedule.segments.len() > 1 || first.progress(0.0).1 > 0.0;
                let constant = (first.progress(0.0).1 - first.progress(first.duration).1).abs() < 1e-15
                    && first.progress(0.0).1 > 0.0;
                if jumps && constant {
                    self.warnings.push(Warning::AccelerationSpike);
                }
            }
        }
        if self.closed_path && self.closure_error > task.tracking_tolerance {
            self.warnings.push(Warning::OpenShape {
                gap: self.closure_error,
            });
        }
    }
}

/// How much of the direction the TCP moves worst in (the least singular direction of `J`, a
/// unit `[v; w]`) is a translation of the pen: near 1 for an arm stretched to its reach, small
/// for a wrist singularity, which leaves the pen free to move.
fn deficient_direction_linear_share(data: &Data) -> f64 {
    let j = &data.jacobian;
    let gram = nalgebra::Matrix6::from_iterator((j * j.transpose()).iter().copied());
    let eigen = nalgebra::SymmetricEigen::new(gram);
    let k = eigen.eigenvalues.imin();
    eigen.eigenvectors.column(k).fixed_rows::<3>(0).norm()
}
