//! The inner-loop design model of SPEC §3 (paper (50)–(52), corrected).
//!
//! `x_p = [z, φ, θ, ψ, ż, p, q, r]`, `u_p = [u_z, τφ, τθ, τψ]` with `u_z = τz/m − g`:
//!
//! ```text
//! ẋ_p = A_p x_p + B_p (u_p + f_a) + H φ(x_p, u_p) + M_p ζ
//! A_p = [[0, I4], [0, 0]],  B_p = [0; B_τ],  B_τ = diag(1, 1/Ixx, 1/Iyy, 1/Izz),  E_p = B_p
//! φ = [(b_z − 1) τz/m; c1 q r; c4 p r; c7 p q],  H = [0; I4]
//! ζ = [q Ω_d; p Ω_d],  M_p = [0₅ₓ₂; diag(−c2, −c5); 0₁ₓ₂]
//! ```

#[cfg(not(feature = "std"))]
use num_traits::Float as _;

use nalgebra::{SMatrix, Vector2, Vector4};
use octorotor::PlantParams;
use octorotor::params::InertiaCoefficients;

/// Inner-loop state dimension n.
pub const N: usize = 8;
/// Inner-loop input dimension m.
pub const M: usize = 4;

/// Inner-loop state `[z, φ, θ, ψ, ż, p, q, r]`.
pub type InnerState = SMatrix<f64, N, 1>;

/// The constants of the design model for one parameter set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InnerModel {
    /// Diagonal of B_τ.
    pub b_tau: Vector4<f64>,
    pub mass: f64,
    pub gravity: f64,
    pub c: InertiaCoefficients,
}

impl InnerModel {
    pub fn new(params: &PlantParams) -> Self {
        Self {
            b_tau: Vector4::new(1.0, 1.0 / params.ixx, 1.0 / params.iyy, 1.0 / params.izz),
            mass: params.m,
            gravity: params.g,
            c: params.coefficients(),
        }
    }

    /// B_τ⁻¹ v: the input that produces the velocity-row acceleration v.
    pub fn b_tau_inverse(&self, v: &Vector4<f64>) -> Vector4<f64> {
        v.component_div(&self.b_tau)
    }

    /// The velocity-row nonlinearity φ at angles (φ, θ), rates (ż, p, q, r) and input u_p; its u_z
    /// term is the thrust-tilt loss (b_z − 1) τz/m with τz/m = u_z + g.
    pub fn nonlinearity(
        &self,
        roll: f64,
        pitch: f64,
        rates: &Vector4<f64>,
        u_p: &Vector4<f64>,
    ) -> Vector4<f64> {
        let b_z = pitch.cos() * roll.cos();
        let (p, q, r) = (rates[1], rates[2], rates[3]);
        Vector4::new(
            (b_z - 1.0) * (u_p[0] + self.gravity),
            self.c.c1 * q * r,
            self.c.c4 * p * r,
            self.c.c7 * p * q,
        )
    }

    /// ζ = [q Ω_d; p Ω_d] from the rates (ż, p, q, r) and the residual rotor speed.
    pub fn zeta(rates: &Vector4<f64>, omega_d: f64) -> Vector2<f64> {
        Vector2::new(rates[2] * omega_d, rates[1] * omega_d)
    }

    /// M_p' ζ: the gyroscopic disturbance on the velocity rows.
    pub fn gyroscopic(&self, zeta: &Vector2<f64>) -> Vector4<f64> {
        Vector4::new(0.0, -self.c.c2 * zeta[0], -self.c.c5 * zeta[1], 0.0)
    }

    /// A_p = [[0, I4], [0, 0]].
    pub fn a_p() -> SMatrix<f64, N, N> {
        let mut a = SMatrix::<f64, N, N>::zeros();
        a.fixed_view_mut::<4, 4>(0, 4).fill_with_identity();
        a
    }

    /// B_p = [0; B_τ] (= E_p).
    pub fn b_p(&self) -> SMatrix<f64, N, M> {
        let mut b = SMatrix::<f64, N, M>::zeros();
        b.fixed_view_mut::<4, 4>(4, 0).set_diagonal(&self.b_tau);
        b
    }

    /// H = [0; I4]: where φ enters.
    pub fn h() -> SMatrix<f64, N, 4> {
        let mut h = SMatrix::<f64, N, 4>::zeros();
        h.fixed_view_mut::<4, 4>(4, 0).fill_with_identity();
        h
    }

    /// M_p = [0₅ₓ₂; diag(−c2, −c5); 0₁ₓ₂].
    pub fn m_p(&self) -> SMatrix<f64, N, 2> {
        let mut m = SMatrix::<f64, N, 2>::zeros();
        m[(5, 0)] = -self.c.c2;
        m[(6, 1)] = -self.c.c5;
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_model_matches_the_plant_at_small_angles() {
        // The velocity rows of the design model reproduce (44) exactly: B_τ u_p + φ + M_p ζ.
        use octorotor::dynamics::{RigidBody, State};
        let params = PlantParams::default();
        let model = InnerModel::new(&params);
        let body = RigidBody::new(&params);
        let mut s = State::zeros();
        s[3] = 0.1;
        s[4] = -0.05;
        s[9] = 0.3;
        s[10] = -0.2;
        s[11] = 0.1;
        let u_p = Vector4::new(0.7, 0.01, -0.02, 0.003);
        let omega_d = 35.0;
        let wrench = octorotor::geometry::wrench_from_inner_input(&u_p, &params);
        let ds = body.derivative(&s, &wrench, omega_d, &nalgebra::Vector3::zeros());
        let rates = Vector4::new(s[8], s[9], s[10], s[11]);
        let predicted = model.b_tau.component_mul(&u_p)
            + model.nonlinearity(s[3], s[4], &rates, &u_p)
            + model.gyroscopic(&InnerModel::zeta(&rates, omega_d));
        let actual = Vector4::new(ds[8], ds[9], ds[10], ds[11]);
        assert!(
            (predicted - actual).abs().max() < 1e-12,
            "{predicted} vs {actual}"
        );
        // and the dense matrices agree with the vector form
        let mut x = InnerState::zeros();
        x.fixed_rows_mut::<4>(4).copy_from(&rates);
        let dense = InnerModel::a_p() * x + model.b_p() * u_p;
        assert!(
            (dense.fixed_rows::<4>(4) - model.b_tau.component_mul(&u_p))
                .abs()
                .max()
                < 1e-15
        );
        assert_eq!(dense.fixed_rows::<4>(0), rates);
        let zeta = InnerModel::zeta(&rates, omega_d);
        assert_eq!(
            (model.m_p() * zeta).fixed_rows::<4>(4).into_owned(),
            model.gyroscopic(&zeta)
        );
    }
}
