//! The variable table: the single source of truth for the FMU's interface.
//!
//! A model builds its table with the `const fn` builders below — as a `const` (with
//! [`crate::blocks`]) or at run time (names from a file, made `'static` with
//! [`crate::intern_str`]) — and hands it over as an [`crate::Interface`]. The same table
//! drives the value-reference checks at run time, the settable-in-which-state rules, the GUID,
//! the FMUstate header, `modelDescription.xml` (both standards: FMI 3.0 declares each block an
//! array) and `documentation/index.html`. [`validate`] checks it against the rules of FMI 2.0
//! §2.2.7 (causality × variability × initial, start values, dependencies, names, units), which
//! FMI 3.0 keeps for a Co-Simulation FMU without structural parameters; an invalid table is
//! refused at instantiation and fails the test the export macros add to every FMU crate.

use crate::units;
use core::fmt;

/// Base type of a variable, in FMI 2.0's names (FMI 3.0: Float64, Int32, Boolean, String).
/// No Enumeration support here: see `docs/fmi.md`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// A typed start value.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

impl VarType {
    pub const fn xml_name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

impl Causality {
    pub const fn xml_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

impl Variability {
    pub const fn xml_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl Initial {
    pub const fn xml_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One scalar variable. Build it with the `const fn` constructors and builder methods:
///
/// ```
/// use fmi_core::table::{Variable, Variability};
/// const VARS: &[Variable] = &[
///     Variable::real("time", 0).independent(),
///     Variable::real("m", 1).parameter(1.0).unit("kg").min(1e-6).describe("mass"),
///     Variable::real("F", 2).input(0.0).unit("N"),
///     Variable::real("x", 3).output().unit("m").depends_on(&[]),
///     Variable::integer("n", 4).parameter(4.0).variability(Variability::Fixed),
/// ];
/// fmi_core::table::validate(VARS).unwrap();
/// ```
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` = FMI's default for the causality/variability pair. The XML always states the
    /// effective value where FMI allows the attribute.
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub description: &'static str,
    /// Outputs only: value references of the inputs this output depends on directly at a
    /// communication point. `None` = not declared: the XML then lists *every* input (the
    /// conservative reading); `Some(&[])` = no direct feed-through.
    pub depends_on: Option<&'static [u32]>,
    /// Initial unknowns only: value references of the knowns in Initialization Mode (inputs,
    /// `initial="exact"` variables, the independent variable) this value depends on.
    /// `None` = every known (conservative).
    pub initial_depends_on: Option<&'static [u32]>,
    /// Set by [`crate::blocks::block`]: this variable is element `index` (0-based) of a block
    /// of `len` elements. The FMI 2.0 layer ignores it (its variables are scalars); the FMI 3.0
    /// layer (`fmi3`) declares each block as one array variable. Not part of the GUID.
    pub block: Option<BlockPos>,
}

/// Where a variable sits in its indexed block (see [`Variable::block`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct BlockPos {
    /// 0-based position in the block.
    pub index: u32,
    /// Number of elements of the block.
    pub len: u32,
}

impl Variable {
    const fn base(name: &'static str, vr: u32, ty: VarType, variability: Variability) -> Self {
        Variable {
            name,
            vr,
            ty,
            causality: Causality::Local,
            variability,
            initial: None,
            start: None,
            unit: None,
            min: None,
            max: None,
            nominal: None,
            description: "",
            depends_on: None,
            initial_depends_on: None,
            block: None,
        }
    }
    /// A Real local, continuous variable (change it with the builder methods).
    pub const fn real(name: &'static str, vr: u32) -> Self {
        Self::base(name, vr, VarType::Real, Variability::Continuous)
    }
    /// An Integer local, discrete variable.
    pub const fn integer(name: &'static str, vr: u32) -> Self {
        Self::base(name, vr, VarType::Integer, Variability::Discrete)
    }
    /// A Boolean local, discrete variable.
    pub const fn boolean(name: &'static str, vr: u32) -> Self {
        Self::base(name, vr, VarType::Boolean, Variability::Discrete)
    }
    /// A String local, discrete variable.
    pub const fn string(name: &'static str, vr: u32) -> Self {
        Self::base(name, vr, VarType::String, Variability::Discrete)
    }

    // ---- causality shortcuts -------------------------------------------------------------
    /// `causality="parameter"`, `variability="fixed"`, `initial="exact"` with a start value of
    /// the variable's type (`f64` is converted for Integer/Boolean by [`Variable::start`]).
    pub const fn parameter(self, start: f64) -> Self {
        self.causality(Causality::Parameter)
            .variability(Variability::Fixed)
            .start_num(start)
    }
    /// A String parameter (fixed, exact) with its start value.
    pub const fn parameter_str(self, start: &'static str) -> Self {
        self.causality(Causality::Parameter)
            .variability(Variability::Fixed)
            .start_str(start)
    }
    /// Make a parameter tunable (settable at communication points).
    pub const fn tunable(self) -> Self {
        self.variability(Variability::Tunable)
    }
    /// `causality="input"` with its required start value.
    pub const fn input(self, start: f64) -> Self {
        self.causality(Causality::Input).start_num(start)
    }
    /// `causality="output"` (initial defaults to `calculated`: no start value).
    pub const fn output(self) -> Self {
        self.causality(Causality::Output)
    }
    /// `causality="calculatedParameter"` (fixed, initial `calculated`).
    pub const fn calculated_parameter(self) -> Self {
        self.causality(Causality::CalculatedParameter)
            .variability(Variability::Fixed)
    }
    /// `causality="independent"` (must be a continuous Real without start, usually `time`).
    pub const fn independent(self) -> Self {
        self.causality(Causality::Independent)
            .variability(Variability::Continuous)
    }

    // ---- plain setters ---------------------------------------------------------------------
    /// The same variable under another name and value reference: build one template (type,
    /// causality, unit, bounds) and stamp it out (see also [`crate::blocks`]).
    pub const fn named(mut self, name: &'static str, vr: u32) -> Self {
        self.name = name;
        self.vr = vr;
        self
    }
    pub const fn causality(mut self, c: Causality) -> Self {
        self.causality = c;
        self
    }
    pub const fn variability(mut self, v: Variability) -> Self {
        self.variability = v;
        self
    }
    pub const fn initial(mut self, i: Initial) -> Self {
        self.initial = Some(i);
        self
    }
    /// Start value given as a number, stored with the variable's type (Boolean: `!= 0`).
    pub const fn start_num(mut self, v: f64) -> Self {
        self.start = Some(match self.ty {
            VarType::Real => Start::Real(v),
            VarType::Integer => Start::Integer(v as i32),
            VarType::Boolean => Start::Boolean(v != 0.0),
            // A String start given as a number is a table error, reported by `validate`.
            VarType::String => Start::Real(v),
        });
        self
    }
    pub const fn start(mut self, s: Start) -> Self {
        self.start = Some(s);
        self
    }
    /// String start value (for String parameters/inputs).
    pub const fn start_str(mut self, s: &'static str) -> Self {
        self.start = Some(Start::String(s));
        self
    }
    pub const fn unit(mut self, u: &'static str) -> Self {
        self.unit = Some(u);
        self
    }
    pub const fn min(mut self, v: f64) -> Self {
        self.min = Some(v);
        self
    }
    pub const fn max(mut self, v: f64) -> Self {
        self.max = Some(v);
        self
    }
    pub const fn nominal(mut self, v: f64) -> Self {
        self.nominal = Some(v);
        self
    }
    pub const fn describe(mut self, d: &'static str) -> Self {
        self.description = d;
        self
    }
    pub const fn depends_on(mut self, vrs: &'static [u32]) -> Self {
        self.depends_on = Some(vrs);
        self
    }
    pub const fn initial_depends_on(mut self, vrs: &'static [u32]) -> Self {
        self.initial_depends_on = Some(vrs);
        self
    }

    // ---- derived properties ----------------------------------------------------------------

    /// The `initial` in force: the declared one, or FMI 2.0's default (§2.2.7 table, cases
    /// A/B/C); `None` where FMI forbids the attribute (inputs, independent) or for an illegal
    /// causality/variability pair.
    pub const fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        default_initial(self.causality, self.variability)
    }

    /// Is this variable an unknown of Initialization Mode (`ModelStructure/InitialUnknowns`)?
    /// FMI 2.0: outputs with initial approx/calculated, and all calculated parameters (we
    /// declare no `Derivatives`, so the third class cannot occur).
    pub fn is_initial_unknown(&self) -> bool {
        match self.causality {
            Causality::Output => matches!(
                self.effective_initial(),
                Some(Initial::Approx | Initial::Calculated)
            ),
            Causality::CalculatedParameter => true,
            _ => false,
        }
    }

    /// Is this variable a *known* of Initialization Mode (may appear in an initial unknown's
    /// dependencies)?
    pub fn is_initial_known(&self) -> bool {
        matches!(self.causality, Causality::Input | Causality::Independent)
            || (self.variability != Variability::Constant
                && self.effective_initial() == Some(Initial::Exact))
    }
}

/// The FMI 2.0 default `initial` for a legal (causality, variability) pair.
pub const fn default_initial(c: Causality, v: Variability) -> Option<Initial> {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) => Some(Initial::Exact), // (A)
        (C::Output | C::Local, V::Constant) => Some(Initial::Exact),   // (A)
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => Some(Initial::Calculated), // (B)
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some(Initial::Calculated), // (C)
        _ => None, // (D) inputs, (E) independent, or illegal
    }
}

/// Is (causality, variability) one of the 15 legal combinations of FMI 2.0 §2.2.7?
pub const fn combination_is_legal(c: Causality, v: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    matches!(
        (c, v),
        (C::Parameter, V::Fixed | V::Tunable)
            | (C::CalculatedParameter, V::Fixed | V::Tunable)
            | (C::Input, V::Discrete | V::Continuous)
            | (C::Output, V::Constant | V::Discrete | V::Continuous)
            | (C::Local, _)
            | (C::Independent, V::Continuous)
    )
}

/// Which `initial` values FMI 2.0 allows for a legal (causality, variability) pair; empty =
/// the attribute must be absent.
pub const fn allowed_initials(c: Causality, v: Variability) -> &'static [Initial] {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        (C::Parameter, V::Fixed | V::Tunable) | (C::Output | C::Local, V::Constant) => {
            &[Initial::Exact]
        }
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => {
            &[Initial::Approx, Initial::Calculated]
        }
        (C::Output | C::Local, V::Discrete | V::Continuous) => {
            &[Initial::Exact, Initial::Approx, Initial::Calculated]
        }
        _ => &[],
    }
}

/// Every problem found in a variable table (all of them, not only the first).
#[derive(Clone, Debug, PartialEq)]
pub struct TableError {
    pub problems: Vec<String>,
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid variable table: {}", self.problems.join("; "))
    }
}

impl std::error::Error for TableError {}

/// Check a table against FMI 2.0 (§2.2.7 and the ModelStructure rules) and this layer's own
/// rules (value references strictly increasing, no aliases, structured names, known units).
pub fn validate(vars: &[Variable]) -> Result<(), TableError> {
    let mut p: Vec<String> = Vec::new();
    if vars.is_empty() {
        p.push("the table has no variables".into());
    }
    for w in vars.windows(2) {
        if w[1].vr <= w[0].vr {
            p.push(format!(
                "value references must be unique and strictly increasing in table order: \"{}\" (vr {}) follows \"{}\" (vr {})",
                w[1].name, w[1].vr, w[0].name, w[0].vr
            ));
        }
    }
    let mut names: Vec<&str> = vars.iter().map(|v| v.name).collect();
    names.sort_unstable();
    for w in names.windows(2) {
        if w[0] == w[1] {
            p.push(format!("variable name \"{}\" is not unique", w[0]));
        }
    }
    let independents = vars
        .iter()
        .filter(|v| v.causality == Causality::Independent)
        .count();
    if independents > 1 {
        p.push("at most one variable may have causality=\"independent\"".into());
    }
    let find = |vr: u32| vars.iter().find(|v| v.vr == vr);

    for v in vars {
        let n = v.name;
        if let Err(e) = check_structured_name(n) {
            p.push(format!(
                "\"{n}\" is not a legal structured variable name: {e}"
            ));
        }
        if !combination_is_legal(v.causality, v.variability) {
            p.push(format!(
                "\"{n}\": causality=\"{}\" with variability=\"{}\" is not allowed (FMI 2.0 §2.2.7)",
                v.causality.xml_name(),
                v.variability.xml_name()
            ));
            continue;
        }
        if v.ty != VarType::Real && v.variability == Variability::Continuous {
            p.push(format!(
                "\"{n}\": a {} variable cannot be continuous",
                v.ty.xml_name()
            ));
        }
        if v.causality == Causality::Independent && v.ty != VarType::Real {
            p.push(format!("\"{n}\": the independent variable must be Real"));
        }
        let allowed = allowed_initials(v.causality, v.variability);
        if let Some(i) = v.initial
            && !allowed.contains(&i)
        {
            if allowed.is_empty() {
                p.push(format!(
                    "\"{n}\": initial must not be given for causality=\"{}\"",
                    v.causality.xml_name()
                ));
            } else {
                p.push(format!(
                    "\"{n}\": initial=\"{}\" is not allowed for causality=\"{}\", variability=\"{}\"",
                    i.xml_name(),
                    v.causality.xml_name(),
                    v.variability.xml_name()
                ));
            }
        }
        // Start values (FMI 2.0 §2.2.7, attribute `initial`).
        let eff = v.effective_initial();
        let needs_start = v.causality == Causality::Input
            || matches!(eff, Some(Initial::Exact | Initial::Approx));
        let forbids_start =
            v.causality == Causality::Independent || eff == Some(Initial::Calculated);
        match (v.start, needs_start, forbids_start) {
            (None, true, _) => p.push(format!("\"{n}\": a start value is required")),
            (Some(_), _, true) => p.push(format!(
                "\"{n}\": a start value is not allowed (initial=\"calculated\" or independent)"
            )),
            _ => {}
        }
        if let Some(s) = v.start {
            let ok = matches!(
                (v.ty, s),
                (VarType::Real, Start::Real(_))
                    | (VarType::Integer, Start::Integer(_))
                    | (VarType::Boolean, Start::Boolean(_))
                    | (VarType::String, Start::String(_))
            );
            if !ok {
                p.push(format!(
                    "\"{n}\": start value {s:?} does not match the type {}",
                    v.ty.xml_name()
                ));
            }
            match s {
                Start::Real(x) if !x.is_finite() => {
                    p.push(format!("\"{n}\": start value must be finite"))
                }
                Start::String(t) if t.contains('\0') => {
                    p.push(format!("\"{n}\": string start value contains NUL"))
                }
                _ => {}
            }
            let num = match s {
                Start::Real(x) => Some(x),
                Start::Integer(i) => Some(i as f64),
                _ => None,
            };
            if let Some(x) = num
                && (v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m))
            {
                p.push(format!("\"{n}\": start value {x} outside [min, max]"));
            }
        }
        // min/max/nominal/unit only where FMI 2.0 has them.
        match v.ty {
            VarType::Real => {}
            VarType::Integer => {
                if v.nominal.is_some() || v.unit.is_some() {
                    p.push(format!(
                        "\"{n}\": Integer variables have no unit or nominal"
                    ));
                }
                for b in [v.min, v.max].into_iter().flatten() {
                    if b.fract() != 0.0 || b < i32::MIN as f64 || b > i32::MAX as f64 {
                        p.push(format!(
                            "\"{n}\": Integer bound {b} is not a 32-bit integer"
                        ));
                    }
                }
            }
            VarType::Boolean | VarType::String => {
                if v.min.is_some() || v.max.is_some() || v.nominal.is_some() || v.unit.is_some() {
                    p.push(format!(
                        "\"{n}\": {} variables have no min, max, nominal or unit",
                        v.ty.xml_name()
                    ));
                }
            }
        }
        for (what, b) in [("min", v.min), ("max", v.max), ("nominal", v.nominal)] {
            if let Some(b) = b
                && !b.is_finite()
            {
                p.push(format!(
                    "\"{n}\": {what} must be finite (omit it for unbounded)"
                ));
            }
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max)
            && lo > hi
        {
            p.push(format!("\"{n}\": min {lo} > max {hi}"));
        }
        if v.nominal.is_some_and(|x| x <= 0.0) {
            p.push(format!("\"{n}\": nominal must be > 0"));
        }
        if let Some(u) = v.unit
            && let Err(e) = units::parse(u)
        {
            p.push(format!("\"{n}\": unit \"{u}\": {e}"));
        }
        // Dependencies.
        if let Some(deps) = v.depends_on {
            if v.causality != Causality::Output {
                p.push(format!("\"{n}\": depends_on is only for outputs"));
            }
            check_sorted_unique(n, "depends_on", deps, &mut p);
            for &d in deps {
                match find(d) {
                    None => p.push(format!("\"{n}\": depends_on refers to unknown vr {d}")),
                    Some(k) if !matches!(k.causality, Causality::Input) => p.push(format!(
                        "\"{n}\": depends_on may list inputs only, not \"{}\"",
                        k.name
                    )),
                    _ => {}
                }
            }
        }
        if let Some(deps) = v.initial_depends_on {
            if !v.is_initial_unknown() {
                p.push(format!(
                    "\"{n}\": initial_depends_on is only for initial unknowns (outputs with initial approx/calculated, calculated parameters)"
                ));
            }
            check_sorted_unique(n, "initial_depends_on", deps, &mut p);
            for &d in deps {
                match find(d) {
                    None => p.push(format!(
                        "\"{n}\": initial_depends_on refers to unknown vr {d}"
                    )),
                    Some(k) if !k.is_initial_known() => p.push(format!(
                        "\"{n}\": initial_depends_on may list inputs, initial=\"exact\" variables and the independent variable only, not \"{}\"",
                        k.name
                    )),
                    _ => {}
                }
            }
        }
    }
    if p.is_empty() {
        Ok(())
    } else {
        Err(TableError { problems: p })
    }
}

fn check_sorted_unique(n: &str, what: &str, deps: &[u32], p: &mut Vec<String>) {
    if deps.windows(2).any(|w| w[1] <= w[0]) {
        p.push(format!(
            "\"{n}\": {what} must be strictly increasing value references"
        ));
    }
}

/// FMI 2.0 `variableNamingConvention="structured"` (§2.2.9), without quoted names:
/// `name := identifier | "der(" identifier ["," digits] ")"`,
/// `identifier := bname [indices] {"." bname [indices]}`, `bname := (letter|_){letter|digit|_}`,
/// `indices := "[" digits {"," digits} "]"`.
pub fn check_structured_name(name: &str) -> Result<(), String> {
    let s = name.as_bytes();
    let mut i = 0;
    let der = name.starts_with("der(");
    if der {
        i = 4;
    }
    loop {
        // bname
        match s.get(i) {
            Some(c) if c.is_ascii_alphabetic() || *c == b'_' => i += 1,
            Some(b'\'') => return Err("quoted names are not supported".into()),
            _ => return Err(format!("expected a letter or '_' at position {i}")),
        }
        while s
            .get(i)
            .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
        {
            i += 1;
        }
        if s.get(i) == Some(&b'[') {
            i += 1;
            loop {
                let d0 = i;
                while s.get(i).is_some_and(u8::is_ascii_digit) {
                    i += 1;
                }
                if i == d0 {
                    return Err(format!("expected an array index at position {i}"));
                }
                match s.get(i) {
                    Some(b',') => i += 1,
                    Some(b']') => {
                        i += 1;
                        break;
                    }
                    _ => return Err(format!("expected ',' or ']' at position {i}")),
                }
            }
        }
        if s.get(i) == Some(&b'.') {
            i += 1;
            continue;
        }
        break;
    }
    if der {
        if s.get(i) == Some(&b',') {
            i += 1;
            let d0 = i;
            while s.get(i).is_some_and(u8::is_ascii_digit) {
                i += 1;
            }
            if i == d0 {
                return Err("expected a derivative order".into());
            }
        }
        if s.get(i) != Some(&b')') {
            return Err("expected ')'".into());
        }
        i += 1;
    }
    if i != s.len() {
        return Err(format!("unexpected character at position {i}"));
    }
    Ok(())
}

/// Index of the variable with value reference `vr` in a validated (vr-sorted) table.
#[inline]
pub fn lookup(vars: &[Variable], vr: u32) -> Option<usize> {
    vars.binary_search_by_key(&vr, |v| v.vr).ok()
}

/// The `len` entries of a validated table from position `start`, if their value references are
/// `first_vr, first_vr + 1, …` (a vector the master passes whole). References strictly
/// increase in a validated table, so that holds exactly when the first entry has the first
/// reference and the last the last: two comparisons, whatever the length.
#[inline]
pub fn consecutive(
    vars: &[Variable],
    start: usize,
    first_vr: u32,
    len: usize,
) -> Option<&[Variable]> {
    let run = vars.get(start..start.checked_add(len)?)?;
    let ends_fit = match (run.first(), run.last()) {
        (Some(first), Some(last)) => {
            first.vr == first_vr && u64::from(last.vr) == u64::from(first_vr) + len as u64 - 1
        }
        _ => true,
    };
    ends_fit.then_some(run)
}

/// Table positions by value reference: what [`lookup`] answers, in O(1) for the per-step
/// calls (fmi2GetReal/SetReal, a `Store`'s reads and writes), where three binary searches
/// per value made the FMI layer cost several times the model's own step (docs/performance.md).
/// Built once per table per process by [`index_of`] and kept for the process's life.
#[derive(Debug, PartialEq)]
pub struct VrIndex {
    vars: &'static [Variable],
    /// None when the value references are too sparse for a dense array (then
    /// [`VrIndex::get`] binary-searches).
    positions: Option<DensePositions>,
}

/// Largest value reference a dense index is built for (a 128 KiB array at most).
const DENSE_LIMIT: u32 = 1 << 16;

/// Positions by value reference in one array: `slots[vr]` = position + 1 (0 = none). The
/// O(1) lookup of [`VrIndex`] (table positions) and of the FMI 3.0 layout (its arrays).
#[derive(Debug, PartialEq)]
pub struct DensePositions {
    slots: Box<[u16]>,
}

impl DensePositions {
    /// Position `i` for the `i`-th value reference of `vrs`; None when a reference reaches
    /// [`DENSE_LIMIT`] or there are more positions than a `u16` counts.
    pub fn new(vrs: impl ExactSizeIterator<Item = u32> + Clone) -> Option<Self> {
        let max = vrs.clone().max().unwrap_or(0);
        if max >= DENSE_LIMIT || vrs.len() >= usize::from(u16::MAX) {
            return None;
        }
        let mut slots = vec![0u16; max as usize + 1].into_boxed_slice();
        for (i, vr) in vrs.enumerate() {
            slots[vr as usize] = i as u16 + 1;
        }
        Some(DensePositions { slots })
    }

    /// The position of `vr`, if it has one.
    #[inline]
    pub fn get(&self, vr: u32) -> Option<usize> {
        match self.slots.get(vr as usize) {
            Some(&i) if i > 0 => Some(usize::from(i) - 1),
            _ => None,
        }
    }
}

impl VrIndex {
    fn new(vars: &'static [Variable]) -> Self {
        let positions = DensePositions::new(vars.iter().map(|v| v.vr));
        VrIndex { vars, positions }
    }

    /// Position of `vr` in the table (as [`lookup`]).
    #[inline]
    pub fn get(&self, vr: u32) -> Option<usize> {
        match &self.positions {
            Some(p) => p.get(vr),
            None => lookup(self.vars, vr),
        }
    }
}

/// The [`VrIndex`] of a table, built on first use (at instantiation, never in a step).
pub fn index_of(vars: &'static [Variable]) -> &'static VrIndex {
    use std::sync::Mutex;
    // One entry per distinct table in the process (one per FMU binary, in practice).
    static INDEXES: Mutex<Vec<&'static VrIndex>> = Mutex::new(Vec::new());
    let mut known = INDEXES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(found) = known.iter().find(|x| core::ptr::eq(x.vars, vars)) {
        return found;
    }
    let index: &'static VrIndex = Box::leak(Box::new(VrIndex::new(vars)));
    known.push(index);
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_of_consecutive_references_is_found_by_its_ends() {
        static VARS: [Variable; 4] = [
            Variable::real("a", 1).input(0.0),
            Variable::real("b", 2).input(0.0),
            Variable::real("c", 3).input(0.0),
            Variable::real("d", 5).input(0.0),
        ];
        assert_eq!(consecutive(&VARS, 0, 1, 3).map(<[_]>::len), Some(3));
        assert_eq!(consecutive(&VARS, 1, 2, 1).map(<[_]>::len), Some(1));
        assert_eq!(consecutive(&VARS, 4, 9, 0).map(<[_]>::len), Some(0));
        // A gap (3 → 5), a first reference that is not at `start`, past the end.
        assert!(consecutive(&VARS, 1, 2, 3).is_none());
        assert!(consecutive(&VARS, 0, 2, 2).is_none());
        assert!(consecutive(&VARS, 2, 3, 3).is_none());
        assert!(consecutive(&VARS, usize::MAX, 1, 2).is_none());
    }

    #[test]
    fn the_index_answers_as_the_binary_search() {
        static VARS: [Variable; 3] = [
            Variable::real("time", 0).independent(),
            Variable::real("u", 7).input(1.0),
            Variable::real("y", 300).output(),
        ];
        let index = index_of(&VARS);
        assert!(core::ptr::eq(index, index_of(&VARS)), "built once");
        for vr in 0..400 {
            assert_eq!(index.get(vr), lookup(&VARS, vr), "vr {vr}");
        }
        assert_eq!(index.get(u32::MAX), None);
        static SPARSE: [Variable; 2] = [
            Variable::real("a", 1).input(0.0),
            Variable::real("b", 1 << 30).output(),
        ];
        let sparse = index_of(&SPARSE);
        assert!(sparse.positions.is_none());
        assert_eq!(sparse.get(1 << 30), Some(1));
        assert_eq!(sparse.get(2), None);
    }

    #[test]
    fn structured_names() {
        for ok in ["x", "Omega[1]", "a.b[2,3].c", "der(x)", "der(a.b,2)", "_u1"] {
            assert!(check_structured_name(ok).is_ok(), "{ok}");
        }
        for bad in [
            "", "1x", "a b", "a[", "a[]", "a..b", "der(x", "a[1]x", "'q'",
        ] {
            assert!(check_structured_name(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn illegal_combinations_are_reported() {
        let t = [
            Variable::real("a", 0)
                .causality(Causality::Parameter)
                .variability(Variability::Continuous),
            Variable::real("b", 1)
                .input(0.0)
                .variability(Variability::Fixed),
            Variable::real("c", 2)
                .output()
                .variability(Variability::Tunable),
            Variable::real("d", 3).independent().start_num(0.0),
            Variable::integer("e", 4)
                .output()
                .variability(Variability::Continuous),
            Variable::real("f", 5).input(0.0).initial(Initial::Exact),
            Variable::real("g", 6).output().start_num(1.0),
            Variable::real("h", 7)
                .parameter(1.0)
                .initial(Initial::Calculated),
        ];
        let e = validate(&t).unwrap_err();
        let all = e.problems.join("\n");
        for n in [
            "\"a\"", "\"b\"", "\"c\"", "\"d\"", "\"e\"", "\"f\"", "\"g\"", "\"h\"",
        ] {
            assert!(all.contains(n), "{n} not reported in:\n{all}");
        }
    }

    #[test]
    fn all_fifteen_legal_combinations_are_accepted() {
        use Causality as C;
        use Variability as V;
        let cs = [
            C::Parameter,
            C::CalculatedParameter,
            C::Input,
            C::Output,
            C::Local,
            C::Independent,
        ];
        let vs = [
            V::Constant,
            V::Fixed,
            V::Tunable,
            V::Discrete,
            V::Continuous,
        ];
        let legal: usize = cs
            .iter()
            .flat_map(|c| vs.iter().map(move |v| (*c, *v)))
            .filter(|(c, v)| combination_is_legal(*c, *v))
            .count();
        assert_eq!(legal, 15);
    }

    #[test]
    fn duplicate_names_and_unsorted_vrs_are_reported() {
        let t = [
            Variable::real("x", 1).output(),
            Variable::real("x", 0).output(),
        ];
        let e = validate(&t).unwrap_err();
        assert!(e.problems.iter().any(|p| p.contains("strictly increasing")));
        assert!(e.problems.iter().any(|p| p.contains("not unique")));
    }

    #[test]
    fn dependencies_must_name_knowns() {
        let t = [
            Variable::real("u", 0).input(0.0),
            Variable::real("y", 1).output().depends_on(&[2]),
            Variable::real("z", 2).output().initial_depends_on(&[1]),
        ];
        let e = validate(&t).unwrap_err();
        assert!(e.problems.iter().any(|p| p.contains("inputs only")));
        assert!(e.problems.iter().any(|p| p.contains("not \"y\"")));
    }
}
