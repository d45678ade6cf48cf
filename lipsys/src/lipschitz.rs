//! The Lipschitz constant of the nonlinearity, honestly (issue 19).
//!
//! f enters the rows of H (the rows where f is not identically zero): f = H φ. The observer
//! LMI needs γ with ‖φ(x, u) − φ(x̂, u)‖ ≤ γ ‖x − x̂‖ over the box, and by the mean-value
//! theorem on a convex box γ = sup ‖∂φ/∂x‖₂ is one. Two ways to get it:
//!
//! - **Given** (`[lipschitz] gamma = …`): checked against ‖∂φ/∂x‖₂ at every point of a grid
//!   over the box (corners included); a violation is an error naming the point. A sampled
//!   check, labelled so.
//! - **Interval** (the default): every Jacobian entry is bounded over the box by outward-rounded
//!   interval arithmetic ([`crate::interval`]), |∂φ_i/∂x_j| ≤ M_ij, and γ = ‖M‖₂ — an upper
//!   bound, since ‖J v‖ ≤ ‖M |v|‖ for every J with |J_ij| ≤ M_ij. Unbounded variables are
//!   (−∞, ∞); where that leaves an entry unbounded the error names it and the variables to bound.
//!
//! When f is matched (H in the range of B), the controller LMI may also use the input form with
//! γ_input ≥ sup ‖B⁺ H ∂φ/∂x‖₂; it is bounded by ‖ |B⁺H| M ‖₂ and by ‖B⁺H‖₂ γ, whichever is
//! smaller (both are bounds), or given and checked like γ.

use nalgebra::DMatrix;

use crate::interval::{self, Interval};
use crate::system::System;

/// How γ was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Given in the file and checked at sampled points of the box (not a proof).
    GivenSampled,
    /// An upper bound by interval arithmetic on the Jacobian over the box.
    Interval,
    /// f is identically zero: γ = 0 exactly.
    Linear,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::GivenSampled => "given, checked at sampled points of the box",
            Method::Interval => "upper bound by interval arithmetic on the Jacobian over the box",
            Method::Linear => "f = 0: linear system",
        }
    }

    /// The short code written to the gains file.
    pub fn code(self) -> &'static str {
        match self {
            Method::GivenSampled => "given-sampled",
            Method::Interval => "interval",
            Method::Linear => "linear",
        }
    }

    pub fn from_code(code: &str) -> Option<Method> {
        [Method::GivenSampled, Method::Interval, Method::Linear]
            .into_iter()
            .find(|m| m.code() == code)
    }
}

/// γ, γ_input and how they were found.
#[derive(Debug, Clone, PartialEq)]
pub struct LipschitzBound {
    pub gamma: f64,
    /// For the input form of the controller LMI; `None` when f is not matched.
    pub gamma_input: Option<f64>,
    pub method: Method,
    /// Rows of H.
    pub rows: Vec<usize>,
    /// The states the bound is measured against (S: ‖Δφ‖ ≤ γ ‖S e‖): those the rows'
    /// Jacobian is not identically zero in, or every state with `columns = "all"`.
    pub columns: Vec<usize>,
    /// The largest ‖∂φ/∂x‖₂ seen at the sampled points (a lower estimate of the true sup).
    pub sampled_max: f64,
    pub samples: usize,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LipschitzError {
    #[error(
        "`lipschitz.gamma` = {gamma} is violated: ‖∂φ/∂x‖₂ = {norm} at {point}; raise gamma or shrink `lipschitz.box`"
    )]
    Violated {
        gamma: f64,
        norm: f64,
        point: String,
    },
    #[error("`lipschitz.gamma_input` = {gamma} is violated: ‖B⁺H ∂φ/∂x‖₂ = {norm} at {point}")]
    InputViolated {
        gamma: f64,
        norm: f64,
        point: String,
    },
    #[error(
        "`lipschitz.box`: ∂f[{row}]/∂{column} (= d({state})/dt by {column}) is unbounded over the box; bound {needs} in `lipschitz.box`"
    )]
    Unbounded {
        row: usize,
        state: String,
        column: String,
        needs: String,
    },
    #[error(
        "`lipschitz.box`: checking the given gamma needs bounds for {needs} (the Jacobian depends on them)"
    )]
    CheckNeedsBox { needs: String },
}

use crate::linalg::spectral_norm;

/// B⁺H (m × rows) when H lies in the range of B (f matched), else `None`.
pub fn matched_gain(sys: &System, rows: &[usize]) -> Option<DMatrix<f64>> {
    let (n, m) = (sys.n(), sys.m());
    if m == 0 {
        return None;
    }
    let h = DMatrix::from_fn(n, rows.len(), |i, j| if rows[j] == i { 1.0 } else { 0.0 });
    let pinv = sys.b.clone().pseudo_inverse(1e-12).ok()?;
    let g = &pinv * &h;
    let residual = &h - &sys.b * &g;
    (residual.amax() <= 1e-9 * (1.0 + h.amax())).then_some(g)
}

/// The states whose Jacobian column is not identically zero on the rows.
pub fn dependent_columns(sys: &System, rows: &[usize]) -> Vec<usize> {
    let n = sys.n();
    if sys.lipschitz.all_columns {
        return (0..n).collect();
    }
    let g = &sys.field.graph;
    (0..n)
        .filter(|&j| {
            rows.iter()
                .any(|&i| !g.is_zero(sys.field.jacobian_x[i * n + j]))
        })
        .collect()
}

/// The variables (in [x; u] order) the rows' Jacobian depends on.
fn jacobian_variables(sys: &System, rows: &[usize]) -> Vec<usize> {
    let n = sys.n();
    let g = &sys.field.graph;
    (0..n + sys.m())
        .filter(|&k| {
            rows.iter()
                .any(|&i| (0..n).any(|j| g.depends_on(sys.field.jacobian_x[i * n + j], k as u32)))
        })
        .collect()
}

fn point_text(sys: &System, vars: &[usize], values: &[f64]) -> String {
    let names = sys.variable_names();
    vars.iter()
        .map(|&k| format!("{} = {}", names[k], values[k]))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The largest ‖∂φ/∂x‖₂ (and ‖G ∂φ/∂x‖₂) over a grid of the box, with the worst points.
struct Sampled {
    max: f64,
    worst: Vec<f64>,
    max_input: f64,
    worst_input: Vec<f64>,
    count: usize,
}

fn sample(sys: &System, rows: &[usize], g: Option<&DMatrix<f64>>, vars: &[usize]) -> Sampled {
    let (n, m) = (sys.n(), sys.m());
    // At most ~2e5 points: fewer per dimension in many dimensions, never fewer than the corners.
    let k = vars.len().max(1);
    let per = (sys.lipschitz.samples as f64)
        .min((2e5f64).powf(1.0 / k as f64).floor())
        .max(2.0) as usize;
    let mut values = vec![0.0; n + m];
    let mut out = Sampled {
        max: 0.0,
        worst: values.clone(),
        max_input: 0.0,
        worst_input: values.clone(),
        count: 0,
    };
    let p = &sys.field.jacobian_program;
    let mut regs = vec![0.0; p.registers()];
    let mut jac = vec![0.0; n * n];
    let total = per.pow(vars.len() as u32);
    for index in 0..total {
        let mut rest = index;
        for &v in vars {
            let (lo, hi) = sys.lipschitz.bounds[v].expect("sampled variables are bounded");
            let i = rest % per;
            rest /= per;
            values[v] = lo + (hi - lo) * i as f64 / (per - 1) as f64;
        }
        p.eval(&values, &mut regs, &mut jac);
        let j = DMatrix::from_fn(rows.len(), n, |r, c| jac[rows[r] * n + c]);
        let norm = spectral_norm(&j);
        if norm > out.max {
            out.max = norm;
            out.worst.copy_from_slice(&values);
        }
        if let Some(g) = g {
            let norm = spectral_norm(&(g * &j));
            if norm > out.max_input {
                out.max_input = norm;
                out.worst_input.copy_from_slice(&values);
            }
        }
        out.count += 1;
    }
    out
}

/// γ (and γ_input) of `sys` by the method its `[lipschitz]` section asks for.
pub fn bound(sys: &System) -> Result<LipschitzBound, LipschitzError> {
    let rows = sys.nonlinear_rows();
    let columns = dependent_columns(sys, &rows);
    let g = matched_gain(sys, &rows);
    if rows.is_empty() {
        return Ok(LipschitzBound {
            gamma: 0.0,
            gamma_input: g.map(|_| 0.0),
            method: Method::Linear,
            columns,
            rows,
            sampled_max: 0.0,
            samples: 0,
        });
    }
    let vars = jacobian_variables(sys, &rows);
    let names = sys.variable_names();
    let spec = &sys.lipschitz;
    if let Some(gamma) = spec.gamma {
        let missing: Vec<&str> = vars
            .iter()
            .filter(|&&k| spec.bounds[k].is_none())
            .map(|&k| names[k])
            .collect();
        if !missing.is_empty() {
            return Err(LipschitzError::CheckNeedsBox {
                needs: missing.join(", "),
            });
        }
        let s = sample(sys, &rows, g.as_ref(), &vars);
        // The check allows the sampled norm's own round-off (a relative 1e-12).
        if s.max > gamma * (1.0 + 1e-12) {
            return Err(LipschitzError::Violated {
                gamma,
                norm: s.max,
                point: point_text(sys, &vars, &s.worst),
            });
        }
        let gamma_input = match (&g, spec.gamma_input) {
            (None, _) => None,
            (Some(_), Some(gi)) => {
                if s.max_input > gi * (1.0 + 1e-12) {
                    return Err(LipschitzError::InputViolated {
                        gamma: gi,
                        norm: s.max_input,
                        point: point_text(sys, &vars, &s.worst_input),
                    });
                }
                Some(gi)
            }
            (Some(g), None) => Some(spectral_norm(g) * gamma),
        };
        return Ok(LipschitzBound {
            gamma,
            gamma_input,
            method: Method::GivenSampled,
            columns,
            rows,
            sampled_max: s.max,
            samples: s.count,
        });
    }
    // Interval bound of every entry of ∂φ/∂x.
    let n = sys.n();
    let boxes: Vec<Interval> = spec
        .bounds
        .iter()
        .map(|b| b.map_or(Interval::ENTIRE, |(lo, hi)| Interval::new(lo, hi)))
        .collect();
    let graph = &sys.field.graph;
    let mut memo = Vec::new();
    let mut magnitude = DMatrix::zeros(rows.len(), n);
    for (r, &i) in rows.iter().enumerate() {
        for j in 0..n {
            let id = sys.field.jacobian_x[i * n + j];
            let v = interval::eval(graph, id, &boxes, &mut memo).magnitude();
            if !v.is_finite() {
                let needs: Vec<&str> = (0..names.len())
                    .filter(|&k| spec.bounds[k].is_none() && graph.depends_on(id, k as u32))
                    .map(|k| names[k])
                    .collect();
                return Err(LipschitzError::Unbounded {
                    row: i + 1,
                    state: sys.states[i].clone(),
                    column: sys.states[j].clone(),
                    needs: if needs.is_empty() {
                        "the variables it depends on more tightly".into()
                    } else {
                        needs.join(", ")
                    },
                });
            }
            magnitude[(r, j)] = v;
        }
    }
    let gamma = spectral_norm(&magnitude);
    let gamma_input = g.as_ref().map(|g| {
        let through = spectral_norm(&(g.abs() * &magnitude));
        through.min(spectral_norm(g) * gamma)
    });
    // A sampled lower estimate where the box is bounded, to show how tight the bound is.
    let bounded: Vec<usize> = vars
        .iter()
        .copied()
        .filter(|&k| spec.bounds[k].is_some())
        .collect();
    let s = if bounded.len() == vars.len() {
        sample(sys, &rows, None, &vars)
    } else {
        Sampled {
            max: f64::NAN,
            worst: Vec::new(),
            max_input: f64::NAN,
            worst_input: Vec::new(),
            count: 0,
        }
    };
    Ok(LipschitzBound {
        // Rounding of the norm itself: one part in 1e12 upward keeps it a bound.
        gamma: gamma * (1.0 + 1e-12),
        gamma_input: gamma_input.map(|g| g * (1.0 + 1e-12)),
        method: Method::Interval,
        columns,
        rows,
        sampled_max: s.max,
        samples: s.count,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn system(f: &str, lipschitz: &str) -> System {
        System::from_toml_str(&format!(
            r#"name = "t"
states = ["x", "y"]
inputs = ["u"]
A = [[0, 1], [0, 0]]
B = [[0], [1]]
f = ["0", "{f}"]
[sensors]
clean = {{ names = ["x", "y"], C = [[1, 0], [0, 1]] }}
{lipschitz}
"#
        ))
        .unwrap()
    }

    #[test]
    fn the_interval_bound_is_an_upper_bound_and_tight_on_a_corner() {
        // ∂/∂(x, y) of x y + sin(x) over x, y ∈ [−1, 2]: |y + cos x| ≤ 3, |x| ≤ 2.
        let s = system(
            "x * y + sin(x)",
            "[lipschitz]\nbox = { x = [-1, 2], y = [-1, 2] }",
        );
        let b = bound(&s).unwrap();
        assert_eq!(b.method, Method::Interval);
        assert!(b.sampled_max <= b.gamma, "{b:?}");
        // The sup is 3 near (x, y) = (0, 2) (the grid's nearest point gives 2.995); the bound
        // is ‖[3, 2]‖ = √13.
        assert!(b.sampled_max > 2.99 && b.sampled_max <= 3.0, "{b:?}");
        assert!(
            b.gamma >= 13f64.sqrt() && b.gamma <= 13f64.sqrt() * (1.0 + 1e-9),
            "{b:?}"
        );
        assert_eq!(b.columns, vec![0, 1]);
        // f is matched (it enters B's row): γ_input ≤ ‖B⁺H‖ γ = γ.
        assert!(b.gamma_input.unwrap() <= b.gamma * (1.0 + 1e-12));
    }

    #[test]
    fn an_unbounded_entry_names_the_variable_to_bound() {
        let s = system("x * y", "");
        let e = bound(&s).unwrap_err();
        assert!(e.to_string().contains("bound y"), "{e}");
        // sin of an unbounded variable is still bounded.
        let s = system("-3.33 * sin(x)", "");
        let b = bound(&s).unwrap();
        assert!((b.gamma - 3.33).abs() < 1e-9, "{b:?}");
        assert_eq!(b.columns, vec![0]);
    }

    #[test]
    fn a_given_gamma_is_checked_and_a_violation_names_the_point() {
        // ‖[y, x]‖ reaches √2 at the corners.
        let s = system(
            "x * y",
            "[lipschitz]\ngamma = 1.4\nbox = { x = [-1, 1], y = [-1, 1] }",
        );
        let e = bound(&s).unwrap_err();
        assert!(e.to_string().contains("at x = -1, y = -1"), "{e}");
        let s = system("x * y", "[lipschitz]\ngamma = 1.5");
        assert!(matches!(
            bound(&s),
            Err(LipschitzError::CheckNeedsBox { .. })
        ));
        let ok = system(
            "x * y",
            "[lipschitz]\ngamma = 1.5\nbox = { x = [-0.5, 0.5], y = [-1, 1] }",
        );
        let b = bound(&ok).unwrap();
        assert_eq!(b.method, Method::GivenSampled);
        assert!(b.sampled_max <= 1.5);
    }
}
