//! Equilibria: the input u_ff that holds a setpoint x_r (A x_r + B u_ff + f(x_r, u_ff) = 0),
//! and, for convenience, the equilibrium with some states fixed and the others free.
//!
//! Both are Gauss–Newton iterations on the residual r = A x + B u + f(x, u) with the Jacobian
//! [A + ∂f/∂x, B + ∂f/∂u] restricted to the unknowns (least squares where there are more
//! unknowns than equations); an iteration that does not bring the residual to round-off is an
//! error naming the state rows that stay non-zero.

use nalgebra::{DMatrix, DVector};

use crate::system::System;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    #[error(
        "the setpoint is not an equilibrium the inputs can hold: at the best input the state derivatives stay {rows} (the inputs reach only the range of B); choose a setpoint with these rows at rest, e.g. with `equilibrium`"
    )]
    NotHeld { rows: String },
    #[error("setpoint `{name}` = {value} is not finite")]
    NonFinite { name: String, value: f64 },
    #[error(
        "the setpoint is beyond what f64 represents: at it, d({state})/dt = A x_r + B u + f(x_r, u) is not finite"
    )]
    Overflow { state: String },
    #[error("setpoint has {found} entries, expected {expected} (one per state)")]
    Length { found: usize, expected: usize },
}

fn residual(sys: &System, x: &[f64], u: &[f64]) -> DVector<f64> {
    let fx = sys.f(x, u);
    &sys.a * DVector::from_column_slice(x)
        + &sys.b * DVector::from_column_slice(u)
        + DVector::from_column_slice(&fx)
}

fn tolerance(sys: &System, x: &[f64]) -> f64 {
    let scale = (&sys.a * DVector::from_column_slice(x)).amax() + sys.b.amax() + 1.0;
    1e-9 * scale
}

fn describe(sys: &System, r: &DVector<f64>, tol: f64) -> String {
    r.iter()
        .enumerate()
        .filter(|(_, v)| v.abs() > tol)
        .map(|(i, v)| format!("d({})/dt = {v:.6}", sys.states[i]))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A setpoint near f64::MAX overflows A x (the tolerance is then infinite, the residual NaN,
/// and no comparison with the tolerance fails): that is no equilibrium, and u would be NaN
/// (docs/reliability.md, F16). The state named is the first row whose derivative is not
/// finite, else the largest entry of `x`.
fn overflow(
    sys: &System,
    x: &[f64],
    u: &[f64],
    r: &DVector<f64>,
    tol: f64,
) -> Result<(), EquilibriumError> {
    let row = r.iter().position(|v| !v.is_finite());
    if row.is_none() && tol.is_finite() && u.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    let largest = (0..x.len())
        .max_by(|&i, &k| x[i].abs().total_cmp(&x[k].abs()))
        .unwrap_or(0);
    Err(EquilibriumError::Overflow {
        state: sys.states[row.unwrap_or(largest)].clone(),
    })
}

/// u_ff with A x_r + B u_ff + f(x_r, u_ff) = 0.
pub fn feed_forward(sys: &System, x_r: &[f64]) -> Result<Vec<f64>, EquilibriumError> {
    if x_r.len() != sys.n() {
        return Err(EquilibriumError::Length {
            found: x_r.len(),
            expected: sys.n(),
        });
    }
    if let Some(i) = x_r.iter().position(|v| !v.is_finite()) {
        return Err(EquilibriumError::NonFinite {
            name: sys.states[i].clone(),
            value: x_r[i],
        });
    }
    let m = sys.m();
    let mut u = vec![0.0; m];
    let tol = tolerance(sys, x_r);
    for _ in 0..50 {
        let r = residual(sys, x_r, &u);
        if r.amax() <= tol || m == 0 {
            break;
        }
        let j = &sys.b + sys.input_jacobian(x_r, &u);
        let Ok(pinv) = j.pseudo_inverse(1e-12) else {
            break;
        };
        let du = pinv * r;
        for (ui, d) in u.iter_mut().zip(du.iter()) {
            *ui -= d;
        }
        if du.amax() <= 1e-15 * (1.0 + u.iter().fold(0.0f64, |a, b| a.max(b.abs()))) {
            break;
        }
    }
    let r = residual(sys, x_r, &u);
    overflow(sys, x_r, &u, &r, tol)?;
    if r.amax() > tol {
        return Err(EquilibriumError::NotHeld {
            rows: describe(sys, &r, tol),
        });
    }
    Ok(u)
}

/// The equilibrium (x, u) with the states in `fixed` at the given values and the others free,
/// starting the free ones from `guess` (n entries).
pub fn equilibrium(
    sys: &System,
    fixed: &[(usize, f64)],
    guess: &[f64],
) -> Result<(Vec<f64>, Vec<f64>), EquilibriumError> {
    let (n, m) = (sys.n(), sys.m());
    let mut x = guess.to_vec();
    for &(i, v) in fixed {
        x[i] = v;
    }
    let free: Vec<usize> = (0..n)
        .filter(|i| !fixed.iter().any(|(k, _)| k == i))
        .collect();
    let mut u = vec![0.0; m];
    for _ in 0..100 {
        let r = residual(sys, &x, &u);
        if r.amax() <= tolerance(sys, &x) {
            break;
        }
        let jx = &sys.a + sys.jacobian(&x, &u);
        let ju = &sys.b + sys.input_jacobian(&x, &u);
        let j = DMatrix::from_fn(n, free.len() + m, |i, k| {
            if k < free.len() {
                jx[(i, free[k])]
            } else {
                ju[(i, k - free.len())]
            }
        });
        let Ok(pinv) = j.pseudo_inverse(1e-12) else {
            break;
        };
        let dz = pinv * r;
        for (k, &i) in free.iter().enumerate() {
            x[i] -= dz[k];
        }
        for k in 0..m {
            u[k] -= dz[free.len() + k];
        }
    }
    let r = residual(sys, &x, &u);
    let tol = tolerance(sys, &x);
    overflow(sys, &x, &u, &r, tol)?;
    if r.amax() > tol {
        return Err(EquilibriumError::NotHeld {
            rows: describe(sys, &r, tol),
        });
    }
    Ok((x, u))
}
