//! The linear parts of the design models, as dynamic matrices (sizes differ between designs).
//!
//! Design A (`augmented`, the paper's structure): state [x_p (8); ω (4)], ω̇ = −A_f ω + A_f (C_pos x_p
//! + f_s), measured C = [rate rows of x_p; ω], faults f = [f_a (4); f_s (4)]:
//!
//! ```text
//! A = [[A_p, 0], [A_f C_pos, −A_f]],  E = [[B_p, 0], [0, A_f]],  C = [[0 I4 0], [0 0 I4]]
//! ```
//!
//! Design A is built for any plant by [`ObserverSystem::augmented`]; the octorotor's is one
//! instance of it (and `synth design --system` builds every other one).
//!
//! Design B (`partitioned`): the error system of the (rates, ω) subsystem once positions are
//! dead-reckoned: A_r = blkdiag(0₄, −A_f), E_r = blkdiag(B_τ, A_f), C_r = I₈ (SPEC §4). Built
//! for any plant whose faulty sensors read a dead-reckonable block x₁ by
//! [`ObserverSystem::partitioned`] (the condition: `lipsys::partition`); the octorotor's is one
//! instance of it.

use ftc::ObserverDesign;
use ftc::inner::InnerModel;
use nalgebra::DMatrix;
use octorotor::PlantParams;

/// The matrices of one observer design.
#[derive(Debug, Clone, PartialEq)]
pub struct ObserverSystem {
    pub design: ObserverDesign,
    /// State matrix (n × n).
    pub a: DMatrix<f64>,
    /// Fault input matrix (n × q): the actuator channels, then the faulty sensors' channels.
    pub e: DMatrix<f64>,
    /// Measured output matrix (p × n).
    pub c: DMatrix<f64>,
    /// Disturbance input (n × d).
    pub m: DMatrix<f64>,
    /// Where the Lipschitz nonlinearity enters (n × h).
    pub h: DMatrix<f64>,
    /// Names of the fault channels (E's columns), for reports.
    pub channels: Vec<String>,
    /// S (k × n): the directions the Lipschitz bound is measured against, ‖Δφ‖ ≤ γ ‖S e‖;
    /// the LMI's (1,1) block carries Sᵀ S. I for the octorotor (SPEC §5's +I).
    pub s: DMatrix<f64>,
    /// Impose the matching equality Eᵀ P₁ = R₁ C in design A (a system file where `synth
    /// analyze` finds no invariant zero on or right of the imaginary axis); the octorotor's
    /// design A never can (its zeros at s = 0).
    pub exact_matching: bool,
}

/// A plant in the paper's form (1)–(3) as the observer design sees it: ẋ = A x + H φ + B u +
/// E f_a + M ζ, clean outputs C_c x, faulty outputs C_f x + f_s.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultyPlant<'a> {
    pub a: &'a DMatrix<f64>,
    pub e: &'a DMatrix<f64>,
    pub c_clean: &'a DMatrix<f64>,
    pub c_faulty: &'a DMatrix<f64>,
    pub m: &'a DMatrix<f64>,
    pub h: &'a DMatrix<f64>,
    pub channels: Vec<String>,
    /// S over the plant's states (k × n), or `None` for I over the augmented state.
    pub s: Option<&'a DMatrix<f64>>,
}

/// Names of the octorotor's eight fault channels, in the order of E's columns.
pub const FAULT_CHANNELS: [&str; 8] = [
    "actuator u_z",
    "actuator τφ",
    "actuator τθ",
    "actuator τψ",
    "sensor z",
    "sensor φ",
    "sensor θ",
    "sensor ψ",
];

/// H of an f that enters `rows` (one column per row, f = H φ); `selection(n, cols)ᵀ` is the
/// S of the columns.
pub fn selection(n: usize, rows: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(n, rows.len(), |i, j| if rows[j] == i { 1.0 } else { 0.0 })
}

impl ObserverSystem {
    /// Design A's structure for any plant (SPEC §4, paper (4)–(6)): the faulty sensors
    /// filtered, ω̇ = −A_f ω + A_f (C_f x + f_s), A_f = a_f I; the measured output is the clean
    /// sensors and ω; the faults f = [f_a; f_s]:
    ///
    /// ```text
    /// A = [[A, 0], [A_f C_f, −A_f]],  E = [[E_a, 0], [0, A_f]],  C = [[C_c, 0], [0, I]]
    /// M = [M; 0],  H = [H; 0]
    /// ```
    pub fn augmented(plant: &FaultyPlant<'_>, a_f: f64) -> Self {
        let n = plant.a.nrows();
        let pf = plant.c_faulty.nrows();
        let pc = plant.c_clean.nrows();
        let qa = plant.e.ncols();
        let na = n + pf;
        let mut a = DMatrix::zeros(na, na);
        a.view_mut((0, 0), (n, n)).copy_from(plant.a);
        a.view_mut((n, 0), (pf, n))
            .copy_from(&(plant.c_faulty * a_f));
        let mut e = DMatrix::zeros(na, qa + pf);
        e.view_mut((0, 0), (n, qa)).copy_from(plant.e);
        let mut c = DMatrix::zeros(pc + pf, na);
        c.view_mut((0, 0), (pc, n)).copy_from(plant.c_clean);
        for i in 0..pf {
            a[(n + i, n + i)] = -a_f;
            e[(n + i, qa + i)] = a_f;
            c[(pc + i, n + i)] = 1.0;
        }
        let mut m = DMatrix::zeros(na, plant.m.ncols());
        m.view_mut((0, 0), (n, plant.m.ncols())).copy_from(plant.m);
        let mut h = DMatrix::zeros(na, plant.h.ncols());
        h.view_mut((0, 0), (n, plant.h.ncols())).copy_from(plant.h);
        let s = match plant.s {
            None => DMatrix::identity(na, na),
            Some(s) => {
                let mut wide = DMatrix::zeros(s.nrows(), na);
                wide.view_mut((0, 0), (s.nrows(), n)).copy_from(s);
                wide
            }
        };
        Self {
            s,
            design: ObserverDesign::Augmented,
            a,
            e,
            c,
            m,
            h,
            channels: plant.channels.clone(),
            exact_matching: false,
        }
    }

    /// Design B's structure for any plant (SPEC §4): x₁ (the states the faulty sensors read)
    /// dead-reckoned exactly from the clean sensors, so e₁ = 0 and the observer's error system
    /// is that of (x₂, ω), x₂ = the states `rest`:
    ///
    /// ```text
    /// A_r = [[A₂₂, 0], [0, −A_f]],  E_r = [[E₂, 0], [0, A_f]],  C_r = [[C_c2, 0], [0, I]]
    /// M_r = [M₂; 0],  H_r = [H₂; 0],  S_r = S restricted to x₂ (I over (x₂, ω) for `None`)
    /// ```
    ///
    /// with ₂ the rows (and for A, C_c and S the columns) of x₂, and C_c2 only the clean sensors
    /// `clean_used` (those that see x₂). x₁ enters x₂'s and ω's dynamics as a known signal
    /// (A₂₁ x₁, A_f C_f1 x₁), which the error system does not see. The matching equality
    /// E_rᵀ P₁ = R₁ C_r is imposed where `synth analyze` finds it possible (the octorotor:
    /// C_r = I₈, always).
    pub fn partitioned(
        plant: &FaultyPlant<'_>,
        rest: &[usize],
        clean_used: &[usize],
        a_f: f64,
    ) -> Self {
        let pf = plant.c_faulty.nrows();
        let qa = plant.e.ncols();
        let nr = rest.len();
        let na = nr + pf;
        let mut a = DMatrix::zeros(na, na);
        for (i, &si) in rest.iter().enumerate() {
            for (j, &sj) in rest.iter().enumerate() {
                a[(i, j)] = plant.a[(si, sj)];
            }
        }
        let mut e = DMatrix::zeros(na, qa + pf);
        for (i, &si) in rest.iter().enumerate() {
            for j in 0..qa {
                e[(i, j)] = plant.e[(si, j)];
            }
        }
        let pu = clean_used.len();
        let mut c = DMatrix::zeros(pu + pf, na);
        for (k, &ck) in clean_used.iter().enumerate() {
            for (j, &sj) in rest.iter().enumerate() {
                c[(k, j)] = plant.c_clean[(ck, sj)];
            }
        }
        for i in 0..pf {
            a[(nr + i, nr + i)] = -a_f;
            e[(nr + i, qa + i)] = a_f;
            c[(pu + i, nr + i)] = 1.0;
        }
        let rows = |m: &DMatrix<f64>| {
            let mut out = DMatrix::zeros(na, m.ncols());
            for (i, &si) in rest.iter().enumerate() {
                out.row_mut(i).copy_from(&m.row(si));
            }
            out
        };
        let s = match plant.s {
            None => DMatrix::identity(na, na),
            Some(s) => {
                // The bound's directions on x₂ (e₁ = 0); a row that measured x₁ only is dropped.
                let kept: Vec<usize> = (0..s.nrows())
                    .filter(|&k| rest.iter().any(|&j| s[(k, j)] != 0.0))
                    .collect();
                DMatrix::from_fn(kept.len(), na, |k, j| {
                    if j < nr { s[(kept[k], rest[j])] } else { 0.0 }
                })
            }
        };
        Self {
            s,
            design: ObserverDesign::Partitioned,
            a,
            e,
            c,
            m: rows(plant.m),
            h: rows(plant.h),
            channels: plant.channels.clone(),
            exact_matching: true,
        }
    }

    pub fn new(design: ObserverDesign, params: &PlantParams, a_f: f64) -> Self {
        // The inner loop of SPEC §3 as a faulty plant: the rate sensors clean, the position
        // and angle sensors faulty (N_s = [I4; 0]), E_p = B_p.
        let ctl = ControlSystem::new(params);
        let channels: Vec<String> = FAULT_CHANNELS.iter().map(|c| c.to_string()).collect();
        let c_faulty = DMatrix::from_fn(4, 8, |i, j| if j == i { 1.0 } else { 0.0 });
        let c_clean = DMatrix::from_fn(4, 8, |i, j| if j == 4 + i { 1.0 } else { 0.0 });
        let plant = FaultyPlant {
            a: &ctl.a_p,
            e: &ctl.b_p,
            c_clean: &c_clean,
            c_faulty: &c_faulty,
            m: &ctl.m_p,
            h: &ctl.h,
            channels,
            s: None,
        };
        match design {
            // Positions and angles dead-reckoned from the rates (ż, p, q, r = clean sensors 1–4).
            ObserverDesign::Partitioned => {
                Self::partitioned(&plant, &[4, 5, 6, 7], &[0, 1, 2, 3], a_f)
            }
            ObserverDesign::Augmented => Self::augmented(&plant, a_f),
        }
    }

    pub fn states(&self) -> usize {
        self.a.nrows()
    }
}

/// The design model of the control law: A_p, B_p, M_p, H (where f enters) and S (the
/// directions its Lipschitz bound is measured against; I for the octorotor).
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSystem {
    pub a_p: DMatrix<f64>,
    pub b_p: DMatrix<f64>,
    pub m_p: DMatrix<f64>,
    pub h: DMatrix<f64>,
    pub s: DMatrix<f64>,
}

impl ControlSystem {
    /// The octorotor's inner loop (SPEC §3): H = [0; I4].
    pub fn new(params: &PlantParams) -> Self {
        let model = InnerModel::new(params);
        let (a, b, m) = (InnerModel::a_p(), model.b_p(), model.m_p());
        Self {
            a_p: DMatrix::from_fn(8, 8, |i, j| a[(i, j)]),
            b_p: DMatrix::from_fn(8, 4, |i, j| b[(i, j)]),
            m_p: DMatrix::from_fn(8, 2, |i, j| m[(i, j)]),
            h: selection(8, &[4, 5, 6, 7]),
            s: DMatrix::identity(8, 8),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_b_is_the_error_system_of_design_a_on_rates_and_omega() {
        // Deleting the position states of design A (which B reconstructs exactly) leaves B's
        // matrices, up to the position→ω coupling that dead reckoning cancels.
        let p = PlantParams::default();
        let a = ObserverSystem::new(ObserverDesign::Augmented, &p, 10.0);
        let b = ObserverSystem::new(ObserverDesign::Partitioned, &p, 10.0);
        let keep: Vec<usize> = (4..12).collect();
        let sub = |m: &DMatrix<f64>| DMatrix::from_fn(8, m.ncols(), |i, j| m[(keep[i], j)]);
        let a_rates = DMatrix::from_fn(8, 8, |i, j| a.a[(keep[i], keep[j])]);
        assert_eq!(a_rates, b.a);
        assert_eq!(sub(&a.e), b.e);
        assert_eq!(sub(&a.m), b.m);
    }

    #[test]
    fn design_b_of_the_octorotor_is_the_general_construction_of_spec_4() {
        // SPEC §4's design B written out by hand, as it was before the general builder.
        let p = PlantParams::default();
        let a_f = 10.0;
        let sys = ObserverSystem::new(ObserverDesign::Partitioned, &p, a_f);
        let model = InnerModel::new(&p);
        let mut a = DMatrix::zeros(8, 8);
        let mut e = DMatrix::zeros(8, 8);
        let mut m = DMatrix::zeros(8, 2);
        let mut h = DMatrix::zeros(8, 4);
        for i in 0..4 {
            a[(4 + i, 4 + i)] = -a_f;
            e[(i, i)] = model.b_tau[i];
            e[(4 + i, 4 + i)] = a_f;
            h[(i, i)] = 1.0;
        }
        m[(1, 0)] = -model.c.c2;
        m[(2, 1)] = -model.c.c5;
        assert_eq!(sys.a, a);
        assert_eq!(sys.e, e);
        assert_eq!(sys.c, DMatrix::<f64>::identity(8, 8));
        assert_eq!(sys.m, m);
        assert_eq!(sys.h, h);
        assert_eq!(sys.s, DMatrix::<f64>::identity(8, 8));
        assert!(sys.exact_matching);
    }

    #[test]
    fn design_a_of_the_octorotor_is_the_general_construction_of_spec_4() {
        // The matrices written out by hand, as they were before the general builder.
        let p = PlantParams::default();
        let a_f = 10.0;
        let sys = ObserverSystem::new(ObserverDesign::Augmented, &p, a_f);
        let model = InnerModel::new(&p);
        let mut a = DMatrix::zeros(12, 12);
        let mut e = DMatrix::zeros(12, 8);
        let mut c = DMatrix::zeros(8, 12);
        let mut h = DMatrix::zeros(12, 4);
        for i in 0..4 {
            a[(i, 4 + i)] = 1.0;
            a[(8 + i, i)] = a_f;
            a[(8 + i, 8 + i)] = -a_f;
            e[(4 + i, i)] = model.b_tau[i];
            e[(8 + i, 4 + i)] = a_f;
            c[(i, 4 + i)] = 1.0;
            c[(4 + i, 8 + i)] = 1.0;
            h[(4 + i, i)] = 1.0;
        }
        assert_eq!(sys.a, a);
        assert_eq!(sys.e, e);
        assert_eq!(sys.c, c);
        assert_eq!(sys.h, h);
        assert_eq!(sys.m[(5, 0)], -model.c.c2);
        assert_eq!(sys.m[(6, 1)], -model.c.c5);
        assert_eq!(sys.m.iter().filter(|v| **v != 0.0).count(), 2);
    }
}
