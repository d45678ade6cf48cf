//! SPEC §4's design B for any system: where the faulty sensors read a block x₁ of states whose
//! derivative is a linear combination of the clean sensors, x₁ is dead-reckoned from the clean
//! sensors, starting at the faulty sensors' first reading (faults are absent at t = 0, SPEC §4),
//! and the adaptive observer runs on the rest of the state plus the filter ω, where the
//! matching equality can hold exactly.
//!
//! The condition, checked exactly (every failed part is named by [`Partition::find`]):
//!
//! 1. the faulty sensors read only the states x₁ = their columns' support, and C_f restricted to
//!    x₁ is square and invertible (x₁(0) = C_f1⁻¹ y_f(0));
//! 2. the x₁ rows of A lie in the row space of the clean sensors' C_c: A₁ = K C_c, so that
//!    ẋ₁ = K y_c exactly;
//! 3. the x₁ rows of B, E, M and f vanish (nothing else drives x₁).
//!
//! The octorotor's positions and angles (ẋ₁ = the rate sensors) are the case SPEC §4 writes
//! out; the flexible joint's motor angle (θ̇_m = ω_m) and a VTOL's pitch (θ̇ = q) are others.

use nalgebra::DMatrix;

use crate::system::System;

/// Relative tolerance of the exact checks (row space, vanishing rows, invertibility).
const TOL: f64 = 1e-9;

/// The partition of a system's states for design B.
#[derive(Debug, Clone, PartialEq)]
pub struct Partition {
    /// x₁: the dead-reckoned states (indices into the states), in the faulty sensors' order
    /// of their columns.
    pub dead_reckoned: Vec<usize>,
    /// x₂: the other states, in state order.
    pub rest: Vec<usize>,
    /// The clean sensors that see x₂ (indices into the clean sensors): with ω, the measured
    /// output of the observer on (x₂, ω).
    pub clean_used: Vec<usize>,
    /// K (|x₁| × p_c): ẋ₁ = K y_c.
    pub rate_map: DMatrix<f64>,
    /// C_f1⁻¹ (|x₁| × p_f): x₁(0) = C_f1⁻¹ y_f(0).
    pub faulty_inverse: DMatrix<f64>,
}

/// Why design B's structure does not apply (one sentence, naming the failed condition).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct NotPartitionable(pub String);

fn names(sys: &System, idx: &[usize]) -> String {
    idx.iter()
        .map(|&i| sys.states[i].as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

fn scale(m: &DMatrix<f64>) -> f64 {
    1.0 + m.amax()
}

impl Partition {
    /// Design B's partition of `sys`, or the condition that fails.
    pub fn find(sys: &System) -> Result<Self, NotPartitionable> {
        let n = sys.n();
        let cf = &sys.faulty.c;
        let pf = cf.nrows();
        if pf == 0 {
            return Err(NotPartitionable(
                "there are no faulty sensors: nothing to dead-reckon".into(),
            ));
        }
        let tol_cf = TOL * scale(cf);
        let support: Vec<usize> = (0..n)
            .filter(|&j| cf.column(j).iter().any(|v| v.abs() > tol_cf))
            .collect();
        if support.len() != pf {
            return Err(NotPartitionable(format!(
                "the {pf} faulty sensor(s) ({}) read {} state(s) ({}): design B needs C_f \
                 restricted to the states it reads to be square",
                sys.faulty.names.join(", "),
                support.len(),
                names(sys, &support)
            )));
        }
        let cf1 = DMatrix::from_fn(pf, pf, |i, j| cf[(i, support[j])]);
        let svd = cf1.clone().svd(false, false);
        let (smax, smin) = (svd.singular_values.max(), svd.singular_values.min());
        let Some(faulty_inverse) = (smin > TOL * smax)
            .then(|| cf1.clone().try_inverse())
            .flatten()
        else {
            return Err(NotPartitionable(format!(
                "C_f restricted to the states the faulty sensors read ({}) is singular: their \
                 readings do not determine those states",
                names(sys, &support)
            )));
        };
        let rows = |m: &DMatrix<f64>| DMatrix::from_fn(pf, m.ncols(), |i, j| m[(support[i], j)]);
        for (what, m) in [
            ("B", &sys.b),
            ("E (the actuator faults)", &sys.e),
            ("M", &sys.m),
        ] {
            let r = rows(m);
            if m.ncols() > 0 && r.amax() > TOL * scale(m) {
                let bad: Vec<usize> = (0..pf)
                    .filter(|&i| r.row(i).amax() > TOL * scale(m))
                    .map(|i| support[i])
                    .collect();
                return Err(NotPartitionable(format!(
                    "{what} drives {}, which the faulty sensors read: only a state whose \
                     derivative the clean sensors give can be dead-reckoned",
                    names(sys, &bad)
                )));
            }
        }
        let nonlinear = sys.nonlinear_rows();
        let bad: Vec<usize> = support
            .iter()
            .copied()
            .filter(|i| nonlinear.contains(i))
            .collect();
        if !bad.is_empty() {
            return Err(NotPartitionable(format!(
                "f has a non-zero row for {}, which the faulty sensors read: only a state whose \
                 derivative the clean sensors give can be dead-reckoned",
                names(sys, &bad)
            )));
        }
        let a1 = rows(&sys.a);
        let cc = &sys.clean.c;
        let rate_map = if cc.nrows() == 0 {
            DMatrix::zeros(pf, 0)
        } else {
            let pinv = cc
                .clone()
                .pseudo_inverse(1e-12 * scale(cc))
                .map_err(|e| NotPartitionable(format!("C_c has no pseudo-inverse: {e}")))?;
            &a1 * pinv
        };
        let residual = &a1 - &rate_map * cc;
        let tol_a = TOL * scale(&sys.a) * scale(&rate_map);
        let bad: Vec<usize> = (0..pf)
            .filter(|&i| residual.row(i).amax() > tol_a)
            .map(|i| support[i])
            .collect();
        if !bad.is_empty() {
            return Err(NotPartitionable(format!(
                "the derivative of {} (its row of A) is not a combination of the clean \
                 sensors ({}): it cannot be dead-reckoned from them",
                names(sys, &bad),
                sys.clean.names.join(", ")
            )));
        }
        let rest: Vec<usize> = (0..n).filter(|j| !support.contains(j)).collect();
        let tol_c = TOL * scale(cc);
        let clean_used: Vec<usize> = (0..cc.nrows())
            .filter(|&i| rest.iter().any(|&j| cc[(i, j)].abs() > tol_c))
            .collect();
        Ok(Self {
            dead_reckoned: support,
            rest,
            clean_used,
            rate_map,
            faulty_inverse,
        })
    }

    /// One sentence for reports: what is dead-reckoned from what.
    pub fn describe(&self, sys: &System) -> String {
        let terms: Vec<String> = self
            .dead_reckoned
            .iter()
            .enumerate()
            .map(|(i, &s)| {
                let parts: Vec<String> = (0..self.rate_map.ncols())
                    .filter(|&k| self.rate_map[(i, k)].abs() > TOL)
                    .map(|k| {
                        let c = self.rate_map[(i, k)];
                        if (c - 1.0).abs() <= TOL {
                            sys.clean.names[k].clone()
                        } else {
                            format!("{c} {}", sys.clean.names[k])
                        }
                    })
                    .collect();
                format!(
                    "d({})/dt = {}",
                    sys.states[s],
                    if parts.is_empty() {
                        "0".to_string()
                    } else {
                        parts.join(" + ")
                    }
                )
            })
            .collect();
        format!(
            "{} dead-reckoned from the clean sensors ({}), starting at the faulty sensors' \
             first reading (faults absent at t = 0); the observer runs on ({}) and the filter, \
             measured by {}",
            names(sys, &self.dead_reckoned),
            terms.join(", "),
            names(sys, &self.rest),
            self.clean_used
                .iter()
                .map(|&i| sys.clean.names[i].as_str())
                .chain(std::iter::once("ω"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const JOINT: &str = r#"
name = "flexible_joint"
states = ["theta_m", "omega_m", "theta_l", "omega_l"]
inputs = ["u"]
A = [[0, 1, 0, 0], [-48.6, -1.25, 48.6, 0], [0, 0, 0, 1], [19.5, 0, -19.5, 0]]
B = [[0], [21.6], [0], [0]]
f = ["0", "0", "0", "-3.33 * sin(theta_l)"]

[sensors]
clean = { names = ["omega_m", "theta_l"], C = [[0, 1, 0, 0], [0, 0, 1, 0]] }
faulty = { names = ["theta_m"], C = [[1, 0, 0, 0]] }

[faults]
actuator = "B"
"#;

    /// The flexible joint with its clean and faulty sensors replaced (TOML inline tables).
    fn joint_with_sensors(clean: &str, faulty: &str) -> System {
        let text = JOINT
            .replace(
                r#"clean = { names = ["omega_m", "theta_l"], C = [[0, 1, 0, 0], [0, 0, 1, 0]] }"#,
                &format!("clean = {clean}"),
            )
            .replace(
                r#"faulty = { names = ["theta_m"], C = [[1, 0, 0, 0]] }"#,
                &format!("faulty = {faulty}"),
            );
        System::from_toml_str(&text).unwrap()
    }

    #[test]
    fn the_flexible_joint_dead_reckons_its_motor_angle() {
        let sys = System::from_toml_str(JOINT).unwrap();
        let p = Partition::find(&sys).unwrap();
        assert_eq!(p.dead_reckoned, vec![0]);
        assert_eq!(p.rest, vec![1, 2, 3]);
        assert_eq!(p.clean_used, vec![0, 1]);
        // K = A₁ C_c⁺ (an SVD: exact to round-off).
        let k = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        assert!((&p.rate_map - k).amax() < 1e-15, "{}", p.rate_map);
        assert_eq!(p.faulty_inverse, DMatrix::from_element(1, 1, 1.0));
        assert!(p.describe(&sys).contains("d(theta_m)/dt = omega_m"));
    }

    #[test]
    fn each_failed_condition_is_named() {
        // θ_l faulty: its derivative ω_l is not measured.
        let sys = joint_with_sensors(
            r#"{ names = ["omega_m", "theta_m"], C = [[0, 1, 0, 0], [1, 0, 0, 0]] }"#,
            r#"{ names = ["theta_l"], C = [[0, 0, 1, 0]] }"#,
        );
        let e = Partition::find(&sys).unwrap_err().0;
        assert!(e.contains("derivative of theta_l"), "{e}");
        // ω_m faulty: B drives it.
        let sys = joint_with_sensors(
            r#"{ names = ["theta_m", "theta_l"], C = [[1, 0, 0, 0], [0, 0, 1, 0]] }"#,
            r#"{ names = ["omega_m"], C = [[0, 1, 0, 0]] }"#,
        );
        let e = Partition::find(&sys).unwrap_err().0;
        assert!(e.starts_with("B drives omega_m"), "{e}");
        // A faulty sensor reading two states.
        let sys = System::from_toml_str(&JOINT.replace(
            r#"faulty = { names = ["theta_m"], C = [[1, 0, 0, 0]] }"#,
            r#"faulty = { names = ["theta_m"], C = [[1, 0, 0.5, 0]] }"#,
        ))
        .unwrap();
        let e = Partition::find(&sys).unwrap_err().0;
        assert!(e.contains("read 2 state(s) (theta_m, theta_l)"), "{e}");
        // f on the faulty sensor's state.
        let sys = System::from_toml_str(&JOINT.replace(
            r#"f = ["0", "0", "0", "-3.33 * sin(theta_l)"]"#,
            r#"f = ["0.1 * sin(theta_m)", "0", "0", "-3.33 * sin(theta_l)"]"#,
        ))
        .unwrap();
        let e = Partition::find(&sys).unwrap_err().0;
        assert!(e.starts_with("f has a non-zero row for theta_m"), "{e}");
    }
}
