//! The fault-estimation observers of SPEC §4 (paper (4)–(11), corrected).
//!
//! Both designs share the innovation e_y = [y_rate − v̂; ω − ω̂] (the measured, fault-free signals of
//! the augmented system: the rate sensors and the filtered positions ω), the σ-modified fault law
//! f̂̇ = Γ (R e_y − Σ f̂) and f̂ = [f̂_a (u_z, τφ, τθ, τψ); f̂_s (z, φ, θ, ψ)]. Each design keeps its
//! 24 states in the observer block of the controller state, in its own layout.

use nalgebra::{SMatrix, SVector, Vector2, Vector4};

use crate::fixed_gains::FixedObserverGains;
use crate::gains::ObserverDesign;
#[cfg(feature = "std")]
use crate::gains::{GainsError, ObserverGains};
use crate::inner::{InnerModel, InnerState};

/// Number of observer states in the controller state vector (both designs).
pub const STATES: usize = 24;
/// Observer block of the controller state.
pub type ObserverState = SVector<f64, STATES>;

/// What an observer hands to the control law at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// x̂_p = [ẑ, φ̂, θ̂, ψ̂, ż̂, p̂, q̂, r̂].
    pub x_p: InnerState,
    /// f̂_a on (u_z, τφ, τθ, τψ).
    pub fa: Vector4<f64>,
    /// f̂_s on (z, φ, θ, ψ).
    pub fs: Vector4<f64>,
}

/// Signals held over a communication step (SPEC §9): the measurement and the applied input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObserverInputs {
    /// Measured (possibly faulty) z, φ, θ, ψ.
    pub y_pos: Vector4<f64>,
    /// Measured (fault-free) ż, p, q, r.
    pub y_rate: Vector4<f64>,
    /// Commanded u_p.
    pub u_p: Vector4<f64>,
    /// ζ = [q Ω_d; p Ω_d].
    pub zeta: Vector2<f64>,
}

/// An observer with its gains resolved to fixed-size matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Observer {
    design: ObserverDesign,
    model: InnerModel,
    a_f: f64,
    /// L with rows in the augmented order [position (4), velocity (4), ω̂ (4)]. Design B's L acts on
    /// [v̂; ω̂] only, so its 8 rows sit in rows 4..12 and the position rows stay zero.
    l: SMatrix<f64, 12, 8>,
    r: SMatrix<f64, 8, 8>,
    gamma: SVector<f64, 8>,
    sigma: SVector<f64, 8>,
}

impl Observer {
    /// Resolves the gains of `design`; Γ and Σ are scaled by the tunables, A_f = `a_f` I4.
    #[cfg(feature = "std")]
    pub fn new(
        design: ObserverDesign,
        model: InnerModel,
        gains: &ObserverGains,
        a_f: f64,
        gamma_scale: f64,
        sigma_scale: f64,
    ) -> Result<Self, GainsError> {
        let gains = gains.fixed(design)?;
        Ok(Self::from_fixed(
            design,
            model,
            &gains,
            a_f,
            gamma_scale,
            sigma_scale,
        ))
    }

    /// The observer of `design` on gains already in fixed-size form (no allocation, no
    /// failure); Γ and Σ are scaled by the tunables, A_f = `a_f` I4.
    pub fn from_fixed(
        design: ObserverDesign,
        model: InnerModel,
        gains: &FixedObserverGains,
        a_f: f64,
        gamma_scale: f64,
        sigma_scale: f64,
    ) -> Self {
        Self {
            design,
            model,
            a_f,
            l: gains.l,
            r: gains.r,
            gamma: gains.gamma * gamma_scale,
            sigma: gains.sigma * sigma_scale,
        }
    }

    pub fn design(&self) -> ObserverDesign {
        self.design
    }

    /// L's velocity rows (G_p L = B_τ⁻¹ L_v is what drives δ̇ besides u_n).
    pub fn velocity_gain(&self) -> SMatrix<f64, 4, 8> {
        self.l.fixed_view::<4, 8>(4, 0).into_owned()
    }

    /// Starts the observer from the first measurement (SPEC §4: faults are absent at t = 0).
    pub fn initialise(&self, inputs: &ObserverInputs) -> ObserverState {
        let mut s = ObserverState::zeros();
        match self.design {
            ObserverDesign::Partitioned => {
                // [x̂₁, v̂, ω, ω̂, f̂]
                s.fixed_rows_mut::<4>(0).copy_from(&inputs.y_pos);
                s.fixed_rows_mut::<4>(4).copy_from(&inputs.y_rate);
                s.fixed_rows_mut::<4>(8).copy_from(&inputs.y_pos);
                s.fixed_rows_mut::<4>(12).copy_from(&inputs.y_pos);
            }
            ObserverDesign::Augmented => {
                // [x̂_p (8), ω̂, ω, f̂]
                s.fixed_rows_mut::<4>(0).copy_from(&inputs.y_pos);
                s.fixed_rows_mut::<4>(4).copy_from(&inputs.y_rate);
                s.fixed_rows_mut::<4>(8).copy_from(&inputs.y_pos);
                s.fixed_rows_mut::<4>(12).copy_from(&inputs.y_pos);
            }
        }
        s
    }

    /// The estimate held in the observer state.
    pub fn estimate(&self, s: &ObserverState) -> Estimate {
        Estimate {
            x_p: s.fixed_rows::<8>(0).into_owned(),
            fa: s.fixed_rows::<4>(16).into_owned(),
            fs: s.fixed_rows::<4>(20).into_owned(),
        }
    }

    /// The velocity-row nonlinearity as the observer evaluates it; the sliding variable's integrand
    /// uses this same value (SPEC §6). Design B: dead-reckoned angles, measured rates, commanded u_p
    /// (SPEC §4). Design A: the estimated state, as in (7).
    pub fn nonlinearity(&self, s: &ObserverState, inputs: &ObserverInputs) -> Vector4<f64> {
        let rates = match self.design {
            ObserverDesign::Partitioned => inputs.y_rate,
            ObserverDesign::Augmented => s.fixed_rows::<4>(4).into_owned(),
        };
        self.model.nonlinearity(s[1], s[2], &rates, &inputs.u_p)
    }

    /// e_y = [y_rate − v̂; ω − ω̂].
    fn innovation(&self, s: &ObserverState, inputs: &ObserverInputs) -> SVector<f64, 8> {
        let (omega, omega_hat) = match self.design {
            ObserverDesign::Partitioned => (8, 12),
            ObserverDesign::Augmented => (12, 8),
        };
        let mut e = SVector::<f64, 8>::zeros();
        e.fixed_rows_mut::<4>(0)
            .copy_from(&(inputs.y_rate - s.fixed_rows::<4>(4)));
        e.fixed_rows_mut::<4>(4)
            .copy_from(&(s.fixed_rows::<4>(omega) - s.fixed_rows::<4>(omega_hat)));
        e
    }

    /// Time derivative of the observer state with the inputs held.
    pub fn derivative(&self, s: &ObserverState, inputs: &ObserverInputs) -> ObserverState {
        let e_y = self.innovation(s, inputs);
        let correction = self.l * e_y;
        let fa = s.fixed_rows::<4>(16);
        let fs = s.fixed_rows::<4>(20);
        let position = s.fixed_rows::<4>(0);
        let velocity = s.fixed_rows::<4>(4);
        let accel = self.model.b_tau.component_mul(&(inputs.u_p + fa))
            + self.nonlinearity(s, inputs)
            + self.model.gyroscopic(&inputs.zeta)
            + correction.fixed_rows::<4>(4);
        let mut ds = ObserverState::zeros();
        match self.design {
            ObserverDesign::Partitioned => {
                // x̂̇₁ = y_rate: positions dead-reckoned from the clean rate sensors.
                ds.fixed_rows_mut::<4>(0).copy_from(&inputs.y_rate);
                ds.fixed_rows_mut::<4>(4).copy_from(&accel);
                // ω̇ = −A_f (ω − y_pos): the filter (4) on the measured, possibly faulty, positions.
                let omega = s.fixed_rows::<4>(8);
                ds.fixed_rows_mut::<4>(8)
                    .copy_from(&((inputs.y_pos - omega) * self.a_f));
                // ω̂̇ = −A_f ω̂ + A_f (x̂₁ + f̂_s) + L_ω e_y
                let omega_hat = s.fixed_rows::<4>(12);
                let d_omega_hat =
                    (position + fs - omega_hat) * self.a_f + correction.fixed_rows::<4>(8);
                ds.fixed_rows_mut::<4>(12).copy_from(&d_omega_hat);
            }
            ObserverDesign::Augmented => {
                // (7) on the augmented state [x_p; ω]: ẋ̂_pos = v̂ + L_pos e_y.
                ds.fixed_rows_mut::<4>(0)
                    .copy_from(&(velocity + correction.fixed_rows::<4>(0)));
                ds.fixed_rows_mut::<4>(4).copy_from(&accel);
                // ω̂̇ = A_f C_pos x̂_p − A_f ω̂ + A_f f̂_s + L_ω e_y
                let omega_hat = s.fixed_rows::<4>(8);
                let d_omega_hat =
                    (position + fs - omega_hat) * self.a_f + correction.fixed_rows::<4>(8);
                ds.fixed_rows_mut::<4>(8).copy_from(&d_omega_hat);
                let omega = s.fixed_rows::<4>(12);
                ds.fixed_rows_mut::<4>(12)
                    .copy_from(&((inputs.y_pos - omega) * self.a_f));
            }
        }
        let f_hat = s.fixed_rows::<8>(16);
        let df = (self.r * e_y - self.sigma.component_mul(&f_hat)).component_mul(&self.gamma);
        ds.fixed_rows_mut::<8>(16).copy_from(&df);
        ds
    }

    /// The linear error dynamics of the estimator, [[A − L C, E], [−Γ R C, −Γ Σ]], whose spectral
    /// radius times the step must sit inside RK4's stability region (SPEC §4).
    #[cfg(feature = "std")]
    pub fn error_dynamics(&self) -> nalgebra::DMatrix<f64> {
        let af = self.a_f;
        let b = self.model.b_tau;
        let n = self.design.observer_states();
        // A, E, C of the estimated subsystem: design B on [v, ω]; design A on [x_p, ω].
        let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
        let mut e = nalgebra::DMatrix::<f64>::zeros(n, 8);
        let mut c = nalgebra::DMatrix::<f64>::zeros(8, n);
        match self.design {
            ObserverDesign::Partitioned => {
                for i in 0..4 {
                    a[(i + 4, i + 4)] = -af;
                    e[(i, i)] = b[i];
                    e[(i + 4, i + 4)] = af;
                }
                c.fill_with_identity();
            }
            ObserverDesign::Augmented => {
                for i in 0..4 {
                    a[(i, i + 4)] = 1.0;
                    a[(i + 8, i)] = af;
                    a[(i + 8, i + 8)] = -af;
                    e[(i + 4, i)] = b[i];
                    e[(i + 8, i + 4)] = af;
                    c[(i, i + 4)] = 1.0;
                    c[(i + 4, i + 8)] = 1.0;
                }
            }
        }
        let first_row = 12 - n; // design B's L lives in rows 4..12
        let l = self.l.view((first_row, 0), (n, 8)).clone_owned();
        let r = nalgebra::DMatrix::from_fn(8, 8, |i, j| self.r[(i, j)]);
        let gamma = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(
            self.gamma.as_slice(),
        ));
        let sigma = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(
            self.sigma.as_slice(),
        ));
        let mut m = nalgebra::DMatrix::<f64>::zeros(n + 8, n + 8);
        m.view_mut((0, 0), (n, n)).copy_from(&(&a - &l * &c));
        m.view_mut((0, n), (n, 8)).copy_from(&e);
        m.view_mut((n, 0), (8, n)).copy_from(&(-(&gamma * &r * &c)));
        m.view_mut((n, n), (8, 8)).copy_from(&(-(&gamma * &sigma)));
        m
    }
}
