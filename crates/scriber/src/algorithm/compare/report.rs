//! What [`compare`](super::compare) reports: the raw and aligned pose differences, the
//! hints, the joints' ratings and the bodies' inertials.

use crate::spatial::rotation::rotation_log;
use crate::spatial::Transform;
use nalgebra::Rotation3;
use serde::Serialize;

/// How [`compare`](super::compare) samples joint positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CompareOptions {
    /// Random joint positions to compare at (at least 2).
    pub samples: usize,
    /// Seed of the generator that draws them.
    pub seed: u64,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            samples: 200,
            seed: 1,
        }
    }
}

/// Everything [`compare`](super::compare) found. Lengths in m, angles in rad, masses in kg, inertias in
/// kg m^2; joints and bodies are numbered from 1.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Model A's name.
    pub a: String,
    /// Model B's name.
    pub b: String,
    /// Number of joints of both.
    pub joints: usize,
    /// Number of random joint positions compared.
    pub samples: usize,
    /// Seed of the generator that drew them.
    pub seed: u64,
    /// The range each joint was sampled in, `[lower, upper]` (rad or m).
    pub sampled_ranges: Vec<[f64; 2]>,
    /// `FK_A(q)` against `FK_B(q)`, frames as they are.
    pub raw: PoseDifference,
    /// The best fixed base and tool transforms, and what they leave.
    pub alignment: Alignment,
    /// What the remaining difference looks like, if anything.
    pub hints: Vec<Hint>,
    /// Masses and inertias.
    pub inertials: InertialComparison,
    /// Limits and ratings, joint by joint.
    pub joint_ratings: Vec<JointRatings>,
}

/// One joint's limits and ratings in A and in B (`None` where a model gives none).
#[derive(Debug, Clone, Serialize)]
pub struct JointRatings {
    /// The joint (from 1).
    pub joint: usize,
    /// A's position limits `[lower, upper]`, rad or m.
    pub limits_a: Option<[f64; 2]>,
    /// B's position limits.
    pub limits_b: Option<[f64; 2]>,
    /// A's velocity limit, rad/s or m/s.
    pub max_velocity_a: Option<f64>,
    /// B's velocity limit.
    pub max_velocity_b: Option<f64>,
    /// A's rated effort, N m or N.
    pub max_effort_a: Option<f64>,
    /// B's rated effort.
    pub max_effort_b: Option<f64>,
}

/// TCP differences over the samples.
#[derive(Debug, Clone, Serialize)]
pub struct PoseDifference {
    /// Largest distance between the TCP positions, m.
    pub max_position_m: f64,
    /// Root mean square of those distances, m.
    pub rms_position_m: f64,
    /// Largest angle between the TCP orientations (of the rotation taking one to the other),
    /// rad.
    pub max_orientation_rad: f64,
    /// Root mean square of those angles, rad.
    pub rms_orientation_rad: f64,
    /// The joint positions of the largest position difference (rad or m).
    pub worst_q: Vec<f64>,
}

/// A fixed placement: translation `xyz` (m), then rotation `Rz(yaw) Ry(pitch) Rx(roll)`
/// (`rpy`, rad), as in robot files and URDF.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Placement {
    /// Translation, m.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw, rad.
    pub rpy: [f64; 3],
    /// The rotation's angle about its axis, rad.
    pub angle_rad: f64,
}

impl Placement {
    pub(super) fn of(t: &Transform) -> Placement {
        let r = Rotation3::from_matrix_unchecked(t.rotation);
        let (roll, pitch, yaw) = r.euler_angles();
        Placement {
            xyz: t.translation.into(),
            rpy: [roll, pitch, yaw],
            angle_rad: rotation_log(&t.rotation).norm(),
        }
    }
}

/// The alignment `T_base FK_B(q) T_tool ~ FK_A(q)`.
#[derive(Debug, Clone, Serialize)]
pub struct Alignment {
    /// `T_base`: B's base frame in A's base frame.
    pub base: Placement,
    /// `T_tool`: A's TCP frame in B's TCP frame.
    pub tool: Placement,
    /// `T_base FK_B(q) T_tool` against `FK_A(q)`.
    pub residual: PoseDifference,
}

/// What a [`Hint`] explains. Serialises as `joint_offset`, `flipped_axis` or `length_scale`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HintKind {
    /// A constant offset on one joint: `q_B = q_A + offset`.
    JointOffset,
    /// One joint's axis turned the other way: `q_B = offset - q_A`.
    FlippedAxis,
    /// B's lengths scaled: `p_B -> s p_B` matches A.
    LengthScale,
}

/// One explanation of a difference the alignment leaves.
#[derive(Debug, Clone, Serialize)]
pub struct Hint {
    /// `joint_offset`, `flipped_axis` or `length_scale`.
    pub kind: HintKind,
    /// The joint (from 1), for `joint_offset` and `flipped_axis`.
    pub joint: Option<usize>,
    /// The fitted value: the offset (rad or m; `q_B = q_A + offset`, or `offset - q_A` for a
    /// flipped axis), or the scale `s` of B's lengths (`p_B -> s p_B` matches A).
    pub value: f64,
    /// The residual with this hint applied (and base and tool refitted).
    pub residual: PoseDifference,
    /// What it means, in words.
    pub message: String,
}

/// Masses and inertias of A and B.
#[derive(Debug, Clone, Serialize)]
pub struct InertialComparison {
    /// Total mass of A (tool included), kg.
    pub total_mass_a_kg: f64,
    /// Total mass of B (tool included), kg.
    pub total_mass_b_kg: f64,
    /// Gravity of A in A's base frame, m/s^2.
    pub gravity_a: [f64; 3],
    /// Gravity of B in A's base frame (through `T_base`), m/s^2.
    pub gravity_b: [f64; 3],
    /// Body by body, base to tip.
    pub bodies: Vec<BodyDifference>,
}

/// One body of A and of B at `q = 0`, in A's base frame (B's through `T_base`).
#[derive(Debug, Clone, Serialize)]
pub struct BodyDifference {
    /// The body (from 1): the body that joint `body` moves.
    pub body: usize,
    /// A's mass, kg.
    pub mass_a_kg: f64,
    /// B's mass, kg.
    pub mass_b_kg: f64,
    /// A's centre of mass, m.
    pub com_a_m: [f64; 3],
    /// B's centre of mass, m.
    pub com_b_m: [f64; 3],
    /// Distance between the two, m.
    pub com_distance_m: f64,
    /// A's inertia about its centre of mass, `[ixx, iyy, izz, ixy, ixz, iyz]`, kg m^2.
    pub inertia_a_kg_m2: [f64; 6],
    /// B's, the same way.
    pub inertia_b_kg_m2: [f64; 6],
    /// Largest principal value of the difference, `|I_A - I_B|_2`, kg m^2.
    pub inertia_difference_kg_m2: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `robot compare --json` has always written these names.
    #[test]
    fn hint_kinds_serialise_as_before() {
        for (kind, name) in [
            (HintKind::JointOffset, "joint_offset"),
            (HintKind::FlippedAxis, "flipped_axis"),
            (HintKind::LengthScale, "length_scale"),
        ] {
            assert_eq!(serde_json::to_value(kind).unwrap(), name);
        }
    }
}
