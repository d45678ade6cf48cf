//! Bisection of a scalar parameter for feasibility, sequential or speculative on two threads.
//!
//! Only a [`Status::Verified`] solve counts as feasible. Anything else — an infeasibility
//! report, even with a checked certificate, an unverified solve, an iteration limit — only
//! counts as "not shown feasible", never as a proof of infeasibility: near the threshold the
//! solver's trouble is expected, and the bracket's far end is reported as such.
//!
//! Both entry points run the same state machine ([`Search`]): it names the next point the
//! bisection needs and advances on that point's outcome. [`bisect_speculative`] solves that
//! point and, beside it on a second thread, the point the bisection would need next if the
//! first came out as a caller-supplied guess predicts; a speculative solve is used only when
//! the sequential bisection asks for exactly that point. The points solved for the result, the
//! result and every reported step are therefore the same as [`bisect`]'s, whatever the guess
//! and however the threads are scheduled; a good guess only halves the number of rounds.

use std::time::Duration;

use crate::error::ModelError;
use crate::solution::{Solution, Status};
use crate::solve::thread_cpu_time;

/// One evaluation of the bisection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BisectStep {
    /// Parameter value.
    pub value: f64,
    /// Status of the solve there.
    pub status: Status,
}

/// How the bisection ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BisectOutcome {
    /// `feasible` and `not_verified` are within the tolerance of each other.
    Bracketed,
    /// The end expected to be feasible did not give a verified solve; nothing is known.
    FeasibleEndNotVerified,
    /// The end expected to be infeasible was verified feasible: the threshold lies beyond the
    /// interval.
    WholeIntervalFeasible,
}

/// Result of [`bisect`] and [`bisect_speculative`].
#[derive(Clone, Debug)]
pub struct Bisection {
    /// How it ended.
    pub outcome: BisectOutcome,
    /// The parameter value closest to the threshold with a verified solve.
    pub feasible: Option<f64>,
    /// The verified solve at `feasible`.
    pub solution: Option<Solution>,
    /// The closest value that did not give a verified solve (not shown feasible; *not* shown
    /// infeasible). `None` for [`BisectOutcome::WholeIntervalFeasible`].
    pub not_verified: Option<f64>,
    /// Every evaluation the result rests on, in the order of the sequential bisection.
    pub steps: Vec<BisectStep>,
    /// The follow-up solve of [`bisect_speculative`] at the `feasible` value found (`None`
    /// when nothing was found feasible, and always for [`bisect`]).
    pub follow_up: Option<Solution>,
    /// Speculative solves whose point the bisection never asked for (work spent on a wrong
    /// guess).
    pub discarded: usize,
    /// CPU time by which the second thread's solves outlasted the calling thread's, summed
    /// over the rounds of [`bisect_speculative`] (zero for [`bisect`]): the calling thread's
    /// CPU time plus this is the bisection's critical path, which is its wall time on idle
    /// cores.
    pub speculative_excess_cpu: Duration,
}

/// A point the search needs solved: a probe of the parameter, or the follow-up at the
/// feasible value found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Point {
    Probe(f64),
    FollowUp(f64),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Stage {
    FeasibleEnd,
    Middle,
    InfeasibleEnd,
    FollowUp(BisectOutcome),
    Done(BisectOutcome),
}

/// The sequential bisection as a state machine: `next` names the point it needs, `advance`
/// applies that point's outcome.
#[derive(Clone, Copy, Debug)]
struct Search {
    feasible_end: f64,
    infeasible_end: f64,
    tol: f64,
    follow_up: bool,
    good: f64,
    bad: f64,
    /// Whether `bad` has been solved (the infeasible end is solved last, and only when every
    /// point between was verified: it decides nothing else).
    bad_solved: bool,
    stage: Stage,
}

impl Search {
    fn new(feasible_end: f64, infeasible_end: f64, tol: f64, follow_up: bool) -> Self {
        assert!(
            feasible_end.is_finite()
                && infeasible_end.is_finite()
                && feasible_end != infeasible_end,
            "lmi: bisect needs two distinct finite ends, got {feasible_end} and {infeasible_end}"
        );
        assert!(
            tol > 0.0,
            "lmi: bisect needs a positive tolerance, got {tol}"
        );
        Search {
            feasible_end,
            infeasible_end,
            tol,
            follow_up,
            good: feasible_end,
            bad: infeasible_end,
            bad_solved: false,
            stage: Stage::FeasibleEnd,
        }
    }

    fn next(&self) -> Option<Point> {
        match self.stage {
            Stage::FeasibleEnd => Some(Point::Probe(self.feasible_end)),
            Stage::Middle => Some(Point::Probe(0.5 * (self.good + self.bad))),
            Stage::InfeasibleEnd => Some(Point::Probe(self.infeasible_end)),
            Stage::FollowUp(_) => Some(Point::FollowUp(self.good)),
            Stage::Done(_) => None,
        }
    }

    /// The stage after the bracket [good, bad] has changed.
    fn narrowed(&self) -> Stage {
        if (self.bad - self.good).abs() > self.tol {
            Stage::Middle
        } else if !self.bad_solved {
            Stage::InfeasibleEnd
        } else {
            self.finish(BisectOutcome::Bracketed)
        }
    }

    fn finish(&self, outcome: BisectOutcome) -> Stage {
        if self.follow_up && outcome != BisectOutcome::FeasibleEndNotVerified {
            Stage::FollowUp(outcome)
        } else {
            Stage::Done(outcome)
        }
    }

    /// The search after the point `next()` named came out `verified`.
    fn advance(mut self, verified: bool) -> Self {
        self.stage = match self.stage {
            Stage::FeasibleEnd if verified => self.narrowed(),
            Stage::FeasibleEnd => Stage::Done(BisectOutcome::FeasibleEndNotVerified),
            Stage::Middle => {
                let mid = 0.5 * (self.good + self.bad);
                if verified {
                    self.good = mid;
                } else {
                    self.bad = mid;
                    self.bad_solved = true;
                }
                self.narrowed()
            }
            Stage::InfeasibleEnd => {
                self.bad_solved = true;
                if verified {
                    self.good = self.infeasible_end;
                    self.finish(BisectOutcome::WholeIntervalFeasible)
                } else {
                    self.finish(BisectOutcome::Bracketed)
                }
            }
            // The follow-up's outcome is the caller's to judge.
            Stage::FollowUp(outcome) => Stage::Done(outcome),
            done @ Stage::Done(_) => done,
        };
        self
    }
}

/// What one round solved: the needed point, the speculative one, and by how much CPU time the
/// second thread outlasted the first.
type Round = (
    Result<Solution, ModelError>,
    Option<Result<Solution, ModelError>>,
    Duration,
);

/// Runs the search; `solve_round(needed, speculative)` solves `needed` and, if given,
/// `speculative` (the point needed next if `needed` comes out as guessed).
fn run<R>(
    mut search: Search,
    guess: Option<&dyn Fn(f64) -> bool>,
    mut solve_round: R,
) -> Result<Bisection, ModelError>
where
    R: FnMut(Point, Option<Point>) -> Round,
{
    let mut steps = Vec::new();
    let mut spare: Option<(Point, Result<Solution, ModelError>)> = None;
    let mut discarded = 0;
    let mut excess_cpu = Duration::ZERO;
    let (mut best, mut follow_up) = (None, None);
    while let Some(point) = search.next() {
        let result = match spare.take() {
            Some((p, r)) if p == point => r,
            other => {
                discarded += usize::from(other.is_some());
                let speculative = guess.and_then(|g| match point {
                    Point::Probe(t) => search.advance(g(t)).next(),
                    Point::FollowUp(_) => None,
                });
                let (r, s, excess) = solve_round(point, speculative);
                excess_cpu += excess;
                spare = speculative.zip(s);
                r
            }
        };
        // An error stops the search only at a point it needed.
        let sol = result?;
        let verified = sol.is_verified();
        match point {
            Point::Probe(value) => {
                steps.push(BisectStep {
                    value,
                    status: sol.status,
                });
                search = search.advance(verified);
                // A verified probe becomes `good`: keep the latest.
                if verified {
                    best = Some(sol);
                }
            }
            Point::FollowUp(_) => {
                follow_up = Some(sol);
                search = search.advance(verified);
            }
        }
    }
    discarded += usize::from(spare.is_some());
    let Stage::Done(outcome) = search.stage else {
        unreachable!("the search stops only when done")
    };
    Ok(match outcome {
        BisectOutcome::FeasibleEndNotVerified => Bisection {
            outcome,
            feasible: None,
            solution: None,
            not_verified: Some(search.feasible_end),
            steps,
            follow_up: None,
            discarded,
            speculative_excess_cpu: excess_cpu,
        },
        BisectOutcome::WholeIntervalFeasible => Bisection {
            outcome,
            feasible: Some(search.infeasible_end),
            solution: best,
            not_verified: None,
            steps,
            follow_up,
            discarded,
            speculative_excess_cpu: excess_cpu,
        },
        BisectOutcome::Bracketed => Bisection {
            outcome,
            feasible: Some(search.good),
            solution: best,
            not_verified: Some(search.bad),
            steps,
            follow_up,
            discarded,
            speculative_excess_cpu: excess_cpu,
        },
    })
}

/// Bisects a parameter t between `feasible_end` (expected feasible) and `infeasible_end`
/// (expected not feasible) until the bracket is at most `tol` wide. Works in either
/// direction: `feasible_end < infeasible_end` finds the largest feasible t (a decay rate),
/// `feasible_end > infeasible_end` the smallest (a scale). `solve(t)` builds and solves the
/// model for t; feasibility is assumed monotone in t. The infeasible end is solved last, and
/// only when every point between was verified (it decides nothing else).
///
/// # Errors
/// The first error `solve` returns.
///
/// # Panics
/// If the ends are not finite and distinct or `tol` is not positive.
pub fn bisect<F>(
    feasible_end: f64,
    infeasible_end: f64,
    tol: f64,
    mut solve: F,
) -> Result<Bisection, ModelError>
where
    F: FnMut(f64) -> Result<Solution, ModelError>,
{
    let search = Search::new(feasible_end, infeasible_end, tol, false);
    run(search, None, |point, _| match point {
        Point::Probe(t) => (solve(t), None, Duration::ZERO),
        Point::FollowUp(_) => unreachable!("no follow-up was asked for"),
    })
}

/// [`bisect`] on two threads, then a follow-up solve at the feasible value found.
///
/// Each round solves the point the bisection needs and, on a second thread, the point it
/// would need next if the first comes out as `expect_verified(t)` predicts (when that is the
/// follow-up, `follow_up(t)` of the predicted feasible value). The result — `feasible`,
/// `not_verified`, `steps`, `solution`, `follow_up` — is [`bisect`]'s followed by
/// `follow_up(feasible)`, bit for bit, for any prediction and any thread timing, provided
/// `solve` and `follow_up` are deterministic; a good prediction takes two levels per round.
///
/// # Errors
/// The first error a needed solve returns (an error of a speculative solve that the
/// bisection never needed is discarded with it).
///
/// # Panics
/// As [`bisect`]; a panic in `solve` is resumed on the calling thread.
pub fn bisect_speculative<F, G, P>(
    feasible_end: f64,
    infeasible_end: f64,
    tol: f64,
    expect_verified: P,
    solve: F,
    follow_up: G,
) -> Result<Bisection, ModelError>
where
    F: Fn(f64) -> Result<Solution, ModelError> + Sync,
    G: Fn(f64) -> Result<Solution, ModelError> + Sync,
    P: Fn(f64) -> bool,
{
    let search = Search::new(feasible_end, infeasible_end, tol, true);
    let at = |point: Point| match point {
        Point::Probe(t) => solve(t),
        Point::FollowUp(t) => follow_up(t),
    };
    run(search, Some(&expect_verified), |needed, speculative| {
        let timed = |p: Point| {
            let started = thread_cpu_time();
            let r = at(p);
            (r, thread_cpu_time().saturating_sub(started))
        };
        std::thread::scope(|scope| {
            let other = speculative.map(|p| scope.spawn(move || timed(p)));
            let (result, cpu) = timed(needed);
            let other = other.map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
            let excess = other
                .as_ref()
                .map_or(Duration::ZERO, |(_, c)| c.saturating_sub(cpu));
            (result, other.map(|(r, _)| r), excess)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_search_visits_the_points_of_a_plain_bisection_and_defers_the_infeasible_end() {
        // Feasible for t ≥ 0.3 on [1, 0] (a smallest feasible scale).
        let mut s = Search::new(1.0, 0.0, 0.1, false);
        let mut visited = Vec::new();
        while let Some(Point::Probe(t)) = s.next() {
            visited.push(t);
            s = s.advance(t >= 0.3);
        }
        assert_eq!(visited, [1.0, 0.5, 0.25, 0.375, 0.3125]);
        assert_eq!(s.stage, Stage::Done(BisectOutcome::Bracketed));
        assert_eq!((s.good, s.bad), (0.3125, 0.25));
        // Everything feasible: the infeasible end is solved last and found feasible.
        let mut s = Search::new(1.0, 0.0, 0.3, false);
        let mut visited = Vec::new();
        while let Some(Point::Probe(t)) = s.next() {
            visited.push(t);
            s = s.advance(true);
        }
        assert_eq!(visited, [1.0, 0.5, 0.25, 0.0]);
        assert_eq!(s.stage, Stage::Done(BisectOutcome::WholeIntervalFeasible));
    }
}
