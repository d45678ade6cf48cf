//! `bisect_speculative` returns what `bisect` followed by the follow-up solve returns, bit for
//! bit, whatever its guess and however its two threads are scheduled; a right guess wastes no
//! solve, and an error at a point the bisection never needed is discarded with it.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use lmi::{Bisection, Expr, Model, ModelError, Settings, Solution, bisect, bisect_speculative};
use nalgebra::{DMatrix, dmatrix};

/// P ⪰ I, AᵀP + PA + 2αP ⪯ −1e-6 I: feasible exactly for α below −max Re λ(A) = 0.7.
fn decay(alpha: f64) -> Result<Solution, ModelError> {
    let a: DMatrix<f64> = dmatrix![-0.7, 3.0; 0.0, -2.0];
    let mut m = Model::new();
    let p = m.symmetric("P", 2);
    m.psd("P ⪰ I", p - Expr::identity(2), 0.0)?;
    m.nsd("decay", (&a.transpose() * p).he() + 2.0 * alpha * p, 1e-6)?;
    m.solve(&Settings::default())
}

/// Makes the two threads finish in an order that changes from call to call.
fn jitter(calls: &AtomicUsize) {
    let k = calls.fetch_add(1, Ordering::SeqCst);
    std::thread::sleep(Duration::from_millis(((k * 7919) % 13) as u64));
}

fn same(a: &Bisection, b: &Bisection, what: &str) {
    assert_eq!(a.outcome, b.outcome, "{what}: outcome");
    assert_eq!(
        a.feasible.map(f64::to_bits),
        b.feasible.map(f64::to_bits),
        "{what}"
    );
    assert_eq!(
        a.not_verified.map(f64::to_bits),
        b.not_verified.map(f64::to_bits),
        "{what}"
    );
    assert_eq!(a.steps, b.steps, "{what}: steps");
    let bits = |s: &Option<Solution>| {
        s.as_ref()
            .map(|s| s.unknowns().iter().map(|x| x.to_bits()).collect::<Vec<_>>())
    };
    assert_eq!(bits(&a.solution), bits(&b.solution), "{what}: solution");
    assert_eq!(bits(&a.follow_up), bits(&b.follow_up), "{what}: follow-up");
}

#[test]
fn the_result_is_the_sequential_bisection_for_every_guess_and_thread_timing() {
    // The sequential bisection for the largest α, then the solve at 0.9 × the α found.
    let mut sequential = bisect(0.0, 2.0, 1e-3, decay).unwrap();
    let found = sequential.feasible.unwrap();
    assert!(found < 0.7 && found > 0.698, "{found}");
    sequential.follow_up = Some(decay(0.9 * found).unwrap());

    let guesses: [(&str, &dyn Fn(f64) -> bool); 4] = [
        ("always verified", &|_| true),
        ("never verified", &|_| false),
        ("the threshold", &|t| t < 0.7),
        ("the opposite", &|t| t >= 0.7),
    ];
    for (name, guess) in guesses {
        for run in 0..2 {
            let calls = AtomicUsize::new(run);
            let b = bisect_speculative(
                0.0,
                2.0,
                1e-3,
                guess,
                |t| {
                    jitter(&calls);
                    decay(t)
                },
                |t| {
                    jitter(&calls);
                    decay(0.9 * t)
                },
            )
            .unwrap();
            same(&sequential, &b, name);
            // Every solve was a step, the follow-up, or discarded.
            let solves = calls.load(Ordering::SeqCst) - run;
            assert_eq!(solves, b.steps.len() + 1 + b.discarded, "{name}");
            if name == "the threshold" {
                assert_eq!(b.discarded, 0, "a right guess wastes nothing");
            }
        }
    }
}

#[test]
fn an_error_at_a_point_the_bisection_never_needs_is_discarded() {
    // α = 1 is infeasible, so no point above it is needed; guessing "verified" at α = 1 makes
    // the second thread solve 1.5, which fails here.
    let sequential = bisect(0.0, 2.0, 1e-3, decay).unwrap();
    let b = bisect_speculative(
        0.0,
        2.0,
        1e-3,
        |_| true,
        |t| {
            if t > 1.0 && t < 2.0 {
                Err(ModelError::Solver(format!("no solve at {t}")))
            } else {
                decay(t)
            }
        },
        |t| decay(0.9 * t),
    )
    .unwrap();
    assert!(b.discarded > 0);
    assert_eq!(b.steps, sequential.steps);
    assert_eq!(b.feasible, sequential.feasible);
}

#[test]
fn an_error_at_a_needed_point_is_returned() {
    let err = bisect_speculative(
        0.0,
        2.0,
        1e-3,
        |_| true,
        |t| {
            if t == 1.0 {
                Err(ModelError::Solver("no solve at 1".into()))
            } else {
                decay(t)
            }
        },
        |t| decay(0.9 * t),
    )
    .unwrap_err();
    assert!(err.to_string().contains("no solve at 1"), "{err}");
}
