//! Can the faults be estimated at all? The structural facts, before any LMI is solved.
//!
//! For an observer design's (A, E, C) — faults f entering through E, measured outputs C x — this
//! computes what fault-diagnosis toolboxes (FDITOOLS, FaultDetectionTools.jl) check first:
//! observability and detectability of (A, C) by the PBH test, the matching condition
//! rank(CE) = rank(E) that (10) needs, the invariant zeros of (A, E, C) with their directions, and,
//! per fault channel, whether a constant fault on it is estimable in steady state.
//!
//! A constant fault f with a constant state x produces no output exactly when [A E; C 0][x; f] = 0,
//! i.e. when the Rosenbrock pencil has a zero at s = 0 whose direction involves f. Those channels
//! cannot be estimated from the outputs by any observer.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use crate::systems::ObserverSystem;

/// Relative tolerance of the rank decisions (singular values below tol · ‖M‖ count as zero).
pub const RANK_TOLERANCE: f64 = 1e-9;

/// An invariant zero and the fault channels its direction involves.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InvariantZero {
    pub re: f64,
    pub im: f64,
    /// Fault channels with a non-zero component in the zero's input directions.
    pub blocked_channels: Vec<String>,
    /// Whether some combination of the blocked channels is invisible on its own: more channels
    /// take part than the zero has directions, so they cannot be told apart from each other.
    pub confounded: bool,
}

/// The verdict for one fault channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelVerdict {
    pub channel: String,
    pub estimable: bool,
    pub reason: String,
}

/// Everything `synth analyze` reports for one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StructuralReport {
    pub design: String,
    pub states: usize,
    pub outputs: usize,
    pub faults: usize,
    pub observable: bool,
    pub detectable: bool,
    /// Eigenvalues of A that the outputs cannot see (re, im).
    pub unobservable_modes: Vec<(f64, f64)>,
    pub rank_e: usize,
    pub rank_ce: usize,
    pub matching_condition: bool,
    pub invariant_zeros: Vec<InvariantZero>,
    pub channels: Vec<ChannelVerdict>,
    /// Whether the matching equality Eᵀ P₁ = R₁ C can hold with a stable observer: rank(CE) =
    /// rank(E) and every invariant zero in the open left half plane (otherwise design A's
    /// η-relaxation of (23)).
    pub exact_matching: bool,
    /// Reasons no observer of this structure can estimate the faults: `synth design --system`
    /// refuses to design while there is one.
    pub refusals: Vec<String>,
    /// What the design can do but the user should know (faults not estimable in steady state).
    pub warnings: Vec<String>,
}

/// Eigenvalues through a Schur decomposition with an iteration limit: nalgebra's
/// `complex_eigenvalues()` has no limit and does not return on some matrices with repeated
/// eigenvalues (seen on a designed A − LC with a four-fold eigenvalue). A badly scaled matrix (the
/// observer error matrices mix entries from 1e-4 to 1e5) is balanced first (Parlett–Reinsch, a
/// diagonal similarity, so the eigenvalues are unchanged) when the plain iteration does not
/// converge.
pub fn eigenvalues(m: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    schur_eigenvalues(m.clone()).or_else(|| schur_eigenvalues(balanced(m)))
}

/// [`eigenvalues`] with the balanced matrix tried first, for a matrix known to be badly scaled
/// where the plain iteration would run its 100 000 steps before giving up: the sampled-data
/// loop's continuous-time matrix with the sliding term (its −η_s/ρ_p block beside Γ R C), on
/// which the plain iteration failed at γ₀ = 2000, 1000 and 500 of a 12-state chain (60–130 ms
/// per call in the release build, far more in the dev profile) and the balanced one took 0.2 ms.
pub fn eigenvalues_balanced_first(m: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    schur_eigenvalues(balanced(m)).or_else(|| schur_eigenvalues(m.clone()))
}

fn schur_eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    nalgebra::Schur::try_new(m, 1e-13, 100_000)
        .map(|schur| schur.complex_eigenvalues().iter().copied().collect())
}

fn balanced(m: &DMatrix<f64>) -> DMatrix<f64> {
    let mut b = m.clone();
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
    b
}

fn rank(m: &DMatrix<f64>) -> usize {
    if m.is_empty() {
        return 0;
    }
    let scale = m.norm().max(1.0);
    m.clone()
        .svd(false, false)
        .singular_values
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * scale)
        .count()
}

fn complex_rank(m: &DMatrix<Complex<f64>>) -> usize {
    if m.is_empty() {
        return 0;
    }
    let scale = m.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt().max(1.0);
    m.clone()
        .svd(false, false)
        .singular_values
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * scale)
        .count()
}

/// PBH: the modes λ of A with rank [A − λI; C] < n.
fn unobservable_modes(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
) -> Result<Vec<(f64, f64)>, AnalysisError> {
    let n = a.nrows();
    let mut modes: Vec<(f64, f64)> = Vec::new();
    let values = eigenvalues(a).ok_or(AnalysisError::Eigenvalues("A"))?;
    for lambda in values.iter() {
        let stacked = DMatrix::from_fn(n + c.nrows(), n, |i, j| {
            if i < n {
                Complex::new(a[(i, j)], 0.0)
                    - if i == j {
                        *lambda
                    } else {
                        Complex::new(0.0, 0.0)
                    }
            } else {
                Complex::new(c[(i - n, j)], 0.0)
            }
        });
        if complex_rank(&stacked) < n
            && !modes
                .iter()
                .any(|m| (m.0 - lambda.re).abs() + (m.1 - lambda.im).abs() < 1e-9)
        {
            modes.push((lambda.re, lambda.im));
        }
    }
    Ok(modes)
}

/// Why the analysis could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error("the eigenvalues of {0} did not converge")]
    Eigenvalues(&'static str),
}

/// The Rosenbrock matrix [A − sI, E; C, 0] at a real s.
fn rosenbrock(sys: &ObserverSystem, s: f64) -> DMatrix<f64> {
    let (n, m, p) = (sys.states(), sys.e.ncols(), sys.c.nrows());
    DMatrix::from_fn(n + p, n + m, |i, j| match (i < n, j < n) {
        (true, true) => sys.a[(i, j)] - if i == j { s } else { 0.0 },
        (true, false) => sys.e[(i, j - n)],
        (false, true) => sys.c[(i - n, j)],
        (false, false) => 0.0,
    })
}

/// The Rosenbrock matrix at a complex s.
fn rosenbrock_complex(sys: &ObserverSystem, s: Complex<f64>) -> DMatrix<Complex<f64>> {
    rosenbrock(sys, 0.0).map(|v| Complex::new(v, 0.0))
        - DMatrix::from_fn(
            sys.states() + sys.c.nrows(),
            sys.states() + sys.e.ncols(),
            |i, j| {
                if i == j && i < sys.states() {
                    s
                } else {
                    Complex::new(0.0, 0.0)
                }
            },
        )
}

/// Finite generalised eigenvalues of the square pencil ([A E; C 0], [I 0; 0 0]) by shift and
/// invert: the eigenvalues μ of (M − s₀N)⁻¹ N give s = s₀ + 1/μ, and μ = 0 marks the infinite
/// ones. Several shifts guard against one landing on a zero.
fn square_zeros(sys: &ObserverSystem) -> Option<Vec<Complex<f64>>> {
    let (n, m) = (sys.states(), sys.e.ncols());
    let size = n + m;
    let mut best: Option<(f64, Vec<Complex<f64>>)> = None;
    for s0 in [0.737_1, -1.913_3, 2.411_7] {
        let shifted = rosenbrock(sys, s0);
        let svd = shifted.clone().svd(false, false);
        let smallest = svd.singular_values.min();
        let largest = svd.singular_values.max();
        let conditioning = smallest / largest;
        let Some(inverse) = shifted.try_inverse() else {
            continue;
        };
        let n_pencil = DMatrix::from_fn(size, size, |i, j| if i == j && i < n { 1.0 } else { 0.0 });
        let k = inverse * n_pencil;
        let scale = k.norm();
        let Some(values) = eigenvalues(&k) else {
            continue;
        };
        let zeros: Vec<Complex<f64>> = values
            .iter()
            .filter(|mu| mu.norm() > 1e-8 * scale)
            .map(|mu| Complex::new(s0, 0.0) + Complex::new(1.0, 0.0) / mu)
            .collect();
        if best.as_ref().is_none_or(|(c, _)| conditioning > *c) {
            best = Some((conditioning, zeros));
        }
    }
    best.map(|(_, zeros)| zeros)
}

/// The invariant zeros of (A, E, C) with at least as many outputs as fault channels: the s
/// where [A − sI, E; C, 0] loses column rank. With more outputs than channels they are among
/// the zeros of (A, E, K C) for any K (a direction invisible in C x is invisible in K C x);
/// two fixed, generic projections K give candidates, and a candidate is kept when the tall
/// matrix itself loses rank there.
fn invariant_zero_values(sys: &ObserverSystem) -> Option<Vec<Complex<f64>>> {
    let (m, p) = (sys.e.ncols(), sys.c.nrows());
    if m > p || m == 0 {
        return None;
    }
    if m == p {
        return square_zeros(sys);
    }
    let mut rng = octorotor::splitmix::SplitMix64(19);
    let k = DMatrix::from_fn(m, p, |_, _| rng.unit() * 2.0 - 1.0);
    let projected = ObserverSystem {
        c: &k * &sys.c,
        ..sys.clone()
    };
    let candidates = square_zeros(&projected)?;
    let scale = rosenbrock(sys, 0.0).norm().max(1.0);
    Some(
        candidates
            .into_iter()
            .filter(|&z| {
                let r = rosenbrock_complex(sys, z);
                let sv = r.svd(false, false).singular_values;
                sv.min() <= 1e-7 * scale * (1.0 + z.norm())
            })
            .collect(),
    )
}

/// The fault parts of the null directions of the Rosenbrock matrix at s, as a q × k matrix
/// (k directions), and the channels with a non-zero component.
fn zero_directions(sys: &ObserverSystem, s: Complex<f64>) -> (Vec<usize>, usize) {
    let r = rosenbrock_complex(sys, s);
    let n = sys.states();
    let cols = r.ncols();
    let svd = r.clone().svd(false, true);
    let v_t = svd.v_t.expect("requested");
    let scale = r.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt().max(1.0);
    let mut singular: Vec<f64> = svd.singular_values.iter().copied().collect();
    singular.resize(cols, 0.0);
    // Rows of Vᴴ whose singular value is (numerically) zero span the null space; a zero at a
    // computed s is only accurate to ~1e-8, so the threshold is looser than a rank decision.
    let tol = 1e-6 * scale * (1.0 + s.norm());
    let null_rows: Vec<usize> = (0..cols)
        .filter(|&k| k < v_t.nrows() && singular[k] <= tol)
        .collect();
    let q = sys.e.ncols();
    let fault_part = DMatrix::from_fn(q, null_rows.len(), |j, k| v_t[(null_rows[k], n + j)]);
    let blocked: Vec<usize> = (0..q)
        .filter(|&j| (0..null_rows.len()).any(|k| fault_part[(j, k)].norm() > 1e-6))
        .collect();
    (blocked, complex_rank(&fault_part))
}

/// Fault channels whose component is non-zero in some null direction of the Rosenbrock matrix
/// at a real s.
fn blocked_channels(sys: &ObserverSystem, s: f64) -> Vec<usize> {
    zero_directions(sys, Complex::new(s, 0.0)).0
}

/// Channels listed by name.
fn channel_list(sys: &ObserverSystem, channels: &[usize]) -> String {
    channels
        .iter()
        .map(|&j| sys.channels[j].as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Columns of E that are combinations of earlier ones (channels that act identically).
fn dependent_channels(e: &DMatrix<f64>) -> Vec<(usize, Vec<usize>)> {
    let mut out = Vec::new();
    for j in 0..e.ncols() {
        let first = e.columns(0, j + 1).into_owned();
        if rank(&first) < rank(&e.columns(0, j).into_owned()) + 1 {
            // Which earlier columns it depends on: those whose removal raises nothing.
            let others: Vec<usize> = (0..j)
                .filter(|&k| e.column(k).dot(&e.column(j)).abs() > 1e-12)
                .collect();
            out.push((j, others));
        }
    }
    out
}

/// The structural report of one observer design.
pub fn analyze(sys: &ObserverSystem) -> Result<StructuralReport, AnalysisError> {
    let unobservable = unobservable_modes(&sys.a, &sys.c)?;
    let detectable = unobservable.iter().all(|(re, _)| *re < 0.0);
    let rank_e = rank(&sys.e);
    let rank_ce = rank(&(&sys.c * &sys.e));
    let (q, p) = (sys.e.ncols(), sys.c.nrows());
    let mut refusals = Vec::new();
    let mut warnings = Vec::new();
    let all: Vec<usize> = (0..q).collect();
    if q > p {
        refusals.push(format!(
            "{q} fault channels ({}) but only {p} measured signals (clean sensors and filtered \
             faulty ones): at most {p} faults can be told apart. Remove fault channels or add \
             clean sensors",
            channel_list(sys, &all)
        ));
    }
    for (j, with) in dependent_channels(&sys.e) {
        refusals.push(format!(
            "fault channel {} acts on the states as a combination of {}: E's columns are \
             dependent, so these faults cannot be told apart. Drop one of them",
            sys.channels[j],
            if with.is_empty() {
                "the others".to_string()
            } else {
                channel_list(sys, &with)
            }
        ));
    }
    if !detectable {
        let modes: Vec<String> = unobservable
            .iter()
            .filter(|(re, _)| *re >= 0.0)
            .map(|(re, im)| format!("{re:+.4} {im:+.4}i"))
            .collect();
        refusals.push(format!(
            "(A, C) is not detectable: the modes {} are invisible in every measured signal and \
             not stable, so no observer converges. Add a clean sensor on the states of those modes",
            modes.join(", ")
        ));
    }
    if rank_ce < rank_e {
        refusals.push(format!(
            "the matching condition rank(CE) = rank(E) fails ({rank_ce} < {rank_e}): some fault \
             channels act on states no measured signal sees directly. Add a clean sensor on the \
             states the actuator channels drive, or remove fault channels"
        ));
    }
    let scale = sys.a.norm().max(1.0);
    let axis_tol = 1e-6 * scale;
    let mut zeros = Vec::new();
    let mut exact_matching = rank_e == rank_ce && q <= p;
    let values = invariant_zero_values(sys).unwrap_or_default();
    // Repeated zeros (four at s = 0 for the octorotor's design A) are reported once, with
    // their count; a conjugate pair once, on its upper member.
    let mut reported: Vec<Complex<f64>> = Vec::new();
    for z in &values {
        let re = if z.re.abs() < 1e-9 { 0.0 } else { z.re };
        let s = Complex::new(re, z.im);
        let (blocked, directions) = zero_directions(sys, s);
        let confounded = blocked.len() > directions;
        zeros.push(InvariantZero {
            re,
            im: z.im,
            blocked_channels: blocked.iter().map(|&j| sys.channels[j].clone()).collect(),
            confounded,
        });
        if re >= -axis_tol {
            exact_matching = false;
        }
        let near = |a: Complex<f64>, b: Complex<f64>| (a - b).norm() <= 1e-4 * (1.0 + a.norm());
        if z.im < -1e-9 || re < -axis_tol || reported.iter().any(|r| near(*r, s)) {
            continue;
        }
        reported.push(s);
        let count = values
            .iter()
            .filter(|v| {
                near(
                    Complex::new(if v.re.abs() < 1e-9 { 0.0 } else { v.re }, v.im),
                    s,
                )
            })
            .count();
        let names = channel_list(sys, &blocked);
        let at = if z.im.abs() <= axis_tol {
            format!(
                "s = {re:+.4}{} (constant faults)",
                if count > 1 {
                    format!(", {count}-fold")
                } else {
                    String::new()
                }
            )
        } else {
            format!(
                "s = {re:+.4} ± {:.4}i (faults at {:.4} rad/s, {:.4} Hz)",
                z.im.abs(),
                z.im.abs(),
                z.im.abs() / std::f64::consts::TAU
            )
        };
        if re > axis_tol {
            refusals.push(format!(
                "invariant zero at {at} in the right half plane: no stable observer can \
                 estimate {names}. Add a clean sensor, or remove one of these fault channels"
            ));
        } else if confounded {
            refusals.push(format!(
                "invariant zero at {at}: the faults on {names} cannot be told apart from each \
                 other ({} channels, {} direction{}): a combination of them and a motion of the \
                 states leave every measured signal unchanged. Make one of these sensors clean, \
                 add a clean sensor, or remove one of these fault channels",
                blocked.len(),
                directions,
                if directions == 1 { "" } else { "s" }
            ));
        } else if !names.is_empty() {
            warnings.push(format!(
                "invariant zero at {at}: a fault on {names} looks like an offset of the states \
                 there, so it is not estimable in steady state at that frequency; the exact \
                 matching Eᵀ P₁ = R₁ C cannot hold, and design A's η-relaxation (23) is used"
            ));
        }
    }
    if q > 0 && q <= p && invariant_zero_values(sys).is_none() {
        refusals.push(
            "the invariant zeros could not be computed (the Rosenbrock pencil is singular at \
             every shift tried): the fault channels are dependent at every frequency"
                .into(),
        );
    }
    let at_origin = if q <= p {
        blocked_channels(sys, 0.0)
    } else {
        all.clone()
    };
    let zeros_at_origin = zeros
        .iter()
        .filter(|z| z.re == 0.0 && z.im.abs() < 1e-9)
        .count();
    let channels = sys
        .channels
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let estimable = !at_origin.contains(&j);
            let reason = if estimable {
                format!(
                    "a constant fault on {name} is estimable in steady state: no direction of \
                     [A E; C 0] at s = 0 involves it, so it always shows in the outputs"
                )
            } else {
                format!(
                    "a constant fault on {name} is NOT estimable in steady state: (A, E, C) has \
                     {zeros_at_origin} invariant zero(s) at s = 0 whose direction pairs this fault \
                     with a constant state offset that cancels it in every output"
                )
            };
            ChannelVerdict {
                channel: name.to_string(),
                estimable,
                reason,
            }
        })
        .collect();
    Ok(StructuralReport {
        design: sys.design.name().to_string(),
        states: sys.states(),
        outputs: sys.c.nrows(),
        faults: sys.e.ncols(),
        observable: unobservable.is_empty(),
        detectable,
        unobservable_modes: unobservable,
        rank_e,
        rank_ce,
        matching_condition: rank_e == rank_ce,
        invariant_zeros: zeros,
        channels,
        exact_matching: exact_matching && refusals.is_empty(),
        refusals,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftc::ObserverDesign;
    use octorotor::PlantParams;

    fn report(design: ObserverDesign) -> StructuralReport {
        analyze(&ObserverSystem::new(design, &PlantParams::default(), 10.0)).unwrap()
    }

    #[test]
    fn design_a_has_four_zeros_at_the_origin_blocking_the_position_sensors() {
        let r = report(ObserverDesign::Augmented);
        assert!(r.observable && r.detectable);
        assert!(r.matching_condition);
        assert_eq!(r.invariant_zeros.len(), 4, "{:?}", r.invariant_zeros);
        for z in &r.invariant_zeros {
            assert!(z.re.abs() < 1e-6 && z.im.abs() < 1e-6, "{z:?}");
        }
        let blocked: Vec<&str> = r
            .channels
            .iter()
            .filter(|c| !c.estimable)
            .map(|c| c.channel.as_str())
            .collect();
        assert_eq!(blocked, ["sensor z", "sensor φ", "sensor θ", "sensor ψ"]);
        // Each bias pairs with its own position offset: a warning, not a refusal, and design A
        // takes (23)'s η-relaxation.
        assert!(r.refusals.is_empty(), "{:?}", r.refusals);
        assert!(!r.exact_matching);
        assert!(r.invariant_zeros.iter().all(|z| !z.confounded));
        assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    }

    #[test]
    fn design_b_has_no_zeros_and_every_constant_fault_is_estimable() {
        let r = report(ObserverDesign::Partitioned);
        assert!(r.observable && r.matching_condition);
        assert!(r.invariant_zeros.is_empty(), "{:?}", r.invariant_zeros);
        assert!(r.channels.iter().all(|c| c.estimable));
        assert!(r.exact_matching && r.refusals.is_empty() && r.warnings.is_empty());
    }

    #[test]
    fn an_unobservable_mode_is_found_by_the_pbh_test() {
        // Drop the ω outputs of design A: the positions (eigenvalue 0) and the filter states
        // (eigenvalue −a_f) become invisible, and detectability fails on the mode at 0.
        let mut sys = ObserverSystem::new(ObserverDesign::Augmented, &PlantParams::default(), 10.0);
        sys.c = sys.c.rows(0, 4).into_owned();
        let modes = unobservable_modes(&sys.a, &sys.c).unwrap();
        let near = |m: &(f64, f64), re: f64| (m.0 - re).abs() < 1e-6 && m.1.abs() < 1e-6;
        assert!(modes.iter().any(|m| near(m, 0.0)), "{modes:?}");
        assert!(
            modes.iter().all(|m| near(m, 0.0) || near(m, -10.0)),
            "{modes:?}"
        );
        let r = analyze(&sys).unwrap();
        assert!(!r.observable && !r.detectable);
    }

    #[test]
    fn a_known_zero_is_located() {
        // The controllable-form realisation of G(s) = (s + 3)/((s + 1)(s + 2)): one zero, at −3.
        let sys = ObserverSystem {
            design: ObserverDesign::Partitioned,
            a: DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
            e: DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            c: DMatrix::from_row_slice(1, 2, &[3.0, 1.0]),
            m: DMatrix::zeros(2, 0),
            h: DMatrix::zeros(2, 0),
            channels: vec!["f".into()],
            s: DMatrix::identity(2, 2),
            exact_matching: false,
        };
        let zeros = invariant_zero_values(&sys).unwrap();
        assert_eq!(zeros.len(), 1);
        assert!(
            (zeros[0].re + 3.0).abs() < 1e-9 && zeros[0].im.abs() < 1e-9,
            "{zeros:?}"
        );
    }
}
