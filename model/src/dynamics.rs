//! The 12-state rigid-body model of (44).
//!
//! State `s = [x, y, z, φ, θ, ψ, ẋ, ẏ, ż, p, q, r]`. As in (44), the Euler-angle rates are taken
//! equal to the body rates (φ̇ = p, θ̇ = q, ψ̇ = r); this is the paper's simplification, kept on
//! purpose (docs/deviations.md) so that the plant is the one the paper designs for.

use nalgebra::{SVector, Vector3};
#[cfg(not(feature = "std"))]
use num_traits::Float as _;

use crate::STATES;
use crate::geometry::Wrench;
use crate::params::{InertiaCoefficients, PlantParams};

/// Plant state.
pub type State = SVector<f64, STATES>;

/// Index of each state in [`State`] (and of each measured channel, which has the same order).
pub mod index {
    pub const X: usize = 0;
    pub const Y: usize = 1;
    pub const Z: usize = 2;
    pub const PHI: usize = 3;
    pub const THETA: usize = 4;
    pub const PSI: usize = 5;
    pub const VX: usize = 6;
    pub const VY: usize = 7;
    pub const VZ: usize = 8;
    pub const P: usize = 9;
    pub const Q: usize = 10;
    pub const R: usize = 11;
}

/// The constants of (44) that the right-hand side needs, computed once per parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    mass: f64,
    gravity: f64,
    c: InertiaCoefficients,
}

impl RigidBody {
    pub fn new(params: &PlantParams) -> Self {
        Self {
            mass: params.m,
            gravity: params.g,
            c: params.coefficients(),
        }
    }

    /// ṡ of (44) for the wrench actually produced, the residual rotor speed Ω_d of (45) and an
    /// external force (N, world frame: wind and gusts).
    pub fn derivative(
        &self,
        s: &State,
        wrench: &Wrench,
        omega_d: f64,
        force: &Vector3<f64>,
    ) -> State {
        use index::*;
        let (sphi, cphi) = s[PHI].sin_cos();
        let (stheta, ctheta) = s[THETA].sin_cos();
        let (spsi, cpsi) = s[PSI].sin_cos();
        let b_x = sphi * spsi + cphi * stheta * cpsi;
        let b_y = -sphi * cpsi + spsi * stheta * cphi;
        let b_z = ctheta * cphi;
        let thrust_per_mass = wrench[0] / self.mass;
        let (p, q, r) = (s[P], s[Q], s[R]);
        let c = &self.c;
        let mut ds = State::zeros();
        ds[X] = s[VX];
        ds[Y] = s[VY];
        ds[Z] = s[VZ];
        ds[PHI] = p;
        ds[THETA] = q;
        ds[PSI] = r;
        ds[VX] = b_x * thrust_per_mass + force[0] / self.mass;
        ds[VY] = b_y * thrust_per_mass + force[1] / self.mass;
        ds[VZ] = b_z * thrust_per_mass - self.gravity + force[2] / self.mass;
        ds[P] = c.c1 * q * r - c.c2 * q * omega_d + c.c3 * wrench[1];
        ds[Q] = c.c4 * p * r - c.c5 * p * omega_d + c.c6 * wrench[2];
        ds[R] = c.c7 * p * q + c.c8 * wrench[3];
        ds
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{PerRotor, RotorMap};

    #[test]
    fn hover_is_an_equilibrium_in_every_geometry() {
        for geometry in crate::Geometry::ALL {
            let params = PlantParams {
                geometry,
                ..Default::default()
            };
            let map = RotorMap::new(&params);
            let body = RigidBody::new(&params);
            let omega = PerRotor::repeat(params.hover_speed());
            let wrench = map.wrench(&omega.map(|w| w * w));
            let mut s = State::zeros();
            s[index::Z] = 2.0;
            s[index::PSI] = 0.7; // any yaw is a hover
            let omega_d = map.residual_speed(&omega);
            assert_eq!(omega_d, 0.0, "{geometry:?}: equal speeds cancel in Ω_d");
            let ds = body.derivative(&s, &wrench, omega_d, &Vector3::zeros());
            assert!(ds.abs().max() < 1e-12, "{geometry:?}: {ds}");
        }
    }

    #[test]
    fn thrust_tilts_with_roll_and_pitch() {
        // A small positive pitch with zero yaw accelerates +x; a positive roll accelerates −y.
        let params = PlantParams::default();
        let body = RigidBody::new(&params);
        let w = Wrench::new(params.m * params.g, 0.0, 0.0, 0.0);
        let mut s = State::zeros();
        s[index::THETA] = 0.1;
        let ds = body.derivative(&s, &w, 0.0, &Vector3::zeros());
        assert!(ds[index::VX] > 0.0 && ds[index::VY].abs() < 1e-15);
        s[index::THETA] = 0.0;
        s[index::PHI] = 0.1;
        let ds = body.derivative(&s, &w, 0.0, &Vector3::zeros());
        assert!(ds[index::VY] < 0.0);
    }
}
