//! The system file: a Lipschitz nonlinear plant in the paper's form (1)–(3),
//!
//! ```text
//! ẋ = A x + f(x, u) + B u + E f_a + M ζ,    y_clean = C_c x,    y_faulty = C_f x + f_s
//! ```
//!
//! with names for every state, input, sensor, fault channel and disturbance. The file format is
//! in docs/synth.md ("The system file"); [`System::from_toml_str`] reads and validates it, every
//! refusal naming the key and the value.

use std::collections::HashMap;
use std::path::Path;

use nalgebra::DMatrix;
use sha2::{Digest, Sha256};
use toml::Value;

use crate::expr::{ExprError, Graph, Id, Resolved, Scope, nearest};
use crate::program::Program;
use crate::toml_read::{
    KeyError, array, check_identifier, err, join, known_keys, names, number, string, table,
};

/// Why a system file was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    #[error("system file {path}: {message}")]
    File { path: String, message: String },
    #[error("system file{}: {error}", path.as_ref().map(|p| format!(" {p}")).unwrap_or_default())]
    Key {
        error: KeyError,
        path: Option<String>,
    },
}

impl From<KeyError> for SystemError {
    fn from(e: KeyError) -> Self {
        SystemError::Key {
            error: e,
            path: None,
        }
    }
}

impl SystemError {
    /// The key the error is about, if it is about one.
    pub fn key(&self) -> Option<&str> {
        match self {
            SystemError::Key { error, .. } => Some(&error.key),
            SystemError::File { .. } => None,
        }
    }

    fn in_file(self, path: &Path) -> Self {
        match self {
            SystemError::Key { error, .. } => SystemError::Key {
                error,
                path: Some(path.display().to_string()),
            },
            SystemError::File { message, .. } => SystemError::File {
                path: path.display().to_string(),
                message,
            },
        }
    }
}

/// A set of sensors: names and their output matrix (one row per sensor).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensors {
    pub names: Vec<String>,
    pub c: DMatrix<f64>,
}

/// How the Lipschitz constant is obtained (SPEC §5 for the octorotor; here for any f).
#[derive(Debug, Clone, PartialEq)]
pub struct LipschitzSpec {
    /// γ given in the file (checked against the Jacobian at sampled points of the box).
    pub gamma: Option<f64>,
    /// γ of the nonlinearity measured at the input, B⁺ f (controller LMI, input form), given.
    pub gamma_input: Option<f64>,
    /// Bounds per variable ([x; u] order); `None` is unbounded.
    pub bounds: Vec<Option<(f64, f64)>>,
    /// Grid points per bounded variable for the check of a given γ.
    pub samples: usize,
    /// Measure the Lipschitz bound against every state (`columns = "all"`, SPEC §5's form:
    /// ‖Δφ‖ ≤ γ‖e‖) instead of the states f depends on (`"dependent"`, the default:
    /// ‖Δφ‖ ≤ γ‖S e‖, less conservative).
    pub all_columns: bool,
}

/// The design choices of SPEC §4–§6 a system file may set (`[design]`); defaults are SPEC's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignOptions {
    pub a_f: f64,
    pub observer_alpha: f64,
    pub observer_radius: f64,
    pub p_max: f64,
    pub g1: f64,
    pub gamma0: f64,
    pub sigma0: f64,
    pub control_alpha: f64,
    pub control_radius: f64,
    pub step: f64,
    pub eta_s: f64,
    pub rho_p: f64,
    pub k_rho: f64,
    pub rho_bar_max: f64,
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            a_f: 10.0,
            observer_alpha: 2.0,
            observer_radius: 150.0,
            p_max: 1e3,
            g1: 1e-5,
            gamma0: 2000.0,
            sigma0: 1e-4,
            control_alpha: 1.0,
            control_radius: 100.0,
            step: 1e-3,
            eta_s: 0.3,
            rho_p: 0.05,
            k_rho: 0.5,
            rho_bar_max: 20.0,
        }
    }
}

impl DesignOptions {
    /// (key, value) of every option, in file order.
    pub fn fields(&self) -> [(&'static str, f64); 14] {
        [
            ("a_f", self.a_f),
            ("observer_alpha", self.observer_alpha),
            ("observer_radius", self.observer_radius),
            ("p_max", self.p_max),
            ("g1", self.g1),
            ("gamma0", self.gamma0),
            ("sigma0", self.sigma0),
            ("control_alpha", self.control_alpha),
            ("control_radius", self.control_radius),
            ("step", self.step),
            ("eta_s", self.eta_s),
            ("rho_p", self.rho_p),
            ("k_rho", self.k_rho),
            ("rho_bar_max", self.rho_bar_max),
        ]
    }

    fn set(&mut self, key: &str, v: f64) {
        let slot = match key {
            "a_f" => &mut self.a_f,
            "observer_alpha" => &mut self.observer_alpha,
            "observer_radius" => &mut self.observer_radius,
            "p_max" => &mut self.p_max,
            "g1" => &mut self.g1,
            "gamma0" => &mut self.gamma0,
            "sigma0" => &mut self.sigma0,
            "control_alpha" => &mut self.control_alpha,
            "control_radius" => &mut self.control_radius,
            "step" => &mut self.step,
            "eta_s" => &mut self.eta_s,
            "rho_p" => &mut self.rho_p,
            "k_rho" => &mut self.k_rho,
            "rho_bar_max" => &mut self.rho_bar_max,
            _ => unreachable!("checked by known_keys"),
        };
        *slot = v;
    }
}

/// f(x, u) compiled: the expressions, their Jacobians, and the flat programs.
#[derive(Debug, Clone)]
pub struct VectorField {
    pub graph: Graph,
    /// One node per state row.
    pub f: Vec<Id>,
    /// ∂f_i/∂x_j, row-major n × n.
    pub jacobian_x: Vec<Id>,
    /// ∂f_i/∂u_k, row-major n × m.
    pub jacobian_u: Vec<Id>,
    /// f over [x; u].
    pub program: Program,
    /// ∂f/∂x over [x; u], row-major.
    pub jacobian_program: Program,
    /// ∂f/∂u over [x; u], row-major.
    pub input_jacobian_program: Program,
}

/// A validated system.
#[derive(Debug, Clone)]
pub struct System {
    pub name: String,
    pub description: Option<String>,
    pub source: Option<String>,
    pub states: Vec<String>,
    pub inputs: Vec<String>,
    pub parameters: Vec<(String, f64)>,
    pub a: DMatrix<f64>,
    pub b: DMatrix<f64>,
    /// The text of each f_i as written.
    pub f_text: Vec<String>,
    pub field: VectorField,
    pub clean: Sensors,
    pub faulty: Sensors,
    /// E_p (n × q_a) and the actuator fault channels' names.
    pub e: DMatrix<f64>,
    pub actuator_channels: Vec<String>,
    /// Whether E_p was given as `"B"` (one channel per input).
    pub actuator_is_b: bool,
    /// M (n × d) and the disturbances' names.
    pub m: DMatrix<f64>,
    pub disturbances: Vec<String>,
    pub lipschitz: LipschitzSpec,
    pub design: DesignOptions,
    /// `sha256:` + hex of the canonical form ([`System::hash`]).
    pub hash: String,
}

/// The largest system file read (bytes).
pub const MAX_FILE_BYTES: u64 = 1 << 20;

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "source",
    "states",
    "inputs",
    "parameters",
    "A",
    "B",
    "f",
    "M",
    "disturbances",
    "sensors",
    "faults",
    "lipschitz",
    "design",
];

/// Names visible in matrix entries and parameter expressions: parameters only.
struct ParameterScope<'a> {
    values: &'a HashMap<String, f64>,
}

impl Scope for ParameterScope<'_> {
    fn resolve(&self, name: &str) -> Option<Resolved> {
        self.values
            .get(name)
            .map(|&v| Resolved::Const(v))
            .or(match name {
                "pi" => Some(Resolved::Const(std::f64::consts::PI)),
                _ => None,
            })
    }
    fn names(&self) -> Vec<String> {
        let mut n: Vec<String> = self.values.keys().cloned().collect();
        n.sort();
        n
    }
}

/// Names visible in f: states and inputs (variables), then parameters.
struct FieldScope<'a> {
    variables: &'a [String],
    parameters: ParameterScope<'a>,
}

impl Scope for FieldScope<'_> {
    fn resolve(&self, name: &str) -> Option<Resolved> {
        match self.variables.iter().position(|v| v == name) {
            Some(k) => Some(Resolved::Var(k as u32)),
            None => self.parameters.resolve(name),
        }
    }
    fn names(&self) -> Vec<String> {
        let mut n = self.variables.to_vec();
        n.extend(self.parameters.names());
        n
    }
}

fn expr_error(key: &str, text: &str, e: ExprError) -> KeyError {
    err(key, format!("\"{text}\" {e}"))
}

/// A matrix of `rows` × `cols`, entries numbers or parameter expressions.
fn matrix(
    v: &Value,
    key: &str,
    rows: usize,
    cols: usize,
    row_what: &str,
    col_what: &str,
    scope: &ParameterScope<'_>,
) -> Result<DMatrix<f64>, KeyError> {
    let items = array(v, key)?;
    if items.len() != rows {
        return Err(err(
            key,
            format!(
                "has {} rows, expected {rows} (one per {row_what})",
                items.len()
            ),
        ));
    }
    let mut m = DMatrix::zeros(rows, cols);
    let mut graph = Graph::new();
    for (i, row) in items.iter().enumerate() {
        let rk = format!("{key}[{}]", i + 1);
        let entries = array(row, &rk)?;
        if entries.len() != cols {
            return Err(err(
                rk,
                format!(
                    "has {} entries, expected {cols} (one per {col_what})",
                    entries.len()
                ),
            ));
        }
        for (j, entry) in entries.iter().enumerate() {
            let ek = format!("{key}[{}][{}]", i + 1, j + 1);
            m[(i, j)] = match entry {
                Value::String(text) => {
                    let id = graph
                        .parse(text, scope)
                        .map_err(|e| expr_error(&ek, text, e))?;
                    let v = graph
                        .constant(id)
                        .expect("a parameter expression folds to a constant");
                    if !v.is_finite() {
                        return Err(err(ek, format!("\"{text}\" evaluates to {v}")));
                    }
                    v
                }
                other => number(other, &ek)?,
            };
        }
    }
    Ok(m)
}

/// The list of `[x; u]` names an expression may use.
fn variables(states: &[String], inputs: &[String]) -> Vec<String> {
    states.iter().chain(inputs).cloned().collect()
}

/// The parameters as a sorted list and as a lookup table.
type Parameters = (Vec<(String, f64)>, HashMap<String, f64>);

fn parameters(t: Option<&Value>, reserved: &[String]) -> Result<Parameters, KeyError> {
    let Some(t) = t else {
        return Ok((Vec::new(), HashMap::new()));
    };
    let t = table(t, "parameters")?;
    let mut values: HashMap<String, f64> = HashMap::new();
    let mut pending: Vec<(&String, &Value)> = Vec::new();
    for (k, v) in t {
        let key = format!("parameters.{k}");
        check_identifier(k, &key)?;
        if reserved.contains(k) {
            return Err(err(key, format!("`{k}` is also a state or input name")));
        }
        if crate::expr::Func::from_name(k).is_some() || k == "pi" {
            return Err(err(key, format!("`{k}` is a built-in name")));
        }
        match v {
            Value::String(_) => pending.push((k, v)),
            other => {
                values.insert(k.clone(), number(other, &key)?);
            }
        }
    }
    // Expressions of other parameters, in dependency order.
    while !pending.is_empty() {
        let mut progressed = false;
        let mut still = Vec::new();
        for (k, v) in pending {
            let text = v.as_str().expect("strings only");
            let mut g = Graph::new();
            let scope = ParameterScope { values: &values };
            match g.parse(text, &scope) {
                Ok(id) => {
                    let x = g.constant(id).expect("folds to a constant");
                    if !x.is_finite() {
                        return Err(err(
                            format!("parameters.{k}"),
                            format!("\"{text}\" evaluates to {x}"),
                        ));
                    }
                    values.insert(k.clone(), x);
                    progressed = true;
                }
                Err(ExprError::UnknownName { name, .. }) if t.contains_key(&name) => {
                    still.push((k, v))
                }
                Err(e) => return Err(expr_error(&format!("parameters.{k}"), text, e)),
            }
        }
        if !progressed {
            let names: Vec<&str> = still.iter().map(|(k, _)| k.as_str()).collect();
            return Err(err(
                format!("parameters.{}", names[0]),
                format!(
                    "parameters defined in terms of each other: {}",
                    names.join(", ")
                ),
            ));
        }
        pending = still;
    }
    let mut list: Vec<(String, f64)> = values.iter().map(|(k, v)| (k.clone(), *v)).collect();
    list.sort_by(|a, b| a.0.cmp(&b.0));
    Ok((list, values))
}

fn sensors(
    v: Option<&Value>,
    key: &str,
    n: usize,
    scope: &ParameterScope<'_>,
) -> Result<Sensors, KeyError> {
    let Some(v) = v else {
        return Ok(Sensors {
            names: Vec::new(),
            c: DMatrix::zeros(0, n),
        });
    };
    let t = table(v, key)?;
    known_keys(t, key, &["names", "C"])?;
    let names = names(
        t.get("names")
            .ok_or_else(|| err(join(key, "names"), "missing"))?,
        &join(key, "names"),
    )?;
    let c = matrix(
        t.get("C").ok_or_else(|| err(join(key, "C"), "missing"))?,
        &join(key, "C"),
        names.len(),
        n,
        "sensor name",
        "state",
        scope,
    )?;
    Ok(Sensors { names, c })
}

impl System {
    /// Reads ([`MAX_FILE_BYTES`] at most, a regular file) and validates a system file.
    pub fn from_file(path: &Path) -> Result<Self, SystemError> {
        let text = read_file(path)?;
        Self::from_toml_str(&text).map_err(|e| e.in_file(path))
    }

    /// Parses and validates TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, SystemError> {
        let doc: toml::Table = toml::from_str(text).map_err(|e| SystemError::File {
            path: "<string>".into(),
            message: e.to_string(),
        })?;
        Ok(Self::from_table(&doc)?)
    }

    fn from_table(doc: &toml::Table) -> Result<Self, KeyError> {
        known_keys(doc, "", TOP_KEYS)?;
        let required = |k: &str| doc.get(k).ok_or_else(|| err(k, "missing"));
        let name = string(required("name")?, "name")?.to_string();
        check_identifier(&name, "name")?;
        let optional_text = |k: &str| -> Result<Option<String>, KeyError> {
            doc.get(k)
                .map(|v| string(v, k).map(str::to_string))
                .transpose()
        };
        let description = optional_text("description")?;
        let source = optional_text("source")?;
        let states = names(required("states")?, "states")?;
        if states.is_empty() {
            return Err(err("states", "needs at least one state"));
        }
        let inputs = match doc.get("inputs") {
            Some(v) => names(v, "inputs")?,
            None => Vec::new(),
        };
        if let Some(dup) = inputs.iter().find(|i| states.contains(i)) {
            return Err(err("inputs", format!("`{dup}` is also a state name")));
        }
        let (n, m) = (states.len(), inputs.len());
        let vars = variables(&states, &inputs);
        for v in &vars {
            if crate::expr::Func::from_name(v).is_some() || v == "pi" {
                return Err(err("states", format!("`{v}` is a built-in name")));
            }
        }
        let (parameters, values) = parameters(doc.get("parameters"), &vars)?;
        let pscope = ParameterScope { values: &values };
        let a = matrix(required("A")?, "A", n, n, "state", "state", &pscope)?;
        let b = match doc.get("B") {
            Some(v) => matrix(v, "B", n, m, "state", "input", &pscope)?,
            None if m == 0 => DMatrix::zeros(n, 0),
            None => return Err(err("B", "missing (the system has inputs)")),
        };

        // f: one expression per state.
        let mut graph = Graph::new();
        let fscope = FieldScope {
            variables: &vars,
            parameters: ParameterScope { values: &values },
        };
        let (f, f_text) = match doc.get("f") {
            None => (vec![graph.num(0.0); n], vec!["0".to_string(); n]),
            Some(v) => {
                let items = array(v, "f")?;
                if items.len() != n {
                    return Err(err(
                        "f",
                        format!(
                            "has {} expressions, expected {n} (one per state: {})",
                            items.len(),
                            states.join(", ")
                        ),
                    ));
                }
                let mut ids = Vec::with_capacity(n);
                let mut texts = Vec::with_capacity(n);
                for (i, item) in items.iter().enumerate() {
                    let key = format!("f[{}] (d{}/dt)", i + 1, states[i]);
                    let text = match item {
                        Value::String(s) => s.clone(),
                        other => {
                            let x = number(other, &key)?;
                            format!("{x:?}")
                        }
                    };
                    let id = graph
                        .parse(&text, &fscope)
                        .map_err(|e| expr_error(&key, &text, e))?;
                    ids.push(id);
                    texts.push(text);
                }
                (ids, texts)
            }
        };
        let mut jacobian_x = Vec::with_capacity(n * n);
        let mut jacobian_u = Vec::with_capacity(n * m);
        for &fi in &f {
            for j in 0..n {
                jacobian_x.push(graph.derivative(fi, j as u32, &mut HashMap::new()));
            }
            for k in 0..m {
                jacobian_u.push(graph.derivative(fi, (n + k) as u32, &mut HashMap::new()));
            }
        }
        let program = Program::compile(&graph, &f, n + m);
        let jacobian_program = Program::compile(&graph, &jacobian_x, n + m);
        let input_jacobian_program = Program::compile(&graph, &jacobian_u, n + m);
        let field = VectorField {
            graph,
            f,
            jacobian_x,
            jacobian_u,
            program,
            jacobian_program,
            input_jacobian_program,
        };

        let (mm, disturbances) = match doc.get("M") {
            None => {
                if doc.contains_key("disturbances") {
                    return Err(err("disturbances", "given without M"));
                }
                (DMatrix::zeros(n, 0), Vec::new())
            }
            Some(v) => {
                let cols = array(v, "M")?
                    .first()
                    .and_then(Value::as_array)
                    .map_or(0, Vec::len);
                let d_names = match doc.get("disturbances") {
                    Some(v) => names(v, "disturbances")?,
                    None => (1..=cols).map(|k| format!("d{k}")).collect(),
                };
                let mm = matrix(v, "M", n, d_names.len(), "state", "disturbance", &pscope)?;
                (mm, d_names)
            }
        };

        let sensors_table = doc
            .get("sensors")
            .map(|v| table(v, "sensors"))
            .transpose()?;
        if let Some(t) = sensors_table {
            known_keys(t, "sensors", &["clean", "faulty"])?;
        }
        let clean = sensors(
            sensors_table.and_then(|t| t.get("clean")),
            "sensors.clean",
            n,
            &pscope,
        )?;
        let faulty = sensors(
            sensors_table.and_then(|t| t.get("faulty")),
            "sensors.faulty",
            n,
            &pscope,
        )?;
        if clean.names.is_empty() && faulty.names.is_empty() {
            return Err(err(
                "sensors",
                "no sensors: give [sensors] clean and/or faulty, each with names and C",
            ));
        }
        if let Some(dup) = faulty.names.iter().find(|s| clean.names.contains(s)) {
            return Err(err(
                "sensors.faulty.names",
                format!("`{dup}` is also a clean sensor"),
            ));
        }

        let (e, actuator_channels, actuator_is_b) = match doc.get("faults") {
            None => (DMatrix::zeros(n, 0), Vec::new(), false),
            Some(v) => {
                let t = table(v, "faults")?;
                known_keys(t, "faults", &["actuator", "actuator_channels"])?;
                match t.get("actuator") {
                    None => {
                        if t.contains_key("actuator_channels") {
                            return Err(err("faults.actuator_channels", "given without actuator"));
                        }
                        (DMatrix::zeros(n, 0), Vec::new(), false)
                    }
                    Some(Value::String(s)) if s == "B" => {
                        if t.contains_key("actuator_channels") {
                            return Err(err(
                                "faults.actuator_channels",
                                "with actuator = \"B\" the channels are the inputs, named after them",
                            ));
                        }
                        if m == 0 {
                            return Err(err(
                                "faults.actuator",
                                "\"B\" but the system has no inputs",
                            ));
                        }
                        (b.clone(), inputs.clone(), true)
                    }
                    Some(Value::String(s)) => {
                        return Err(err(
                            "faults.actuator",
                            format!(
                                "\"{s}\": write \"B\" (E_p = B, one channel per input) or a matrix with one row per state"
                            ),
                        ));
                    }
                    Some(v) => {
                        let cols = array(v, "faults.actuator")?
                            .first()
                            .and_then(Value::as_array)
                            .map_or(0, Vec::len);
                        let ch = match t.get("actuator_channels") {
                            Some(v) => names(v, "faults.actuator_channels")?,
                            None => (1..=cols).map(|k| format!("a{k}")).collect(),
                        };
                        let e = matrix(
                            v,
                            "faults.actuator",
                            n,
                            ch.len(),
                            "state",
                            "actuator fault channel",
                            &pscope,
                        )?;
                        (e, ch, false)
                    }
                }
            }
        };

        let lipschitz = lipschitz_spec(doc.get("lipschitz"), &vars)?;
        let mut design = DesignOptions::default();
        if let Some(v) = doc.get("design") {
            let t = table(v, "design")?;
            let keys: Vec<&str> = design.fields().iter().map(|(k, _)| *k).collect();
            known_keys(t, "design", &keys)?;
            for (k, v) in t {
                let key = format!("design.{k}");
                let x = number(v, &key)?;
                let non_negative = matches!(k.as_str(), "eta_s" | "k_rho" | "rho_bar_max");
                if !(x > 0.0 || (non_negative && x == 0.0)) {
                    return Err(err(
                        key,
                        format!("{x} must be {}", if non_negative { ">= 0" } else { "> 0" }),
                    ));
                }
                design.set(k, x);
            }
            if design.g1 >= design.sigma0 {
                return Err(err(
                    "design.g1",
                    format!(
                        "{} must be below design.sigma0 = {} (SPEC §4: Σ ≻ G₁)",
                        design.g1, design.sigma0
                    ),
                ));
            }
        }

        let mut sys = System {
            name,
            description,
            source,
            states,
            inputs,
            parameters,
            a,
            b,
            f_text,
            field,
            clean,
            faulty,
            e,
            actuator_channels,
            actuator_is_b,
            m: mm,
            disturbances,
            lipschitz,
            design,
            hash: String::new(),
        };
        sys.hash = sys.compute_hash();
        Ok(sys)
    }

    pub fn n(&self) -> usize {
        self.states.len()
    }

    pub fn m(&self) -> usize {
        self.inputs.len()
    }

    /// Every sensor: the clean ones, then the faulty ones (the plant's output order).
    pub fn sensor_names(&self) -> Vec<&str> {
        self.clean
            .names
            .iter()
            .chain(&self.faulty.names)
            .map(String::as_str)
            .collect()
    }

    /// Every fault channel: the actuator channels, then one per faulty sensor (the order of
    /// the augmented E's columns and of f̂).
    pub fn fault_channels(&self) -> Vec<String> {
        self.actuator_channels
            .iter()
            .map(|c| format!("actuator {c}"))
            .chain(self.faulty.names.iter().map(|s| format!("sensor {s}")))
            .collect()
    }

    /// The rows of f written as something other than the number 0: the columns of H
    /// (f = H φ). A row written as an expression is a row of H even where its parameters make
    /// it vanish (the octorotor's c7 p q with I_xx = I_yy), so that the design's structure does
    /// not change with a parameter value.
    pub fn nonlinear_rows(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|&i| self.f_text[i].trim().parse::<f64>() != Ok(0.0))
            .collect()
    }

    /// Index of a state or input name in [x; u].
    pub fn variable(&self, name: &str) -> Option<usize> {
        self.states
            .iter()
            .chain(&self.inputs)
            .position(|v| v == name)
    }

    /// The canonical form the hash is taken of: everything that changes the design or the
    /// simulation (names, numbers by their bits, the expressions as written, the Lipschitz and
    /// design sections), and not `description` or `source`.
    pub fn canonical(&self) -> String {
        use std::fmt::Write;
        let mut s = String::from("lipsys system v1\n");
        let bits = |m: &DMatrix<f64>| -> String {
            let mut out = format!("{}x{}", m.nrows(), m.ncols());
            for i in 0..m.nrows() {
                for j in 0..m.ncols() {
                    let _ = write!(out, " {:016x}", m[(i, j)].to_bits());
                }
            }
            out
        };
        let _ = writeln!(s, "name {}", self.name);
        let _ = writeln!(s, "states {}", self.states.join(","));
        let _ = writeln!(s, "inputs {}", self.inputs.join(","));
        for (k, v) in &self.parameters {
            let _ = writeln!(s, "parameter {k} {:016x}", v.to_bits());
        }
        let _ = writeln!(s, "A {}", bits(&self.a));
        let _ = writeln!(s, "B {}", bits(&self.b));
        for t in &self.f_text {
            let _ = writeln!(s, "f {}", t.trim());
        }
        let _ = writeln!(s, "M {} {}", self.disturbances.join(","), bits(&self.m));
        let _ = writeln!(
            s,
            "clean {} {}",
            self.clean.names.join(","),
            bits(&self.clean.c)
        );
        let _ = writeln!(
            s,
            "faulty {} {}",
            self.faulty.names.join(","),
            bits(&self.faulty.c)
        );
        let _ = writeln!(
            s,
            "actuator {} {} {}",
            self.actuator_is_b,
            self.actuator_channels.join(","),
            bits(&self.e)
        );
        let l = &self.lipschitz;
        let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{:016x}", v.to_bits()));
        let _ = writeln!(
            s,
            "gamma {} {} {} {}",
            opt(l.gamma),
            opt(l.gamma_input),
            l.samples,
            l.all_columns
        );
        for (k, b) in l.bounds.iter().enumerate() {
            if let Some((lo, hi)) = b {
                let _ = writeln!(s, "box {k} {:016x} {:016x}", lo.to_bits(), hi.to_bits());
            }
        }
        for (k, v) in self.design.fields() {
            let _ = writeln!(s, "design {k} {:016x}", v.to_bits());
        }
        s
    }

    fn compute_hash(&self) -> String {
        let digest = Sha256::digest(self.canonical().as_bytes());
        let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
        format!("sha256:{hex}")
    }

    /// f(x, u) by the compiled program (allocates its registers: for design-time use; the
    /// runtime keeps its own).
    pub fn f(&self, x: &[f64], u: &[f64]) -> Vec<f64> {
        let mut vars = x.to_vec();
        vars.extend_from_slice(u);
        let mut regs = vec![0.0; self.field.program.registers()];
        let mut out = vec![0.0; self.n()];
        self.field.program.eval(&vars, &mut regs, &mut out);
        out
    }

    /// ∂f/∂x at (x, u), n × n.
    pub fn jacobian(&self, x: &[f64], u: &[f64]) -> DMatrix<f64> {
        let mut vars = x.to_vec();
        vars.extend_from_slice(u);
        let p = &self.field.jacobian_program;
        let mut regs = vec![0.0; p.registers()];
        let n = self.n();
        let mut out = vec![0.0; n * n];
        p.eval(&vars, &mut regs, &mut out);
        DMatrix::from_row_slice(n, n, &out)
    }

    /// ∂f/∂u at (x, u), n × m.
    pub fn input_jacobian(&self, x: &[f64], u: &[f64]) -> DMatrix<f64> {
        let mut vars = x.to_vec();
        vars.extend_from_slice(u);
        let p = &self.field.input_jacobian_program;
        let mut regs = vec![0.0; p.registers()];
        let (n, m) = (self.n(), self.m());
        let mut out = vec![0.0; n * m];
        p.eval(&vars, &mut regs, &mut out);
        DMatrix::from_row_slice(n, m, &out)
    }

    /// The names a [lipschitz] box may bound, for messages.
    pub fn variable_names(&self) -> Vec<&str> {
        self.states
            .iter()
            .chain(&self.inputs)
            .map(String::as_str)
            .collect()
    }
}

fn lipschitz_spec(v: Option<&Value>, vars: &[String]) -> Result<LipschitzSpec, KeyError> {
    let mut spec = LipschitzSpec {
        gamma: None,
        gamma_input: None,
        bounds: vec![None; vars.len()],
        samples: 9,
        all_columns: false,
    };
    let Some(v) = v else {
        return Ok(spec);
    };
    let t = table(v, "lipschitz")?;
    known_keys(
        t,
        "lipschitz",
        &["gamma", "gamma_input", "box", "samples", "columns"],
    )?;
    if let Some(v) = t.get("columns") {
        spec.all_columns = match string(v, "lipschitz.columns")? {
            "all" => true,
            "dependent" => false,
            other => {
                return Err(err(
                    "lipschitz.columns",
                    format!("\"{other}\": expected \"dependent\" (default) or \"all\""),
                ));
            }
        };
    }
    for (k, slot) in [
        ("gamma", &mut spec.gamma),
        ("gamma_input", &mut spec.gamma_input),
    ] {
        if let Some(v) = t.get(k) {
            let key = format!("lipschitz.{k}");
            let x = number(v, &key)?;
            if x < 0.0 {
                return Err(err(key, format!("{x} must be >= 0")));
            }
            *slot = Some(x);
        }
    }
    if spec.gamma_input.is_some() && spec.gamma.is_none() {
        return Err(err(
            "lipschitz.gamma_input",
            "given without lipschitz.gamma",
        ));
    }
    if let Some(v) = t.get("samples") {
        let x = number(v, "lipschitz.samples")?;
        if !((2.0..=101.0).contains(&x) && x.fract() == 0.0) {
            return Err(err(
                "lipschitz.samples",
                format!("{x} must be an integer in [2, 101]"),
            ));
        }
        spec.samples = x as usize;
    }
    if let Some(v) = t.get("box") {
        let b = table(v, "lipschitz.box")?;
        for (name, range) in b {
            let key = format!("lipschitz.box.{name}");
            let Some(k) = vars.iter().position(|v| v == name) else {
                let hint = nearest(name, vars.iter().map(String::as_str))
                    .map(|n| format!(" (nearest: `{n}`)"))
                    .unwrap_or_default();
                return Err(err(key, format!("not a state or input{hint}")));
            };
            let items = array(range, &key)?;
            if items.len() != 2 {
                return Err(err(
                    key,
                    format!("expected [lower, upper], found {} values", items.len()),
                ));
            }
            let lo = number(&items[0], &format!("{key}[1]"))?;
            let hi = number(&items[1], &format!("{key}[2]"))?;
            if lo > hi {
                return Err(err(
                    key,
                    format!("[{lo}, {hi}] is reversed: the lower bound exceeds the upper"),
                ));
            }
            spec.bounds[k] = Some((lo, hi));
        }
    }
    Ok(spec)
}

/// The text of a system file: a regular file of at most [`MAX_FILE_BYTES`], in UTF-8 (the path
/// may come from an FMU parameter, as the octorotor's gains file does).
pub fn read_file(path: &Path) -> Result<String, SystemError> {
    crate::files::read_bounded(path, MAX_FILE_BYTES).map_err(|message| SystemError::File {
        path: path.display().to_string(),
        message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = include_str!("../../examples/systems/flexible_joint.toml");

    #[test]
    fn the_issue_example_is_accepted_verbatim() {
        let s = System::from_toml_str(EXAMPLE).unwrap();
        assert_eq!(s.n(), 4);
        assert_eq!(s.m(), 1);
        assert_eq!(s.a[(1, 0)], -48.6);
        assert_eq!(s.b[(1, 0)], 21.6);
        assert_eq!(s.nonlinear_rows(), vec![3]);
        assert_eq!(s.f(&[0.0, 0.0, 0.5, 0.0], &[0.0])[3], -3.33 * 0.5f64.sin());
        let j = s.jacobian(&[0.0, 0.0, 0.5, 0.0], &[0.0]);
        assert_eq!(j[(3, 2)], -3.33 * 0.5f64.cos());
        assert_eq!(j.iter().filter(|v| **v != 0.0).count(), 1);
        assert_eq!(s.e, s.b);
        assert_eq!(s.actuator_channels, vec!["u"]);
        assert_eq!(s.sensor_names(), vec!["omega_m", "theta_l", "theta_m"]);
        assert!(s.hash.starts_with("sha256:") && s.hash.len() == 71);
        // A comment or the description does not change the hash; a number does.
        let commented = format!("# a comment\n{EXAMPLE}");
        assert_eq!(System::from_toml_str(&commented).unwrap().hash, s.hash);
        let changed = EXAMPLE.replace("21.6", "21.7");
        assert_ne!(System::from_toml_str(&changed).unwrap().hash, s.hash);
    }
}
