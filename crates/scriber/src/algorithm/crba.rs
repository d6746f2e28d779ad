use super::kinematics::joint_placements;
use crate::math::{MatN, Vec3};
use crate::model::{Data, JointKind, Model, SplitInertia};
use crate::spatial::Transform;

/// Joint-space mass matrix `M(q)` (kg m^2, kg for prismatic rows) by the composite rigid
/// body algorithm: `M_ij = S_i^T I^c_max(i,j) S_j`, where `I^c_k` is the spatial inertia of
/// the subtree beyond joint `k` and `S_i` the motion of joint `i`, all expressed about the
/// base origin in base axes. The kinetic energy is `qd^T M(q) qd / 2`.
///
/// Runs the kinematics, fills `data.mass_matrix` (symmetric, both triangles) and returns it.
///
/// # Panics
/// If `q.len() != model.dof()`.
pub fn mass_matrix<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> &'a MatN {
    joint_placements(model, data, q);
    let n = model.dof();
    let joints = &model.joints()[..n];
    let bodies = &model.bodies()[..n];
    let splits = &model.split_inertias()[..n];
    let frames = &data.base_from_joint[..n];
    // 1. Independently a joint, base to tip: its unit motion (once, not once per (i, j)
    //    pair), and its body's first moment m c and inertia about the base origin.
    let motions = &mut data.motion[..n];
    let moments = &mut data.body_moment[..n];
    for (i, frame) in frames.iter().enumerate() {
        motions[i] = joint_motion(joints[i].kind, frame);
        let body = &bodies[i];
        let c = frame.transform_point(&body.com);
        let mc = c * body.mass;
        let mut inertia = Sym3::default();
        inertia.add_rotated(frame, &splits[i]);
        inertia.add_point_mass(&c, &mc);
        moments[i] = (mc, inertia.0);
    }
    // 2. Tip to base: the composite inertia of the subtree beyond joint i about the base
    //    origin (mass, first moment, inertia), and the force it exerts moving with joint
    //    i's unit motion, `f_i = I^c_i S_i`.
    let forces = &mut data.force_six[..n];
    let mut mass = 0.0;
    let mut moment = Vec3::zeros();
    let mut inertia = Sym3::default();
    for i in (0..n).rev() {
        mass += bodies[i].mass;
        let (mc, body_inertia) = &moments[i];
        moment += mc;
        for (sum, part) in inertia.0.iter_mut().zip(body_inertia) {
            *sum += part;
        }
        let (s_lin, s_ang) = split(&motions[i]);
        let f_lin = s_lin * mass + s_ang.cross(&moment);
        let f_ang = inertia.mul(&s_ang) + moment.cross(&s_lin);
        forces[i] = [f_lin.x, f_lin.y, f_lin.z, f_ang.x, f_ang.y, f_ang.z];
    }
    // 3. M_ji = M_ij = S_j . f_i for j <= i.
    //    Column-major storage: `(j, i)` at `i n + j`.
    let matrix = data.mass_matrix.as_mut_slice();
    for (i, force) in forces.iter().enumerate() {
        // A copy, so that it stays in registers across the stores.
        let force = *force;
        for (j, motion) in motions[..=i].iter().enumerate() {
            let value = dot6(motion, &force);
            matrix[i * n + j] = value;
            matrix[j * n + i] = value;
        }
    }
    &data.mass_matrix
}

/// `[lin; ang]` of a six-vector.
#[inline(always)]
fn split(six: &[f64; 6]) -> (Vec3, Vec3) {
    (
        Vec3::new(six[0], six[1], six[2]),
        Vec3::new(six[3], six[4], six[5]),
    )
}

/// `a . b` of two six-vectors, as three products of packed pairs.
#[inline(always)]
fn dot6(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_mm_add_pd, _mm_add_sd, _mm_cvtsd_f64, _mm_loadu_pd};
        use core::arch::x86_64::{_mm_mul_pd, _mm_unpackhi_pd};
        // SAFETY: SSE2 is part of the x86-64 baseline, and each unaligned load reads two of
        // the six values.
        unsafe {
            let product = |k: usize| _mm_mul_pd(_mm_loadu_pd(a[k..].as_ptr()), _mm_loadu_pd(b[k..].as_ptr()));
            let sum = _mm_add_pd(_mm_add_pd(product(0), product(2)), product(4));
            _mm_cvtsd_f64(_mm_add_sd(sum, _mm_unpackhi_pd(sum, sum)))
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let sum = |l: usize| a[l] * b[l] + a[l + 2] * b[l + 2] + a[l + 4] * b[l + 4];
        sum(0) + sum(1)
    }
}

/// Unit motion of a joint about the base origin, base axes: `[o x z; z]` or `[z; 0]`.
#[inline(always)]
fn joint_motion(kind: JointKind, frame: &Transform) -> [f64; 6] {
    let z = frame.z_axis();
    let (lin, ang) = match kind {
        JointKind::Revolute => (frame.translation.cross(&z), z),
        JointKind::Prismatic => (z, Vec3::zeros()),
    };
    [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]
}

/// A symmetric 3x3 matrix by its upper triangle `[xx, yy, zz, xy, xz, yz]`: the composite
/// inertia needs only these six sums.
#[derive(Debug, Clone, Copy, Default)]
struct Sym3([f64; 6]);

impl Sym3 {
    /// `self += R I R^T` for the rotation `R` of `frame`, `I` split.
    #[inline(always)]
    fn add_rotated(&mut self, frame: &Transform, inertia: &SplitInertia) {
        let (a, b) = (frame.rotate(&inertia.a), frame.rotate(&inertia.b));
        let m = &mut self.0;
        m[0] += inertia.iso + (a.x * a.x + b.x * b.x);
        m[1] += inertia.iso + (a.y * a.y + b.y * b.y);
        m[2] += inertia.iso + (a.z * a.z + b.z * b.z);
        m[3] += a.x * a.y + b.x * b.y;
        m[4] += a.x * a.z + b.x * b.z;
        m[5] += a.y * a.z + b.y * b.z;
    }

    /// `self += m (|c|^2 E - c c^T)`, a point mass `m` at `c` about the origin, from `c` and
    /// `mc = m c`.
    #[inline(always)]
    fn add_point_mass(&mut self, c: &Vec3, mc: &Vec3) {
        let (xx, yy, zz) = (mc.x * c.x, mc.y * c.y, mc.z * c.z);
        let m = &mut self.0;
        m[0] += yy + zz;
        m[1] += xx + zz;
        m[2] += xx + yy;
        m[3] -= mc.x * c.y;
        m[4] -= mc.x * c.z;
        m[5] -= mc.y * c.z;
    }

    #[inline(always)]
    fn mul(&self, v: &Vec3) -> Vec3 {
        let [xx, yy, zz, xy, xz, yz] = self.0;
        Vec3::new(
            xx * v.x + xy * v.y + xz * v.z,
            xy * v.x + yy * v.y + yz * v.z,
            xz * v.x + yz * v.y + zz * v.z,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algorithm::kinematics::tests::general_model;
    use crate::math::{skew, Mat3};

    /// The composite rigid body algorithm as written before the optimisations: every body's
    /// inertia rotated in full, every pair's motions recomputed.
    fn plain_mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> MatN {
        joint_placements(model, data, q);
        let n = model.dof();
        let motion = |i: usize| split(&joint_motion(model.joints()[i].kind, &data.base_from_joint[i]));
        let mut m = MatN::zeros(n, n);
        for i in 0..n {
            let (mut mass, mut moment, mut inertia) = (0.0, Vec3::zeros(), Mat3::zeros());
            for k in i..n {
                let (frame, body) = (&data.base_from_joint[k], &model.bodies()[k]);
                let c = frame.transform_point(&body.com);
                let r = &frame.rotation;
                mass += body.mass;
                moment += c * body.mass;
                inertia += r * body.inertia * r.transpose() - skew(&c) * skew(&c) * body.mass;
            }
            let (s_lin, s_ang) = motion(i);
            let f_lin = s_lin * mass + s_ang.cross(&moment);
            let f_ang = inertia * s_ang + moment.cross(&s_lin);
            for j in 0..=i {
                let (t_lin, t_ang) = motion(j);
                m[(i, j)] = t_lin.dot(&f_lin) + t_ang.dot(&f_ang);
                m[(j, i)] = m[(i, j)];
            }
        }
        m
    }

    /// `M = sum_k J_k^T diag(m_k E, R_k I_k R_k^T) J_k`: the kinetic energy of every body
    /// from its centre-of-mass Jacobian, no composite inertias involved.
    fn brute_force_mass_matrix(model: &Model, q: &[f64]) -> MatN {
        let mut data = Data::new(model);
        crate::algorithm::forward_kinematics(model, &mut data, q);
        let n = model.dof();
        let mut m = MatN::zeros(n, n);
        for (k, body) in model.bodies().iter().enumerate() {
            let frame = &data.base_from_joint[k];
            let c = frame.transform_point(&body.com);
            let inertia = frame.rotation * body.inertia * frame.rotation.transpose();
            let mut jv = nalgebra::Matrix3xX::<f64>::zeros(n);
            let mut jw = nalgebra::Matrix3xX::<f64>::zeros(n);
            for j in 0..=k {
                let (o, z) = (
                    data.base_from_joint[j].translation,
                    data.base_from_joint[j].z_axis(),
                );
                match model.joints()[j].kind {
                    JointKind::Revolute => {
                        jv.set_column(j, &z.cross(&(c - o)));
                        jw.set_column(j, &z);
                    }
                    JointKind::Prismatic => jv.set_column(j, &z),
                }
            }
            m += jv.transpose() * &jv * body.mass + jw.transpose() * inertia * &jw;
        }
        m
    }

    #[test]
    fn mass_matrix_of_general_rotations_equals_the_sum_over_bodies() {
        let model = general_model();
        // The case URDF models take: placements that are no pure rotation about x or z.
        let general = crate::model::FixedRotation::General;
        assert!(model.parent_rotations().iter().filter(|&&r| r == general).count() >= 2);
        let mut data = Data::new(&model);
        for q in [
            [0.4, 0.15, -1.3, 2.2],
            [-2.0, -0.3, 0.7, 0.0],
            [3.0, 0.5, 1.9, -2.7],
        ] {
            let want = brute_force_mass_matrix(&model, &q);
            let got = mass_matrix(&model, &mut data, &q);
            assert!((got - &want).norm() < 1e-13 * want.norm(), "{got} vs {want}");
        }
    }

    #[test]
    fn mass_matrix_matches_the_plain_algorithm() {
        let model = general_model();
        let mut data = Data::new(&model);
        for q in [[0.4, 0.15, -1.3, 2.2], [-2.0, -0.3, 0.7, 0.0]] {
            let want = plain_mass_matrix(&model, &mut data, &q);
            let got = mass_matrix(&model, &mut data, &q);
            assert!((got - &want).norm() < 1e-13 * want.norm(), "{got} vs {want}");
            assert_eq!(got, &got.transpose());
        }
    }
}
