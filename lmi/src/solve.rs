//! One solve: assemble, call Clarabel, verify independently, classify.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus};

use crate::blas;
use crate::error::ModelError;
use crate::model::Model;
use crate::settings::Settings;
use crate::solution::{Report, Solution, Status, Timing};
use crate::verify;

impl Model {
    /// Solves the model with Clarabel and verifies the result independently.
    ///
    /// The returned [`Status`] is [`Status::Verified`] only when Clarabel reports `Solved` or
    /// `AlmostSolved` *and* every constraint passes its check at the returned point
    /// (nalgebra's symmetric eigensolver on each assembled LMI, the residual of each
    /// equality). An infeasibility report comes with its Farkas ray checked; see
    /// [`Certificate`](crate::Certificate).
    ///
    /// # Errors
    /// [`ModelError::Settings`] for invalid settings, [`ModelError::Solver`] when Clarabel
    /// refuses the data (e.g. a model without unknowns).
    pub fn solve(&self, settings: &Settings) -> Result<Solution, ModelError> {
        settings.validate()?;
        let started = Instant::now();
        let data = self.assemble();
        let n = self.num_unknowns();
        let assembly = started.elapsed();

        if let Some(threads) = settings.blas_threads {
            blas::set_threads(threads);
        }
        let started = Instant::now();
        let cpu_started = thread_cpu_time();
        let p = CscMatrix::zeros((n, n));
        let mut solver = DefaultSolver::new(
            &p,
            &data.q,
            &data.a,
            &data.b,
            &data.cones,
            settings.to_clarabel(),
        )
        .map_err(|e| ModelError::Solver(e.to_string()))?;
        solver.solve();
        let clarabel = started.elapsed();
        let clarabel_cpu = thread_cpu_time().saturating_sub(cpu_started);
        let sol = &solver.solution;

        let started = Instant::now();
        let mut checks = Vec::new();
        let mut certificate = None;
        let mut optimality = None;
        let status = match sol.status {
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                let c = verify::check_farkas(self, &sol.z, &data.rows, settings);
                let certificate_checked = c.passed;
                certificate = Some(c);
                Status::Infeasible {
                    certificate_checked,
                }
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                let c = verify::check_ray(self, &sol.x, settings);
                let certificate_checked = c.passed;
                certificate = Some(c);
                Status::DualInfeasible {
                    certificate_checked,
                }
            }
            other => {
                // Every other status comes with a point; check it even when it is not
                // accepted, so the report shows how far it is from feasible.
                checks = verify::check_point(self, &sol.x, settings);
                optimality = Some(verify::optimality(self, &sol.x, &sol.z, &data.rows));
                let all_pass = checks.iter().all(|c| c.passed());
                match other {
                    SolverStatus::Solved | SolverStatus::AlmostSolved if all_pass => {
                        Status::Verified
                    }
                    SolverStatus::Solved | SolverStatus::AlmostSolved => {
                        Status::SolvedButUnverified
                    }
                    SolverStatus::MaxIterations => Status::MaxIterations,
                    SolverStatus::MaxTime => Status::MaxTime,
                    SolverStatus::InsufficientProgress => Status::InsufficientProgress,
                    _ => Status::NumericalError,
                }
            }
        };
        let has_point = certificate.is_none();
        let verification = started.elapsed();

        // Clarabel minimises qᵀx; the report speaks of the objective as written.
        let (c0, sign) = self.objective_offset_and_sign();
        let report = Report {
            solver_status: sol.status,
            iterations: sol.iterations,
            objective: if has_point {
                self.objective_value(&sol.x)
            } else {
                f64::NAN
            },
            objective_dual: if has_point {
                sign * sol.obj_val_dual + c0
            } else {
                f64::NAN
            },
            primal_residual: sol.r_prim,
            dual_residual: sol.r_dual,
            checks,
            optimality,
            certificate,
            timing: Timing {
                assembly,
                clarabel,
                clarabel_reported: sol.solve_time,
                clarabel_cpu,
                verification,
            },
        };
        Ok(Solution {
            status,
            report,
            x: sol.x.clone(),
        })
    }
}

/// CPU time consumed by the calling thread so far (for critical-path measurements).
pub fn thread_cpu_time() -> std::time::Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid out-pointer; CLOCK_THREAD_CPUTIME_ID is supported on Linux.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    if rc != 0 {
        return std::time::Duration::ZERO;
    }
    std::time::Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}
