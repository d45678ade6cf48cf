//! Lipschitz constants of the design model's nonlinearity over a flight envelope (SPEC §5).
//!
//! φ(x_p) = [(b_z − 1) τz/m; c1 q r; c4 p r; c7 p q] enters the velocity rows (f_p = H φ). Its
//! Jacobian with respect to x_p is bounded by sampling the envelope on a grid that contains its
//! corners: every entry of the Jacobian is affine in the rates and in τz/m and monotone in |φ|, |θ|
//! on the envelope, so the largest norm is found on the grid's extreme points; the grid's interior
//! points are a check on that argument, not a substitute for it. The bound is then multiplied by the
//! envelope's safety factor.

use ftc::gains::Envelope;
use ftc::inner::InnerModel;
use nalgebra::SMatrix;
use octorotor::PlantParams;
use serde::Serialize;

/// The two constants and where they were attained.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LipschitzBounds {
    /// γ_p: bound on ‖∂f_p/∂x_p‖ (observer LMI), safety factor included.
    pub gamma_p: f64,
    /// γ_φ: bound on ‖B_τ⁻¹ ∂φ/∂x_p‖ (controller LMI), safety factor included.
    pub gamma_phi: f64,
    /// Grid points evaluated.
    pub samples: usize,
    /// (φ, θ, p, q, r, τz/(m g)) where the unscaled sup of ‖∂φ/∂x_p‖ was attained.
    pub worst_point: [f64; 6],
}

/// ∂φ/∂x_p at angles (φ, θ), rates (p, q, r) and specific thrust τz/m; columns z φ θ ψ ż p q r.
pub fn jacobian(
    model: &InnerModel,
    angles: (f64, f64),
    rates: (f64, f64, f64),
    thrust: f64,
) -> SMatrix<f64, 4, 8> {
    let (phi, theta) = angles;
    let (p, q, r) = rates;
    let c = &model.c;
    let mut j = SMatrix::<f64, 4, 8>::zeros();
    j[(0, 1)] = -phi.sin() * theta.cos() * thrust;
    j[(0, 2)] = -phi.cos() * theta.sin() * thrust;
    j[(1, 6)] = c.c1 * r;
    j[(1, 7)] = c.c1 * q;
    j[(2, 5)] = c.c4 * r;
    j[(2, 7)] = c.c4 * p;
    j[(3, 5)] = c.c7 * q;
    j[(3, 6)] = c.c7 * p;
    j
}

fn spectral_norm(m: &SMatrix<f64, 4, 8>) -> f64 {
    (m * m.transpose())
        .symmetric_eigenvalues()
        .iter()
        .fold(0.0f64, |a, &b| a.max(b))
        .sqrt()
}

/// Points from −x to x, corners included (`n` odd ≥ 3).
fn symmetric_grid(x: f64, n: usize) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |i| -x + 2.0 * x * i as f64 / (n - 1) as f64)
}

impl LipschitzBounds {
    /// The constant the controller LMIs use in `form`: γ_φ (input) or γ_p (acceleration).
    pub fn for_form(&self, form: ftc::gains::LipschitzForm) -> f64 {
        match form {
            ftc::gains::LipschitzForm::Input => self.gamma_phi,
            ftc::gains::LipschitzForm::Acceleration => self.gamma_p,
        }
    }
}

/// Samples the envelope and returns γ_p and γ_φ.
pub fn bounds(params: &PlantParams, envelope: &Envelope) -> LipschitzBounds {
    let model = InnerModel::new(params);
    let angles = symmetric_grid(envelope.angle_max, 9);
    let rates = symmetric_grid(envelope.rate_max, 5);
    let thrusts = [envelope.thrust_ratio_min, 1.0, envelope.thrust_ratio_max];
    let inverse = SMatrix::<f64, 4, 4>::from_diagonal(&model.b_tau.map(|b| 1.0 / b));
    let (mut sup_p, mut sup_phi, mut samples) = (0.0f64, 0.0f64, 0usize);
    let mut worst_point = [0.0; 6];
    for phi in angles.clone() {
        for theta in angles.clone() {
            for p in rates.clone() {
                for q in rates.clone() {
                    for r in rates.clone() {
                        for ratio in thrusts {
                            let j = jacobian(&model, (phi, theta), (p, q, r), ratio * params.g);
                            let norm = spectral_norm(&j);
                            if norm > sup_p {
                                sup_p = norm;
                                worst_point = [phi, theta, p, q, r, ratio];
                            }
                            sup_phi = sup_phi.max(spectral_norm(&(inverse * j)));
                            samples += 1;
                        }
                    }
                }
            }
        }
    }
    LipschitzBounds {
        gamma_p: envelope.safety_factor * sup_p,
        gamma_phi: envelope.safety_factor * sup_phi,
        samples,
        worst_point,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_matches_finite_differences() {
        let params = PlantParams::default();
        let model = InnerModel::new(&params);
        let (phi, theta, p, q, r, tau) = (0.13, -0.07, 0.4, -0.3, 0.2, 11.0);
        let f = |x: &[f64; 8]| {
            let u = nalgebra::Vector4::new(tau - params.g, 0.0, 0.0, 0.0);
            let rates = nalgebra::Vector4::new(x[4], x[5], x[6], x[7]);
            model.nonlinearity(x[1], x[2], &rates, &u)
        };
        let x0 = [0.0, phi, theta, 0.0, 0.0, p, q, r];
        let j = jacobian(&model, (phi, theta), (p, q, r), tau);
        for col in 0..8 {
            let (mut plus, mut minus) = (x0, x0);
            plus[col] += 1e-6;
            minus[col] -= 1e-6;
            let column = (f(&plus) - f(&minus)) / 2e-6;
            for row in 0..4 {
                assert!(
                    (column[row] - j[(row, col)]).abs() < 1e-6,
                    "∂φ{row}/∂x{col}"
                );
            }
        }
    }

    #[test]
    fn bound_is_attained_at_the_envelope_corner() {
        // The thrust-tilt row dominates: |∂φ₁/∂(φ, θ)| = τ sin a cos a √2 at |φ| = |θ| = a with the
        // largest thrust, ≈ 4.05 at the defaults; the rate rows add √2·r_max on their own rows.
        let params = PlantParams::default();
        let envelope = Envelope::default();
        let b = bounds(&params, &envelope);
        let a = envelope.angle_max;
        let tilt = envelope.thrust_ratio_max * params.g * a.sin() * a.cos() * 2f64.sqrt();
        assert!(b.gamma_p >= envelope.safety_factor * tilt);
        assert!(b.gamma_p < envelope.safety_factor * (tilt + 2.0));
        assert!((b.worst_point[0].abs() - a).abs() < 1e-12);
        assert_eq!(b.worst_point[5], envelope.thrust_ratio_max);
        assert!(
            b.gamma_phi <= b.gamma_p + 1e-12,
            "B_τ⁻¹ shrinks the torque rows"
        );
    }
}
