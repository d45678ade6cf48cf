//! The controller's tunable scalars (SPEC §4–§6), all parameters of the controller FMU.

use crate::command_filter::CommandFilter;

/// The one table of the controllers: every controller kind with its code (the FMU parameter
/// `controller`), its name, what the FMU's description adds to the name, and the variants the
/// study runs of it (a name, whether the sliding term u_n is applied, whether `octoftc paper`
/// compares it). Every list that names the controllers is derived from it — the kinds and their
/// codes and names, the FMU variable's maximum and description, [`Variant::EVERY`] and
/// [`Variant::STUDY`] (the runner's and the platform stages' lists) — so a new variant is one
/// row here, and a kind the control law handles but this table misses does not compile (the
/// `match`es over [`ControllerKind`] are exhaustive).
macro_rules! controllers {
    ($(
        $(#[$doc:meta])*
        $kind:ident = $code:literal, $name:literal, $note:literal,
            [$($variant:literal: smc $smc:literal, study $study:literal);+ $(;)?]
    );+ $(;)?) => {
        /// Which controller runs (the FMU's `controller` codes).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum ControllerKind {
            $($(#[$doc])* $kind),+
        }

        impl ControllerKind {
            /// Every kind, in code order.
            pub const ALL: [ControllerKind; [$($code),+].len()] = [$(ControllerKind::$kind),+];

            /// The largest code (the FMU variable's `max`).
            pub const MAX_CODE: i32 = [$($code),+].len() as i32 - 1;

            /// The codes and names, for messages: "0 proposed, 1 proposed-augmented, …".
            pub const CODES: &'static str = controllers!(@codes $($code $name "")+);

            /// The FMU variable `controller`'s description: every code with its name and note.
            pub const FMU_DESCRIPTION: &'static str =
                concat!("Controller: ", controllers!(@codes $($code $name $note)+));

            pub const fn code(self) -> i32 {
                match self {
                    $(ControllerKind::$kind => $code),+
                }
            }

            pub fn from_code(code: i32) -> Option<Self> {
                Self::ALL.into_iter().find(|k| k.code() == code)
            }

            pub const fn name(self) -> &'static str {
                match self {
                    $(ControllerKind::$kind => $name),+
                }
            }

            pub fn from_name(name: &str) -> Option<Self> {
                Self::ALL.into_iter().find(|k| k.name() == name)
            }
        }

        impl Variant {
            /// Every variant, kind by kind.
            pub const EVERY: [Variant; [$($($variant),+),+].len()] = [$($(Variant {
                name: $variant,
                kind: ControllerKind::$kind,
                smc_enabled: $smc,
                study: $study,
            }),+),+];
        }
    };
    (@codes $code:literal $name:literal $note:literal) => {
        concat!($code, " ", $name, $note)
    };
    (@codes $code:literal $name:literal $note:literal $($c:literal $n:literal $t:literal)+) => {
        concat!($code, " ", $name, $note, ", ", controllers!(@codes $($c $n $t)+))
    };
}

/// A controller of the study: a kind, and whether the proposed law's sliding term is on
/// (`proposed-nosmc` measures what it contributes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Variant {
    pub name: &'static str,
    pub kind: ControllerKind,
    pub smc_enabled: bool,
    /// Whether `octoftc paper` (and the platform stages) compare it.
    pub study: bool,
}

controllers! {
    /// 0: the proposed FTC with observer design B (partitioned).
    Proposed = 0, "proposed", " (observer design B, partitioned)",
        ["proposed": smc true, study true; "proposed-nosmc": smc false, study true];
    /// 1: the proposed FTC with observer design A (augmented).
    ProposedAugmented = 1, "proposed-augmented", " (observer design A)",
        ["proposed-augmented": smc true, study true;
         "proposed-augmented-nosmc": smc false, study false];
    /// 2: FTC-I, adaptive sliding mode without fault information.
    Ftc1 = 2, "ftc1", "", ["ftc1": smc true, study true];
    /// 3: FTC-II, the shared fault estimator with an H∞ state feedback.
    Ftc2 = 3, "ftc2", "", ["ftc2": smc true, study true];
    /// 4: nominal state feedback on the raw measurements.
    Nominal = 4, "nominal", "", ["nominal": smc true, study true];
}

impl Variant {
    /// How many variants the study compares.
    pub const STUDY_LEN: usize = {
        let (mut n, mut i) = (0, 0);
        while i < Self::EVERY.len() {
            if Self::EVERY[i].study {
                n += 1;
            }
            i += 1;
        }
        n
    };

    /// The variants `octoftc paper` compares, in the table's order.
    pub const STUDY: [Variant; Self::STUDY_LEN] = {
        let mut out = [Self::EVERY[0]; Self::STUDY_LEN];
        let (mut k, mut i) = (0, 0);
        while i < Self::EVERY.len() {
            if Self::EVERY[i].study {
                out[k] = Self::EVERY[i];
                k += 1;
            }
            i += 1;
        }
        out
    };

    /// The names of the study's variants (the runs of the platform stages).
    pub const STUDY_NAMES: [&'static str; Self::STUDY_LEN] = {
        let mut out = [""; Self::STUDY_LEN];
        let mut i = 0;
        while i < Self::STUDY_LEN {
            out[i] = Self::STUDY[i].name;
            i += 1;
        }
        out
    };

    /// The variant of `kind` with the sliding term on (`smc_enabled`) or off, if the table has
    /// one.
    pub fn of(kind: ControllerKind, smc_enabled: bool) -> Option<Self> {
        Self::EVERY
            .into_iter()
            .find(|v| v.kind == kind && v.smc_enabled == smc_enabled)
    }

    /// The variant of `kind` with the sliding term on: every kind has one.
    pub fn new(kind: ControllerKind) -> Self {
        Self::of(kind, true).expect("every kind has a variant with the sliding term on")
    }

    /// The variant's name (as the field, for callers that take it by method).
    pub const fn name(&self) -> &'static str {
        self.name
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::EVERY.into_iter().find(|v| v.name == name)
    }

    /// Every name [`Variant::from_name`] accepts, the study's first, for error messages.
    #[cfg(feature = "std")]
    pub fn names() -> Vec<&'static str> {
        let (study, rest): (Vec<_>, Vec<_>) = Self::EVERY.into_iter().partition(|v| v.study);
        study.into_iter().chain(rest).map(|v| v.name).collect()
    }
}

impl core::fmt::Display for Variant {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name)
    }
}

impl core::fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Tunable scalars. Defaults are SPEC §4–§6.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tunables {
    /// Multiplies the gains file's Γ (1 = as designed).
    pub gamma_scale: f64,
    /// Multiplies the gains file's Σ (1 = as designed).
    pub sigma_scale: f64,
    /// Filter pole a_f (A_f = a_f I4); the gains are certified only for the file's value.
    pub a_f: f64,
    /// ISMC reaching margin η_s.
    pub eta_s: f64,
    /// Boundary-layer width ρ_p of (43).
    pub rho_p: f64,
    /// Adaptation rate k_ρ of ρ̄.
    pub k_rho: f64,
    /// Cap on ρ̄.
    pub rho_bar_max: f64,
    /// Whether the sliding term u_n is applied.
    pub smc_enabled: bool,
    /// Outer-loop PID gains on x and y.
    pub kp: f64,
    pub kd: f64,
    pub ki: f64,
    /// Largest attitude command of the outer loop (rad).
    pub attitude_limit: f64,
    /// Time constant of the optional low-pass on u_c = −f̂_a (s); 0 = off.
    pub uc_tau: f64,
    /// Command filter on every reference (SPEC §6).
    pub filter: CommandFilter,
    /// Use the SPEC §8 reference instead of the `ref` inputs.
    pub use_builtin_reference: bool,
}

impl Default for Tunables {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Tunables {
    /// SPEC §4–§6's values: the one place they are written (the controller FMU's start values
    /// are read from it).
    pub const DEFAULT: Tunables = Tunables {
        gamma_scale: 1.0,
        sigma_scale: 1.0,
        a_f: 10.0,
        eta_s: 0.3,
        rho_p: 0.05,
        k_rho: 0.5,
        rho_bar_max: 20.0,
        smc_enabled: true,
        kp: 1.2,
        kd: 1.8,
        ki: 0.15,
        attitude_limit: 0.35,
        uc_tau: 0.0,
        filter: CommandFilter::DEFAULT,
        use_builtin_reference: true,
    };
}

/// A tunable outside its domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("controller parameter `{field}` = {value} is invalid: {reason}")]
pub struct TunableError {
    pub field: &'static str,
    pub value: f64,
    pub reason: &'static str,
}

impl Tunables {
    /// Dead-zone of the ρ̄ adaptation, ε_δ = 2 ρ_p (SPEC §6).
    pub fn epsilon_delta(&self) -> f64 {
        2.0 * self.rho_p
    }

    pub fn validate(&self) -> Result<(), TunableError> {
        let positive = [
            ("gamma_scale", self.gamma_scale),
            ("sigma_scale", self.sigma_scale),
            ("a_f", self.a_f),
            ("rho_p", self.rho_p),
            ("attitude_limit", self.attitude_limit),
            ("filter_omega", self.filter.omega),
            ("filter_zeta", self.filter.zeta),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(TunableError {
                    field,
                    value,
                    reason: "must be finite and > 0",
                });
            }
        }
        let non_negative = [
            ("eta_s", self.eta_s),
            ("k_rho", self.k_rho),
            ("rho_bar_max", self.rho_bar_max),
            ("kp", self.kp),
            ("kd", self.kd),
            ("ki", self.ki),
            ("uc_tau", self.uc_tau),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(TunableError {
                    field,
                    value,
                    reason: "must be finite and >= 0",
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_codes_count_up_from_zero_and_names_and_codes_round_trip() {
        for (i, k) in ControllerKind::ALL.into_iter().enumerate() {
            assert_eq!(k.code(), i as i32);
            assert_eq!(ControllerKind::from_code(k.code()), Some(k));
            assert_eq!(ControllerKind::from_name(k.name()), Some(k));
        }
        assert_eq!(ControllerKind::MAX_CODE, 4);
        assert_eq!(ControllerKind::from_code(5), None);
        assert_eq!(
            ControllerKind::CODES,
            "0 proposed, 1 proposed-augmented, 2 ftc1, 3 ftc2, 4 nominal"
        );
        assert_eq!(
            ControllerKind::FMU_DESCRIPTION,
            "Controller: 0 proposed (observer design B, partitioned), 1 proposed-augmented \
             (observer design A), 2 ftc1, 3 ftc2, 4 nominal"
        );
    }

    #[test]
    fn the_study_compares_six_variants_and_every_name_is_unique() {
        assert_eq!(
            Variant::STUDY_NAMES,
            [
                "proposed",
                "proposed-nosmc",
                "proposed-augmented",
                "ftc1",
                "ftc2",
                "nominal"
            ]
        );
        let names = Variant::names();
        assert_eq!(names.len(), Variant::EVERY.len());
        assert_eq!(names[6], "proposed-augmented-nosmc");
        for name in &names {
            let v = Variant::from_name(name).unwrap();
            assert_eq!(v.name(), *name);
            assert_eq!(Variant::of(v.kind, v.smc_enabled), Some(v));
        }
        for k in ControllerKind::ALL {
            assert_eq!(Variant::new(k).kind, k, "every kind has a variant");
        }
        let nosmc = Variant::from_name("proposed-nosmc").unwrap();
        assert_eq!(
            (nosmc.kind, nosmc.smc_enabled),
            (ControllerKind::Proposed, false)
        );
    }
}
