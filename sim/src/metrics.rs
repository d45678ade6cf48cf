//! The metrics of SPEC §8, computed from a trace (native or FMU co-simulation alike).
//!
//! Two implementations of the same figures: [`compute`] over a buffered [`Trace`] (the kept
//! reference), and [`Accumulator`], which takes the samples one at a time as a run produces them
//! and holds no sample, so a run's memory does not grow with its duration. They add the same
//! terms in the same order, so their results are bit-identical (`sim/tests/streamed_metrics.rs`
//! checks it on every paper scenario × controller).

use ftc::gains::Envelope;
use octorotor::PlantParams;
use serde::Serialize;

use crate::scenario::AFTER_FAULT;
use crate::staircase::SpillStack;
use crate::trace::{Sample, Termination, Trace};

/// One value per tracked axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Axes {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
}

/// One value per inner-loop axis.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct InnerAxes {
    pub z: f64,
    pub phi: f64,
    pub theta: f64,
    pub psi: f64,
}

/// One value per estimated fault channel.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FaultChannels<T> {
    pub fa_uz: T,
    pub fa_tau_phi: T,
    pub fa_tau_theta: T,
    pub fa_tau_psi: T,
    pub fs_z: T,
    pub fs_phi: T,
    pub fs_theta: T,
    pub fs_psi: T,
}

impl<T: Copy> FaultChannels<T> {
    fn from_array(a: [T; 8]) -> Self {
        Self {
            fa_uz: a[0],
            fa_tau_phi: a[1],
            fa_tau_theta: a[2],
            fa_tau_psi: a[3],
            fs_z: a[4],
            fs_phi: a[5],
            fs_theta: a[6],
            fs_psi: a[7],
        }
    }

    pub fn to_array(&self) -> [T; 8] {
        [
            self.fa_uz,
            self.fa_tau_phi,
            self.fa_tau_theta,
            self.fa_tau_psi,
            self.fs_z,
            self.fs_phi,
            self.fs_theta,
            self.fs_psi,
        ]
    }
}

/// Largest excursions against the Lipschitz envelope of the gains file.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EnvelopeMaxima {
    pub angle: f64,
    pub rate: f64,
    pub thrust_ratio_min: f64,
    pub thrust_ratio_max: f64,
}

/// Everything SPEC §8 asks for one controller × scenario run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    pub stable: bool,
    /// RMS error over the whole run: x, y, z, ψ against the raw reference, φ, θ against the outer
    /// loop's commands.
    pub rms: Axes,
    /// The same over t ≥ 5.5 s.
    pub rms_after_fault: Axes,
    pub max_error: Axes,
    pub max_error_after_fault: Axes,
    /// RMS error against the command-filtered reference the inner loop tracks.
    pub rms_filtered: InnerAxes,
    pub rms_filtered_after_fault: InnerAxes,
    /// RMS of f̂ − f over t ≥ 5.5 s.
    pub fault_estimate_rms: FaultChannels<f64>,
    /// Seconds after the fault onset until |f̂ − f| ≤ 0.1 max|f| for the rest of the run
    /// (None when f ≡ 0 on that channel, or when it never settles).
    pub fault_estimate_settle_time: FaultChannels<Option<f64>>,
    pub max_rotor_speed: f64,
    /// Time with at least one rotor command at 0 or Ω_max (s).
    pub saturation_time: f64,
    /// ∫ ‖u_p‖² dt.
    pub effort: f64,
    /// Total variation of u_p per second, summed over the four channels.
    pub chattering: f64,
    pub rho_bar_final: f64,
    pub envelope: EnvelopeMaxima,
    pub envelope_ok: bool,
}

/// One step of the largest |v|: a NaN sample makes it NaN (until a later sample is larger,
/// as `f64::max` ignores NaN — kept so results stay as they were).
///
/// Written without `f64::max` (whose NaN handling costs a compare and a blend more) but with
/// its results: `!(a <= m)` holds when |v| is larger, when |v| is NaN (the NaN is kept) and
/// when m is NaN (the NaN is dropped, as `max` drops it); `max_abs_step_is_max_with_nan_kept`
/// checks it against the formulation with `max`.
#[inline]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // the NaN cases are the point, see above
fn max_abs_step(m: f64, v: f64) -> f64 {
    let a = v.abs();
    if !(a <= m) { a } else { m }
}

/// Running sums of the tracking errors over one set of samples (the whole run, or t ≥ 5.5 s).
#[derive(Debug, Clone, Default)]
struct ErrorSums {
    n: usize,
    square: [f64; 6],
    largest: [f64; 6],
    filtered_square: [f64; 4],
}

impl ErrorSums {
    fn add(&mut self, s: &Sample) {
        self.add_errors(&errors(s), &filtered_errors(s));
    }

    /// A sample given by its [`errors`] and [`filtered_errors`] (computed once for both sums).
    #[inline]
    fn add_errors(&mut self, errors: &[f64; 6], filtered: &[f64; 4]) {
        self.n += 1;
        for (i, &e) in errors.iter().enumerate() {
            self.square[i] += e * e;
            self.largest[i] = max_abs_step(self.largest[i], e);
        }
        for (i, &e) in filtered.iter().enumerate() {
            self.filtered_square[i] += e * e;
        }
    }

    fn rms(&self, square: f64) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (square / self.n as f64).sqrt()
        }
    }
}

/// Tracking errors of one sample: x, y, z, φ, θ, ψ.
fn errors(s: &Sample) -> [f64; 6] {
    let x = &s.plant.x_true;
    [
        x[0] - s.reference[0],
        x[1] - s.reference[1],
        x[2] - s.reference[2],
        x[3] - s.controller.att_cmd[0],
        x[4] - s.controller.att_cmd[1],
        x[5] - s.reference[3],
    ]
}

/// Errors against the filtered inner-loop reference: z, φ, θ, ψ.
fn filtered_errors(s: &Sample) -> [f64; 4] {
    let x = &s.plant.x_true;
    std::array::from_fn(|i| x[2 + i] - s.controller.x_ref[i])
}

/// f̂ − f on the eight estimated channels.
fn estimate_errors(s: &Sample) -> [f64; 8] {
    std::array::from_fn(|i| estimate_error(s, i))
}

/// f̂ − f on estimated channel `i` (fa_uz … fa_tau_psi, then fs_z … fs_psi).
fn estimate_error(s: &Sample, i: usize) -> f64 {
    let c = &s.controller;
    let p = &s.plant;
    if i < 4 {
        c.fa_hat[i] - p.fa_true[i]
    } else {
        c.fs_hat[i - 4] - p.fs_true[2 + i - 4]
    }
}

fn true_faults(s: &Sample) -> [f64; 8] {
    std::array::from_fn(|i| {
        if i < 4 {
            s.plant.fa_true[i]
        } else {
            s.plant.fs_true[2 + i - 4]
        }
    })
}

fn axes<F: Fn(usize) -> f64>(f: F) -> Axes {
    Axes {
        x: f(0),
        y: f(1),
        z: f(2),
        phi: f(3),
        theta: f(4),
        psi: f(5),
    }
}

fn inner_axes<F: Fn(usize) -> f64>(f: F) -> InnerAxes {
    InnerAxes {
        z: f(0),
        phi: f(1),
        theta: f(2),
        psi: f(3),
    }
}

/// Computes the metrics of a run. `fault_time` is the scenario's onset (None for fault-free).
pub fn compute(
    trace: &Trace,
    params: &PlantParams,
    envelope: &Envelope,
    fault_time: Option<f64>,
) -> Metrics {
    let samples = &trace.samples;
    let h = trace.step;
    let omega_max = params.omega_max;
    let saturated = |s: &Sample| {
        s.controller
            .omega_cmd
            .iter()
            .any(|&w| w <= 1e-9 * omega_max || w >= omega_max * (1.0 - 1e-9))
    };

    // One pass over the samples for every sum and extreme: a run's samples are ~25 MB, and a
    // pass per figure made the metrics a fifth of a sweep run's time (docs/performance.md).
    // Each accumulator still sums in sample order, so the figures are what a pass each gave.
    let mut all = ErrorSums::default();
    let mut after = ErrorSums::default();
    let mut estimate_square = [0.0; 8];
    let mut largest_fault = [0.0f64; 8];
    let (mut finite, mut bounded) = (true, true);
    let mut saturated_samples = 0usize;
    let (mut effort, mut variation, mut max_rotor_speed) = (0.0, 0.0, 0.0f64);
    let mut previous: Option<&Sample> = None;
    let mut env = EnvelopeMaxima {
        angle: 0.0,
        rate: 0.0,
        thrust_ratio_min: f64::INFINITY,
        thrust_ratio_max: f64::NEG_INFINITY,
    };
    for s in samples {
        all.add(s);
        if s.t >= AFTER_FAULT - 1e-9 {
            after.add(s);
            for (i, e) in estimate_errors(s).into_iter().enumerate() {
                estimate_square[i] += e * e;
            }
        }
        for (i, f) in true_faults(s).into_iter().enumerate() {
            largest_fault[i] = max_abs_step(largest_fault[i], f);
        }
        let x = &s.plant.x_true;
        finite &= x.iter().chain(s.plant.y.iter()).all(|v| v.is_finite())
            && s.controller
                .u
                .iter()
                .chain(s.controller.omega_cmd.iter())
                .all(|v| v.is_finite());
        bounded &= (x[2] - s.reference[2]).abs() < 5.0
            && x[3].abs() < std::f64::consts::FRAC_PI_2
            && x[4].abs() < std::f64::consts::FRAC_PI_2;
        saturated_samples += usize::from(saturated(s));
        effort += s.controller.u.norm_squared();
        if let Some(p) = previous {
            variation += (s.controller.u - p.controller.u).abs().sum();
        }
        previous = Some(s);
        max_rotor_speed = s
            .controller
            .omega_cmd
            .iter()
            .copied()
            .fold(max_rotor_speed, f64::max);
        env.angle = [x[3], x[4]].into_iter().fold(env.angle, max_abs_step);
        env.rate = [x[9], x[10], x[11]]
            .into_iter()
            .fold(env.rate, max_abs_step);
        let thrust_ratio = (s.controller.u[0] + params.g) / params.g;
        env.thrust_ratio_min = env.thrust_ratio_min.min(thrust_ratio);
        env.thrust_ratio_max = env.thrust_ratio_max.max(thrust_ratio);
    }
    let stable = finite && bounded && trace.termination == Termination::Completed;

    let fault_estimate_rms =
        FaultChannels::from_array(std::array::from_fn(|i| after.rms(estimate_square[i])));
    let settle = std::array::from_fn(|i| {
        let largest = largest_fault[i];
        if largest == 0.0 || samples.is_empty() {
            return None;
        }
        let tolerance = 0.1 * largest;
        let last_violation = samples.iter().rposition(|s| {
            // NaN counts as a violation.
            let error = estimate_error(s, i).abs();
            error.is_nan() || error > tolerance
        });
        let settled_at = match last_violation {
            None => samples[0].t,
            Some(k) if k + 1 < samples.len() => samples[k + 1].t,
            Some(_) => return None,
        };
        Some((settled_at - fault_time.unwrap_or(0.0)).max(0.0))
    });

    let saturation_time = saturated_samples as f64 * h;
    let effort = effort * h;
    let span = (samples.len().max(2) - 1) as f64 * h;

    let envelope_ok = env.angle <= envelope.angle_max
        && env.rate <= envelope.rate_max
        && env.thrust_ratio_min >= envelope.thrust_ratio_min
        && env.thrust_ratio_max <= envelope.thrust_ratio_max;

    Metrics {
        stable,
        rms: axes(|i| all.rms(all.square[i])),
        rms_after_fault: axes(|i| after.rms(after.square[i])),
        max_error: axes(|i| all.largest[i]),
        max_error_after_fault: axes(|i| after.largest[i]),
        rms_filtered: inner_axes(|i| all.rms(all.filtered_square[i])),
        rms_filtered_after_fault: inner_axes(|i| after.rms(after.filtered_square[i])),
        fault_estimate_rms,
        fault_estimate_settle_time: FaultChannels::from_array(settle),
        max_rotor_speed,
        saturation_time,
        effort,
        chattering: variation / span,
        rho_bar_final: samples.last().map_or(0.0, |s| s.controller.rho_bar),
        envelope: env,
        envelope_ok,
    }
}

/// The settle time of one estimated channel over a stream, exactly as [`compute`] finds it from
/// the whole trace: the last sample with |f̂ − f| > 0.1 max|f| (or NaN) decides it, but max|f| is
/// known only at the end. So this keeps the candidates for "last violation": the samples whose
/// error is larger than every later error (a strictly decreasing staircase — for any final
/// tolerance the last violation is the last step above it), dropping those at or below the
/// tolerance the faults seen so far already imply (max|f| only grows). On a channel without a
/// fault the staircase grows while the estimate error keeps decreasing (thousands of entries in
/// a 25 s run), so it lives in a [`SpillStack`]: 64 kB in memory, the rest in a temporary file.
#[derive(Debug, Clone)]
struct SettleTracker {
    /// (|error|, t of the next sample), errors strictly decreasing from the bottom up and all
    /// larger than `pending`.
    staircase: SpillStack,
    /// The newest sample's |error| when it is a candidate, NaN when it is not (a candidate is
    /// never NaN): it waits here for the next sample's time, and the next sample decides whether
    /// it goes on the staircase or is dropped, so a decreasing error (the common case) costs one
    /// comparison and one push.
    pending: f64,
    /// The newest sample with a NaN error (a violation at any tolerance): t of the next sample.
    last_nan: Option<Option<f64>>,
    /// The previous sample's error was NaN: it waits for this sample's time.
    nan_waiting: bool,
}

impl Default for SettleTracker {
    fn default() -> Self {
        SettleTracker {
            staircase: SpillStack::default(),
            pending: f64::NAN,
            last_nan: None,
            nan_waiting: false,
        }
    }
}

impl SettleTracker {
    /// Sample `t` with |error| `error`, max|f| so far `largest`.
    #[inline]
    fn push(&mut self, t: f64, error: f64, largest: f64) {
        if self.nan_waiting {
            self.nan_waiting = false;
            self.last_nan = Some(Some(t));
        }
        if error.is_nan() {
            // A NaN removes nothing: the waiting candidate stays a candidate.
            let waiting = std::mem::replace(&mut self.pending, f64::NAN);
            if !waiting.is_nan() {
                self.staircase.push((waiting, t));
            }
            self.last_nan = Some(None);
            self.nan_waiting = true;
            return;
        }
        let waiting = std::mem::replace(&mut self.pending, f64::NAN);
        if waiting > error {
            // Every step below it is larger still: nothing to pop.
            self.staircase.push((waiting, t));
        } else {
            // The waiting candidate (if any) is dropped, and the steps it does not exceed.
            while self.staircase.last().is_some_and(|(e, _)| e <= error) {
                self.staircase.pop();
            }
        }
        // Not a violation at the current tolerance, so at none to come (max|f| only grows;
        // with a NaN max|f| the comparison is false, and then nothing is dropped).
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // true for a NaN max|f|, see above
        if !(error <= 0.1 * largest) {
            self.pending = error;
        }
    }

    /// The time the run settled on this channel: the sample after the last violation, the
    /// first sample's time when nothing violated, None when the last sample violated.
    fn settled_at(&self, tolerance: f64, first_t: f64) -> Option<f64> {
        // Some(None): the last sample violated (it has no next sample).
        let by_error = if self.pending > tolerance {
            Some(None)
        } else {
            self.staircase
                .find_from_top(|&(e, _)| e > tolerance)
                .map(|(_, next)| Some(next))
        };
        // The later of the two violations decides; a later violation has a later next time,
        // and "no next sample" (None) is the latest of all.
        let later = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (None, _) | (_, None) => None,
            (Some(a), Some(b)) => Some(a.max(b)),
        };
        match (by_error, self.last_nan) {
            (None, None) => Some(first_t),
            (Some(a), None) | (None, Some(a)) => a,
            (Some(a), Some(b)) => later(a, b),
        }
    }
}

/// The metrics of a run computed as its samples arrive ([`compute`]'s figures, bit for bit,
/// without holding the samples): `push` every sample in order, then `finish`.
#[derive(Debug, Clone)]
pub struct Accumulator {
    step: f64,
    omega_max: f64,
    g: f64,
    n: usize,
    first_t: Option<f64>,
    all: ErrorSums,
    after: ErrorSums,
    estimate_square: [f64; 8],
    largest_fault: [f64; 8],
    finite: bool,
    bounded: bool,
    saturated_samples: usize,
    effort: f64,
    variation: f64,
    max_rotor_speed: f64,
    previous_u: Option<nalgebra::Vector4<f64>>,
    rho_bar_last: Option<f64>,
    env: EnvelopeMaxima,
    settle: [SettleTracker; 8],
}

impl Accumulator {
    /// Metrics of a run with communication step `step` of a plant with `params` (g, Ω_max).
    pub fn new(step: f64, params: &PlantParams) -> Self {
        Accumulator {
            step,
            omega_max: params.omega_max,
            g: params.g,
            n: 0,
            first_t: None,
            all: ErrorSums::default(),
            after: ErrorSums::default(),
            estimate_square: [0.0; 8],
            largest_fault: [0.0; 8],
            finite: true,
            bounded: true,
            saturated_samples: 0,
            effort: 0.0,
            variation: 0.0,
            max_rotor_speed: 0.0,
            previous_u: None,
            rho_bar_last: None,
            env: EnvelopeMaxima {
                angle: 0.0,
                rate: 0.0,
                thrust_ratio_min: f64::INFINITY,
                thrust_ratio_max: f64::NEG_INFINITY,
            },
            settle: Default::default(),
        }
    }

    /// Samples taken so far.
    pub fn samples(&self) -> usize {
        self.n
    }

    /// Entries the settle-time trackers hold (their only state that is not of a fixed size),
    /// and how many of them are in memory (the rest are in their temporary files).
    pub fn retained(&self) -> (usize, usize) {
        self.settle.iter().fold((0, 0), |(all, memory), s| {
            (all + s.staircase.len(), memory + s.staircase.in_memory())
        })
    }

    /// The first I/O error of the settle-time trackers' temporary files: the settle times are
    /// then not to be trusted.
    pub fn error(&self) -> Option<&str> {
        self.settle.iter().find_map(|s| s.staircase.error())
    }

    /// The next sample of the run. Every term is [`compute`]'s, added in the same order.
    pub fn push(&mut self, s: &Sample) {
        self.n += 1;
        self.first_t.get_or_insert(s.t);
        let (errors, filtered) = (errors(s), filtered_errors(s));
        self.all.add_errors(&errors, &filtered);
        let estimates = estimate_errors(s);
        if s.t >= AFTER_FAULT - 1e-9 {
            self.after.add_errors(&errors, &filtered);
            for (i, e) in estimates.into_iter().enumerate() {
                self.estimate_square[i] += e * e;
            }
        }
        for (i, f) in true_faults(s).into_iter().enumerate() {
            self.largest_fault[i] = max_abs_step(self.largest_fault[i], f);
        }
        for (i, tracker) in self.settle.iter_mut().enumerate() {
            tracker.push(s.t, estimates[i].abs(), self.largest_fault[i]);
        }
        let x = &s.plant.x_true;
        // v·0 is ±0 for a finite v and NaN for ±∞ or NaN, so one branch-free sum per vector
        // gives `compute`'s verdict (`all(is_finite)`) at a fraction of its cost.
        let non_finite = |v: &[f64]| v.iter().fold(0.0, |z, &v| z + v * 0.0);
        let zero = non_finite(x.as_slice())
            + non_finite(s.plant.y.as_slice())
            + non_finite(s.controller.u.as_slice())
            + non_finite(s.controller.omega_cmd.as_slice());
        self.finite &= zero == 0.0;
        self.bounded &= (x[2] - s.reference[2]).abs() < 5.0
            && x[3].abs() < std::f64::consts::FRAC_PI_2
            && x[4].abs() < std::f64::consts::FRAC_PI_2;
        let omega_max = self.omega_max;
        let saturated = s
            .controller
            .omega_cmd
            .iter()
            .any(|&w| w <= 1e-9 * omega_max || w >= omega_max * (1.0 - 1e-9));
        self.saturated_samples += usize::from(saturated);
        self.effort += s.controller.u.norm_squared();
        if let Some(p) = self.previous_u {
            self.variation += (s.controller.u - p).abs().sum();
        }
        self.previous_u = Some(s.controller.u);
        self.max_rotor_speed = s
            .controller
            .omega_cmd
            .iter()
            .copied()
            .fold(self.max_rotor_speed, f64::max);
        let env = &mut self.env;
        env.angle = [x[3], x[4]].into_iter().fold(env.angle, max_abs_step);
        env.rate = [x[9], x[10], x[11]]
            .into_iter()
            .fold(env.rate, max_abs_step);
        let thrust_ratio = (s.controller.u[0] + self.g) / self.g;
        env.thrust_ratio_min = env.thrust_ratio_min.min(thrust_ratio);
        env.thrust_ratio_max = env.thrust_ratio_max.max(thrust_ratio);
        self.rho_bar_last = Some(s.controller.rho_bar);
    }

    /// The metrics of the samples pushed, for a run that ended with `termination`.
    pub fn finish(
        &self,
        termination: &Termination,
        envelope: &Envelope,
        fault_time: Option<f64>,
    ) -> Metrics {
        let (all, after, h, env) = (&self.all, &self.after, self.step, self.env);
        let stable = self.finite && self.bounded && *termination == Termination::Completed;
        let fault_estimate_rms =
            FaultChannels::from_array(std::array::from_fn(|i| after.rms(self.estimate_square[i])));
        let settle = std::array::from_fn(|i| {
            let largest = self.largest_fault[i];
            let first_t = self.first_t?;
            if largest == 0.0 {
                return None;
            }
            let settled_at = self.settle[i].settled_at(0.1 * largest, first_t)?;
            Some((settled_at - fault_time.unwrap_or(0.0)).max(0.0))
        });
        let span = (self.n.max(2) - 1) as f64 * h;
        let envelope_ok = env.angle <= envelope.angle_max
            && env.rate <= envelope.rate_max
            && env.thrust_ratio_min >= envelope.thrust_ratio_min
            && env.thrust_ratio_max <= envelope.thrust_ratio_max;
        Metrics {
            stable,
            rms: axes(|i| all.rms(all.square[i])),
            rms_after_fault: axes(|i| after.rms(after.square[i])),
            max_error: axes(|i| all.largest[i]),
            max_error_after_fault: axes(|i| after.largest[i]),
            rms_filtered: inner_axes(|i| all.rms(all.filtered_square[i])),
            rms_filtered_after_fault: inner_axes(|i| after.rms(after.filtered_square[i])),
            fault_estimate_rms,
            fault_estimate_settle_time: FaultChannels::from_array(settle),
            max_rotor_speed: self.max_rotor_speed,
            saturation_time: self.saturated_samples as f64 * h,
            effort: self.effort * h,
            chattering: self.variation / span,
            rho_bar_final: self.rho_bar_last.unwrap_or(0.0),
            envelope: env,
            envelope_ok,
        }
    }
}

/// [`compute`] through the [`Accumulator`]: the streamed figures of a buffered trace.
pub fn compute_streamed(
    trace: &Trace,
    params: &PlantParams,
    envelope: &Envelope,
    fault_time: Option<f64>,
) -> Metrics {
    let mut acc = Accumulator::new(trace.step, params);
    for s in &trace.samples {
        acc.push(s);
    }
    acc.finish(&trace.termination, envelope, fault_time)
}

#[cfg(test)]
mod tests {
    use super::max_abs_step;

    /// The formulation `max_abs_step` had: NaN from a NaN sample, otherwise `f64::max`.
    fn with_max(m: f64, v: f64) -> f64 {
        if v.is_nan() { f64::NAN } else { m.max(v.abs()) }
    }

    #[test]
    fn max_abs_step_is_max_with_nan_kept() {
        let values = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.5,
            -7.0,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        for &m in values.iter().filter(|m| m.is_nan() || **m >= 0.0) {
            for &v in &values {
                let (got, want) = (max_abs_step(m, v), with_max(m, v));
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "max_abs_step({m}, {v}) = {got}, want {want}"
                );
            }
        }
    }
}
