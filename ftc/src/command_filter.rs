//! Second-order command filter (SPEC §6): ẍ_f = ω² (r − x_f) − 2ζω ẋ_f.
//!
//! It turns steps and the outer loop's attitude commands into references with rates and
//! accelerations, the feed-forward u_ff = B_τ⁻¹ r̈ needs (SPEC §3, correction 5).

/// Natural frequency and damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandFilter {
    pub omega: f64,
    pub zeta: f64,
}

impl Default for CommandFilter {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl CommandFilter {
    /// SPEC §6's filter.
    pub const DEFAULT: CommandFilter = CommandFilter {
        omega: 15.0,
        zeta: 1.0,
    };
}

impl CommandFilter {
    /// Acceleration of the filter at state (position, rate) with input r.
    pub fn acceleration(&self, position: f64, rate: f64, input: f64) -> f64 {
        self.omega * self.omega * (input - position) - 2.0 * self.zeta * self.omega * rate
    }
}
