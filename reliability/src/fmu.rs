//! One loaded FMU binary and what a master knows of it: the modelDescription.xml (read out of
//! the binary with `fmi2rs_get_text`, parsed with our importer's parser), its GUID, and the
//! value references grouped by type.

use crate::abi::Api;
use crate::binaries::{self, Which};
use fmi2_import::{Causality, Initial, ModelDescription, VarType, Variability, VariableKind};

/// What the harness needs of one variable.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `initial` as written (the layer writes the effective value wherever FMI allows it).
    pub initial: Option<Initial>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub start: Option<f64>,
}

/// A loaded FMU binary.
pub struct Loaded {
    pub which: Which,
    pub api: Api,
    pub guid: String,
    /// The 16 GUID bytes the FMUstate header carries (docs/fmi.md, FMUstate byte format).
    pub guid16: [u8; 16],
    pub md: ModelDescription,
    pub vars: Vec<Var>,
    pub reals: Vec<u32>,
    pub integers: Vec<u32>,
    pub booleans: Vec<u32>,
    pub strings: Vec<u32>,
    /// Real parameters (for the fuzzer's initialisation macro).
    pub real_parameters: Vec<u32>,
    /// Real inputs, in vr order (the plant's `Omega[1..8]`, the controller's `y`, `ref`).
    pub real_inputs: Vec<u32>,
    pub max_vr: u32,
}

/// Parse `{8-4-4-4-12}` into its 16 bytes.
pub fn guid_bytes(guid: &str) -> Result<[u8; 16], String> {
    let hex: String = guid.chars().filter(|c| c.is_ascii_hexdigit()).collect();
    if hex.len() != 32 {
        return Err(format!("GUID {guid} does not have 32 hex digits"));
    }
    let mut out = [0u8; 16];
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

impl Loaded {
    /// Load `which` from [`binaries::binary`].
    pub fn load(which: Which) -> Result<Loaded, String> {
        let path = binaries::binary(which)?;
        let api = Api::load(&path)?;
        let xml = api.text(fmi2::ffi::text_kind::MODEL_DESCRIPTION)?;
        let md = ModelDescription::parse(&xml).map_err(|e| e.to_string())?;
        let guid = md.guid.clone();
        let guid16 = guid_bytes(&guid)?;
        let vars: Vec<Var> = md
            .variables
            .iter()
            .map(|v| {
                let (min, max, start) = match &v.kind {
                    VariableKind::Real {
                        min, max, start, ..
                    } => (*min, *max, *start),
                    VariableKind::Integer {
                        min, max, start, ..
                    } => (min.map(f64::from), max.map(f64::from), start.map(f64::from)),
                    VariableKind::Boolean { start, .. } => {
                        (None, None, start.map(|b| f64::from(u8::from(b))))
                    }
                    _ => (None, None, None),
                };
                Var {
                    name: v.name.clone(),
                    vr: v.value_reference,
                    ty: v.var_type(),
                    causality: v.causality,
                    variability: v.variability,
                    initial: v.initial,
                    min,
                    max,
                    start,
                }
            })
            .collect();
        let of = |ty: VarType| -> Vec<u32> {
            vars.iter().filter(|v| v.ty == ty).map(|v| v.vr).collect()
        };
        let real_parameters = vars
            .iter()
            .filter(|v| v.ty == VarType::Real && v.causality == Causality::Parameter)
            .map(|v| v.vr)
            .collect();
        let real_inputs = vars
            .iter()
            .filter(|v| v.ty == VarType::Real && v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        Ok(Loaded {
            which,
            reals: of(VarType::Real),
            integers: of(VarType::Integer),
            booleans: of(VarType::Boolean),
            strings: of(VarType::String),
            real_parameters,
            real_inputs,
            max_vr: vars.iter().map(|v| v.vr).max().unwrap_or(0),
            vars,
            api,
            guid,
            guid16,
            md,
        })
    }

    pub fn var(&self, vr: u32) -> Option<&Var> {
        self.vars
            .binary_search_by_key(&vr, |v| v.vr)
            .ok()
            .map(|i| &self.vars[i])
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.which.model_identifier()))
            .vr
    }
}
