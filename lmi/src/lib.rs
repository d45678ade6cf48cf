//! # lmi — a small LMI modelling layer over Clarabel
//!
//! Matrix variables, affine matrix expressions in them, named constraints (LMIs, equalities,
//! bounds), a linear objective; [`Model::solve`] hands the problem to
//! [Clarabel](https://clarabel.org) and then **checks the answer independently**: every LMI
//! is assembled from the returned values and its extreme eigenvalue computed with nalgebra's
//! symmetric eigensolver, every equality's residual is measured, and an infeasibility report
//! has its Farkas ray checked. The result is a [`Status`] plus a [`Report`].
//!
//! ## Worked example: a stabilising state feedback
//!
//! For the double integrator `ẋ = A x + B u`, find `Q ⪰ I` and `W` with
//! `He(A Q − B W) + 2α Q ⪯ −ε I` (decay rate α), keeping `W Wᵀ ⪯ k I` by a Schur complement
//! with k minimised; then `F = W Q⁻¹` places the eigenvalues of `A − B F` left of −α.
//!
//! ```
//! use lmi::{Cell, Expr, Model, Settings, Status};
//! use nalgebra::dmatrix;
//!
//! let a = dmatrix![0.0, 1.0; 0.0, 0.0];
//! let b = dmatrix![0.0; 1.0];
//! let alpha = 0.5;
//!
//! let mut m = Model::new();
//! let q = m.symmetric("Q", 2);
//! let w = m.matrix("W", 1, 2);
//! let k = m.scalar("k");
//!
//! m.nsd("decay", (&a * q - &b * w).he() + 2.0 * alpha * q, 1e-6)?;
//! m.psd("Q bound", q - Expr::identity(2), 0.0)?;
//! // [[k I, W], [*, I]] ⪰ 0  ⇔  W Wᵀ ⪯ k I
//! m.psd(
//!     "gain bound",
//!     Expr::block([
//!         [Cell::from(k.times_identity(1)), Cell::from(w)],
//!         [Cell::Star, Cell::from(Expr::identity(2))],
//!     ]),
//!     0.0,
//! )?;
//! m.minimize(k)?;
//!
//! let sol = m.solve(&Settings::default())?;
//! assert_eq!(sol.status, Status::Verified);
//! println!("{sol}"); // status, Clarabel's numbers, one line per constraint
//!
//! let f = sol.value(w) * sol.value(q).try_inverse().unwrap();
//! let closed = &a - &b * &f;
//! // Schur with an iteration limit (`complex_eigenvalues()` has none).
//! let schur = nalgebra::linalg::Schur::try_new(closed, 1e-12, 10_000).unwrap();
//! let ev = schur.complex_eigenvalues();
//! let worst = ev.iter().map(|l| l.re).fold(f64::MIN, f64::max);
//! assert!(worst < -alpha + 1e-6);
//! let decay = sol.report.check("decay").unwrap();
//! assert!(decay.passed() && decay.achieved_margin().unwrap() >= 0.5e-6);
//! # Ok::<(), lmi::ModelError>(())
//! ```
//!
//! ## The pieces
//!
//! - **Variables** ([`Model::symmetric`], [`Model::matrix`], [`Model::scalar`]) return a
//!   [`Var`] handle. A symmetric n×n variable has n(n+1)/2 unknowns.
//! - **Expressions** ([`Expr`]) are affine in the unknowns: `+`, `−`, `f64 ·`, constant ·
//!   X and X · constant (`&DMatrix * x`, `x * &DMatrix`), [`Expr::t`], [`Expr::he`]
//!   (`X + Xᵀ`), [`Expr::trace`], [`Expr::times_identity`] / [`Expr::times_matrix`] for a
//!   scalar unknown times a constant (`−λ I`, `λ B Bᵀ`), and [`Expr::block`] for block
//!   matrices with [`Cell::Star`] (the transposed mirror) and [`Cell::Zero`]. Constant
//!   matrices and variables convert into expressions wherever one is expected.
//! - **Constraints**, each with a name used in errors and reports:
//!   [`Model::psd`] `expr ⪰ m·I`, [`Model::nsd`] `expr ⪯ −m·I`, [`Model::equal`]
//!   `lhs = rhs` (any shape), [`Model::ge`] / [`Model::le`] entrywise bounds. An LMI whose
//!   expression is not symmetric (beyond round-off, [`SYMMETRY_TOL`]) is a
//!   [`ModelError::NotSymmetric`] naming the LMI and the offending unknown; it is never
//!   symmetrised silently.
//! - **Objective**: [`Model::minimize`] / [`Model::maximize`] of a 1×1 expression.
//! - **Settings** ([`Settings::builder`]): Clarabel's tolerances and limits (defaults:
//!   Clarabel's own, quiet) and the verification tolerances.
//! - **Results** ([`Solution`]): [`Status`], [`Report`] (Clarabel's status, iterations,
//!   objective, the time split, a [`Check`] per constraint, a [`Certificate`] after an
//!   infeasibility report), and [`Solution::value`] / [`Solution::scalar`] /
//!   [`Solution::eval`] for the values.
//! - **Bisection** ([`bisect`]) of a scalar parameter, where only a verified solve counts as
//!   feasible.
//!
//! ## Conventions
//!
//! - **Margins.** `psd(name, X, m)` is `X ⪰ m I`, `nsd(name, X, m)` is `X ⪯ −m I`; a strict
//!   LMI is imposed with a small m > 0 (SPEC §5: ε_m = 1e-6), a bound such as `P ⪰ I` with
//!   m = 1 or as `psd(P − I, 0)`. The achieved margin (`λ_min(X)`, resp. `−λ_max(X)`) is
//!   accepted down to `m − `[`Settings::margin_tol`]` · max(1, σ)` (default 1e-8; σ is the
//!   size of the terms that make up X, see the setting), but a strict margin never below
//!   [`Settings::margin_keep`]` · m` (default ½): a verified strict LMI is strictly
//!   definite whatever the size of X.
//! - **Clarabel's PSD cone** takes the upper triangle by columns with the off-diagonal
//!   entries scaled by √2 (`svec`, so that `svec(X)ᵀ svec(Y) = tr(XY)`); the module `cone`
//!   holds that convention and a test pins it against Clarabel itself.
//! - **`AlmostSolved`** is accepted only when the independent check passes, like `Solved`.
//! - **Infeasibility**: Clarabel's form is `min qᵀx s.t. Ax + s = b, s ∈ K`; a Farkas ray
//!   z ∈ K* with `Aᵀz = 0`, `bᵀz < 0` proves that no x exists. The check projects z onto K*
//!   (the PSD cone is self-dual: eigenvalues of the un-scaled matrix clipped at 0), evaluates
//!   `bᵀz` and `Aᵀz` from the model's own expressions, and passes when
//!   `‖Aᵀz‖∞ ≤ `[`Settings::certificate_tol`]` · |bᵀz|` (default 1e-6): no point with
//!   `‖x‖₁ < 10⁶` is then feasible ([`Certificate::exclusion_radius`]).
//!
//! ## Numerical notes (measured with the tests of this crate)
//!
//! - **Accuracy at default tolerances (1e-8).** Binding constraints come back within
//!   ~1e-9 … 5e-8 of their requested margin, on either side (the Schur test's non-strict LMI
//!   at −5.2e-8); the min-trace Lyapunov P matches the Kronecker solution to 1e-9 relative
//!   (1e-13 with tolerances of 1e-11); `t = ‖M‖₂²` to 6e-8 relative. Compare answers with
//!   tolerances ≥ 1e-7 relative, or tighten [`SettingsBuilder::gap_tolerance`] and
//!   [`SettingsBuilder::feasibility_tolerance`].
//! - **Strict margins against the solver's tolerance.** ε_m = 1e-6 is above Clarabel's
//!   absolute accuracy on small matrices but not on large ones (σ ≈ 1e3 makes the round-off
//!   allowance 1e-5); the `margin_keep` floor keeps a verified strict LMI strictly definite
//!   either way. On the 28×28 design-B observer LMI the binding margin came back at
//!   1.000001e-6.
//! - **Non-unique optima.** A feasibility problem returns an interior point; an optimum
//!   that is not unique returns some point of the optimal face, which moves with round-off.
//!   OpenBLAS's thread count changes that round-off (the design-B P₁ moved by 0.5 % between
//!   1 and 2 threads), hence [`Settings::blas_threads`] = 1 by default; a solve then repeats
//!   bit for bit on one machine. Across machines OpenBLAS's CPU-specific kernels still
//!   differ (pin them with `OPENBLAS_CORETYPE` if bitwise agreement is needed).
//! - **Near a feasibility threshold** the certificates weaken: at α = 0.700073 (7e-5 above
//!   the decay-rate threshold) Clarabel reported `PrimalInfeasible` with an exclusion
//!   radius of only 1.2e5, which is [`Status::Infeasible`]` { certificate_checked: false }`.
//!   [`bisect`] treats everything but `Verified` as "not shown feasible" and found the
//!   threshold 0.7 to 5e-5. Bisect a scale spanning decades on its logarithm.
//! - **Statuses seen** in the tests: `Solved`, `PrimalInfeasible`, `DualInfeasible`;
//!   `AlmostSolved` did not occur.
//! - **Eigenvalues of designed closed loops**: nalgebra's `complex_eigenvalues()` iterates
//!   without a limit and did not return on the design-B `A − LC` (a four-fold eigenvalue);
//!   use `Schur::try_new(m, 1e-12, max_iter)` as the tests do.
//! - **Speed**: Clarabel's solver is generic and is compiled inside this crate, so the
//!   workspace builds `lmi` at opt-level 3 in the dev profile too; the design-B observer
//!   (165 unknowns, LMIs of 28 and 16) takes about 0.15–0.2 s.
//!
//! ## Building: Clarabel's SDP code over the system OpenBLAS
//!
//! Clarabel's PSD cone needs BLAS and LAPACK. This crate enables Clarabel's `sdp` feature
//! together with `blas-src` and `lapack-src` *without* a backend, so no BLAS crate is
//! compiled or downloaded, and its `build.rs` links the system OpenBLAS found by
//! pkg-config (`-lopenblas`; Debian's libopenblas carries LAPACK too). Clarabel's own
//! `sdp-openblas` feature is not used: it builds `openblas-src`, whose build dependencies
//! include an HTTP/TLS stack for fetching OpenBLAS sources. Only this crate (and crates that
//! depend on it) link BLAS; the workspace's `clarabel` entry has no BLAS feature, so the
//! FMU cdylibs never link it.
//!
//! Debian 12 packages: `libopenblas-dev` and `pkg-config` (`apt-get install -y
//! libopenblas-dev pkg-config`); `libopenblas-dev` pulls in the runtime `libgfortran5`.
//! `libgfortran-12-dev` is needed only to link OpenBLAS statically, which this crate does
//! not do. Without them the build stops with a message naming these packages, not with a
//! linker error.
//!
//! Clarabel 0.11.1 does not compile without its `serde` feature (its `SolverError` names
//! `serde_json`), so the workspace's `clarabel` entry enables `serde` (and nothing else).

mod bisect;
mod blas;
mod cone;
mod error;
mod expr;
mod model;
mod settings;
mod solution;
mod solve;
mod verify;

pub use bisect::{BisectOutcome, BisectStep, Bisection, bisect, bisect_speculative};
pub use clarabel::solver::SolverStatus;
pub use error::ModelError;
pub use expr::{Cell, Expr, Var, VarKind};
pub use model::{Model, SYMMETRY_TOL, Sense};
pub use settings::{Settings, SettingsBuilder};
pub use solution::{
    Certificate, CertificateKind, Check, MarginKind, Optimality, Report, Solution, Status, Timing,
};
pub use solve::thread_cpu_time;

#[cfg(test)]
mod tests {
    /// min x s.t. [[x, 1/√2], [1/√2, x]] ⪰ 0, written directly in Clarabel's data: pins
    /// the √2 scaling of off-diagonal triangle entries that `cone` assumes, against Clarabel
    /// itself (and exercises the OpenBLAS link).
    #[test]
    fn clarabel_scales_off_diagonal_triangle_entries_by_sqrt2() {
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::*;
        let p = CscMatrix::<f64>::zeros((1, 1));
        let a = CscMatrix::new_from_triplets(3, 1, vec![0, 2], vec![0, 0], vec![-1.0, -1.0]);
        let b = [0.0, 1.0, 0.0];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .unwrap();
        let mut s =
            DefaultSolver::new(&p, &[1.0], &a, &b, &[PSDTriangleConeT(2)], settings).unwrap();
        s.solve();
        assert_eq!(s.solution.status, SolverStatus::Solved);
        assert!((s.solution.x[0] - 0.5f64.sqrt()).abs() < 1e-7);
    }
}
