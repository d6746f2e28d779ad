use super::Transform;
use crate::math::{skew, Mat3, Vec3};

/// The inertial properties of a rigid body, expressed in some frame `F`.
///
/// `mass` in kg, `com` (centre of mass) in m in frame `F`, `inertia` the rotational inertia
/// about the centre of mass in the axes of `F`, kg m^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in frame `F`, m.
    pub com: Vec3,
    /// Rotational inertia about the centre of mass, axes of `F`, kg m^2.
    pub inertia: Mat3,
}

impl Inertial {
    /// A body of no mass.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vec3::zeros(),
            inertia: Mat3::zeros(),
        }
    }

    /// Builds the symmetric inertia matrix from `[ixx, iyy, izz, ixy, ixz, iyz]`.
    pub fn inertia_from_components(c: [f64; 6]) -> Mat3 {
        let [ixx, iyy, izz, ixy, ixz, iyz] = c;
        Mat3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz)
    }

    /// The components `[ixx, iyy, izz, ixy, ixz, iyz]` of the inertia matrix.
    pub fn inertia_components(&self) -> [f64; 6] {
        let i = &self.inertia;
        [i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]]
    }

    /// The same body expressed in the parent frame of `parent_from_self`.
    pub fn transformed(&self, parent_from_self: &Transform) -> Inertial {
        let r = &parent_from_self.rotation;
        Inertial {
            mass: self.mass,
            com: parent_from_self.transform_point(&self.com),
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// The rigid union of two bodies expressed in the same frame (mass-weighted centre of
    /// mass, parallel-axis theorem for the inertia).
    pub fn combined(&self, other: &Inertial) -> Inertial {
        let mass = self.mass + other.mass;
        if mass <= 0.0 {
            return Inertial {
                inertia: self.inertia + other.inertia,
                ..Inertial::zero()
            };
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let shift = |body: &Inertial| {
            let d = skew(&(body.com - com));
            body.inertia - d * d * body.mass
        };
        Inertial {
            mass,
            com,
            inertia: shift(self) + shift(other),
        }
    }

    /// Rotational inertia about the frame origin (not the centre of mass), kg m^2.
    pub fn inertia_about_origin(&self) -> Mat3 {
        let c = skew(&self.com);
        self.inertia - c * c * self.mass
    }

    /// Checks the whole inertial: a finite mass >= 0, a finite centre of mass and a possible
    /// inertia ([`Inertial::check_inertia`]). Returns the field at fault (`mass`, `com`,
    /// `inertia`, as in robot files) and what was expected.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if !(self.mass.is_finite() && self.mass >= 0.0) {
            return Err((
                "mass",
                format!(
                    "must be a finite number >= 0 kg, got {}",
                    crate::limits::show(self.mass)
                ),
            ));
        }
        if self.com.iter().any(|c| !c.is_finite()) {
            return Err(("com", "must be three finite numbers, m".into()));
        }
        Self::check_inertia(&self.inertia).map_err(|p| ("inertia", p))
    }

    /// Checks that the inertia is physically possible: finite, symmetric, positive
    /// semi-definite, and its principal moments obey the triangle inequality
    /// (`I1 + I2 >= I3`). Returns a description of the first violation.
    pub fn check_inertia(inertia: &Mat3) -> Result<(), String> {
        if inertia.iter().any(|x| !x.is_finite()) {
            return Err("must be finite".into());
        }
        let scale = inertia.abs().max().max(f64::MIN_POSITIVE);
        let tol = 1e-9 * scale;
        if (inertia - inertia.transpose()).abs().max() > tol {
            return Err("must be symmetric".into());
        }
        let mut moments: Vec<f64> = inertia.symmetric_eigen().eigenvalues.iter().copied().collect();
        moments.sort_by(f64::total_cmp);
        if moments[0] < -tol {
            return Err(format!(
                "must be positive semi-definite (smallest principal moment {:.6e} kg m^2)",
                moments[0]
            ));
        }
        if moments[0] + moments[1] < moments[2] - tol {
            return Err(format!(
                "principal moments {:.6e}, {:.6e}, {:.6e} kg m^2 break the triangle inequality \
                 (the two smaller must add up to at least the largest)",
                moments[0], moments[1], moments[2]
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combining_two_point_masses_gives_parallel_axis_inertia() {
        let a = Inertial {
            mass: 1.0,
            com: Vec3::new(-0.5, 0.0, 0.0),
            inertia: Mat3::zeros(),
        };
        let b = Inertial {
            com: Vec3::new(0.5, 0.0, 0.0),
            ..a
        };
        let ab = a.combined(&b);
        assert_eq!(ab.mass, 2.0);
        assert!(ab.com.norm() < 1e-15);
        // Two unit masses 0.5 m from the centre: I_yy = I_zz = 2 * 0.25, I_xx = 0.
        let expected = Mat3::from_diagonal(&Vec3::new(0.0, 0.5, 0.5));
        assert!((ab.inertia - expected).norm() < 1e-15);
    }

    #[test]
    fn rejects_impossible_inertias() {
        assert!(Inertial::check_inertia(&Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 3.0))).is_err());
        assert!(Inertial::check_inertia(&Mat3::from_diagonal(&Vec3::new(-1.0, 1.0, 1.0))).is_err());
        let asym = Mat3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(Inertial::check_inertia(&asym).is_err());
        assert!(Inertial::check_inertia(&Mat3::from_diagonal(&Vec3::new(1.0, 1.0, 2.0))).is_ok());
        assert!(Inertial::check_inertia(&Mat3::zeros()).is_ok());
    }
}
