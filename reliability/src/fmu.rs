//! One loaded FMU binary and what a master knows of it: the modelDescription.xml (read out of
//! the binary with `fmi2rs_get_text`, parsed with our importer's parser), its GUID, and the
//! value references grouped by type; and its FMI 3.0 face: the function table of
//! `fmi_abi::fmi3` resolved from the same binary, and the FMI 3.0 variables.
//!
//! The generic binaries of a system file ([`Loaded::load_system`]) carry no interface:
//! `fmi2rs_get_text` answers an empty text for every kind, as the table is built at
//! instantiation from `resources/system.toml`. Their XML is the one `octoftc fmus` writes into
//! the archive: `lipsys_fmu::layout`'s table of the system (and gains) through
//! `fmi2::xml::model_description`, the call `lipsys_fmu::package` makes.

use crate::abi::Api;
use crate::binaries::{self, Which};
use crate::fuzz::Std;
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

/// An FMI 3.0 variable as docs/fmi.md ("FMI 3.0") defines it from the FMI 2.0 ones: the
/// block `base[1]`…`base[n]` is the array `base` (value reference = its first element's),
/// any other variable is a scalar of the same value reference.
#[derive(Clone, Debug)]
pub struct Var3 {
    pub name: String,
    pub vr: u32,
    pub ty: VarType,
    /// The FMI 2.0 value references of its elements, in order (one for a scalar).
    pub elements: Vec<u32>,
}

/// Group the FMI 2.0 variables (sorted by value reference) into the FMI 3.0 ones.
pub fn group_fmi3(vars: &[Var]) -> Vec<Var3> {
    let mut out: Vec<Var3> = Vec::new();
    for v in vars {
        let base = v
            .name
            .strip_suffix(']')
            .and_then(|n| n.rsplit_once('['))
            .map(|(b, _)| b);
        match (base, out.last_mut()) {
            (Some(b), Some(last))
                if last.name == b
                    && last.ty == v.ty
                    && last.elements.last().is_some_and(|p| p + 1 == v.vr) =>
            {
                last.elements.push(v.vr)
            }
            _ => out.push(Var3 {
                name: base.unwrap_or(&v.name).to_string(),
                vr: v.vr,
                ty: v.ty,
                elements: vec![v.vr],
            }),
        }
    }
    out
}

/// The ABI of one binary a call goes through.
#[derive(Copy, Clone)]
pub enum Abi<'a> {
    V2(&'a crate::abi::Api),
    V3(&'a fmi_abi::fmi3::Functions),
}

/// The functions whose crate::abi::C signature is the same in both standards (up to `char` vs `uint8_t`
/// buffers), called through either.
macro_rules! same_in_both {
    ($($name:ident / $v2:ident ($($a:ident: $t:ty),*) $(-> $r:ty)?;)*) => {
        #[allow(clippy::unnecessary_cast)]
        impl Abi<'_> {
            $(
                /// # Safety
                /// The FMI pointer contract of the function.
                pub unsafe fn $name(self, c: crate::abi::C $(, $a: $t)*) $(-> $r)? {
                    unsafe {
                        match self {
                            Abi::V2(x) => (x.$v2)(c $(, $a as _)*),
                            Abi::V3(x) => (x.$name)(c $(, $a as _)*),
                        }
                    }
                }
            )*
        }
    };
}

same_in_both! {
    get_fmu_state / get_fmu_state (s: *mut crate::abi::State) -> i32;
    free_fmu_state / free_fmu_state (s: *mut crate::abi::State) -> i32;
    serialized_fmu_state_size / serialized_fmu_state_size (s: crate::abi::State, n: *mut usize) -> i32;
    serialize_fmu_state / serialize_fmu_state (s: crate::abi::State, b: *mut u8, n: usize) -> i32;
    deserialize_fmu_state / de_serialize_fmu_state (b: *const u8, n: usize, s: *mut crate::abi::State) -> i32;
}

impl<'a> Abi<'a> {
    /// The FMI 2.0 table, for the functions FMI 3.0 does not have.
    pub fn v2(self) -> &'a crate::abi::Api {
        match self {
            Abi::V2(a) => a,
            Abi::V3(_) => panic!("an FMI 2.0-only function called in an FMI 3.0 program"),
        }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub unsafe fn free_instance(self, c: crate::abi::C) {
        match self {
            Abi::V2(a) => unsafe { (a.free_instance)(c) },
            Abi::V3(a) => unsafe { (a.free_instance)(c) },
        }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub unsafe fn set_fmu_state(self, c: crate::abi::C, s: crate::abi::State) -> i32 {
        match self {
            Abi::V2(a) => unsafe { (a.set_fmu_state)(c, s) },
            Abi::V3(a) => unsafe { (a.set_fmu_state)(c, s) },
        }
    }
    /// The functions that take only the instance: 0 exit initialization, 1 terminate, 2 reset.
    ///
    /// # Safety
    /// `c` NULL or a live instance.
    ///
    /// (The three are one array per table, so one dispatch serves them.)
    unsafe fn instance_only(self, c: crate::abi::C, k: u8) -> i32 {
        let (f2, f3) = match self {
            Abi::V2(a) => (
                Some([a.exit_initialization_mode, a.terminate, a.reset]),
                None,
            ),
            Abi::V3(a) => (
                None,
                Some([a.exit_initialization_mode, a.terminate, a.reset]),
            ),
        };
        match (f2, f3) {
            (Some(f), _) => unsafe { f[k as usize](c) },
            (_, Some(f)) => unsafe { f[k as usize](c) },
            _ => unreachable!(),
        }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub unsafe fn exit_initialization_mode(self, c: crate::abi::C) -> i32 {
        unsafe { self.instance_only(c, 0) }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub unsafe fn terminate(self, c: crate::abi::C) -> i32 {
        unsafe { self.instance_only(c, 1) }
    }
    /// # Safety
    /// `c` NULL or a live instance.
    pub unsafe fn reset(self, c: crate::abi::C) -> i32 {
        unsafe { self.instance_only(c, 2) }
    }
}

/// A loaded FMU binary.
pub struct Loaded {
    pub which: Which,
    /// The model identifier of the modelDescription.xml (`octorotor_plant`,
    /// `flexible_joint_ftc`, …).
    pub identifier: String,
    pub api: Api,
    /// The FMI 3.0 functions of the same binary.
    pub api3: fmi_abi::fmi3::Functions,
    /// The FMI 3.0 variables, in value-reference order.
    pub vars3: Vec<Var3>,
    /// Their value references by type: Real (Float64), Integer (Int32), Boolean, String.
    pub refs3: [Vec<u32>; 4],
    /// The FMI 2.0 references of array elements after the first: not FMI 3.0 references.
    pub inner3: Vec<u32>,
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
    /// Keeps the FMI 3.0 function pointers valid (a second handle on the same library).
    _lib3: libloading::Library,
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
        Self::with_xml(which, &path, api, &xml)
    }

    /// Load `which` of the generated pair of `files.system` (with `files.gains`): the generic
    /// binary of [`binaries::binary_of`] and the modelDescription.xml `octoftc fmus` writes for
    /// that system. Checked on the way: the binary itself has no XML (`fmi2rs_get_text` is
    /// empty), the FMI 2.0 GUID is the interface's, and the FMI 3.0 XML of the same table has
    /// it as its instantiation token and the FMI 3.0 variables of [`group_fmi3`].
    pub fn load_system(which: Which, files: &binaries::SystemFiles) -> Result<Loaded, String> {
        let path = binaries::binary_of(binaries::Fmus::System, which)?;
        let api = Api::load(&path)?;
        let read = |p: &std::path::Path| {
            std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))
        };
        let system = read(&files.system)?;
        let interface = match which {
            Which::Plant => lipsys_fmu::definition::plant_from_text(&system)
                .map(|d| d.interface)
                .map_err(|e| format!("{}: {}", files.system.display(), e.message))?,
            Which::Ftc => lipsys_fmu::definition::ftc_from_texts(&system, &read(&files.gains)?)
                .map(|d| d.interface)
                .map_err(|e| format!("{}: {}", files.gains.display(), e.message))?,
        };
        if let Ok(text) = api.text(fmi2::ffi::text_kind::MODEL_DESCRIPTION)
            && !text.is_empty()
        {
            return Err(format!(
                "{}: a generic binary answers a modelDescription.xml of its own",
                path.display()
            ));
        }
        let xml = fmi2::xml::model_description(interface.info(), interface.variables())
            .map_err(|e| format!("the FMI 2.0 XML of {}: {e}", files.system.display()))?;
        let loaded = Self::with_xml(which, &path, api, &xml)?;
        if loaded.guid != interface.guid() {
            return Err(format!(
                "the XML's GUID {} is not the interface's {}",
                loaded.guid,
                interface.guid()
            ));
        }
        let xml3 = fmi3::xml::model_description(interface.info(), interface.variables())
            .map_err(|e| format!("the FMI 3.0 XML of {}: {e}", files.system.display()))?;
        if !xml3.contains(&format!("instantiationToken=\"{}\"", loaded.guid)) {
            return Err("the FMI 3.0 XML has another instantiation token".into());
        }
        let variables = xml3.split("<ModelStructure").next().unwrap_or_default();
        let refs3: Vec<u32> = variables
            .split("valueReference=\"")
            .skip(1)
            .filter_map(|t| t.split('"').next()?.parse().ok())
            .collect();
        let mut ours: Vec<u32> = loaded.vars3.iter().map(|v| v.vr).collect();
        let mut theirs = refs3.clone();
        ours.sort_unstable();
        theirs.sort_unstable();
        if ours != theirs {
            return Err(format!(
                "the FMI 3.0 XML's value references {theirs:?} are not the FMI 3.0 variables {ours:?}"
            ));
        }
        Ok(loaded)
    }

    /// A loaded binary and the FMI 2.0 modelDescription.xml a master has of it.
    fn with_xml(
        which: Which,
        path: &std::path::Path,
        api: Api,
        xml: &str,
    ) -> Result<Loaded, String> {
        // SAFETY: as in `Api::load`; the symbols have the FMI 3.0 signatures of the table.
        let lib3 = unsafe { libloading::Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        let api3 = unsafe { fmi_abi::fmi3::Functions::resolve(&lib3) }
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let md = ModelDescription::parse(xml).map_err(|e| e.to_string())?;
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
        let vars3 = group_fmi3(&vars);
        Ok(Loaded {
            which,
            identifier: md.co_simulation.model_identifier.clone(),
            reals: of(VarType::Real),
            integers: of(VarType::Integer),
            booleans: of(VarType::Boolean),
            strings: of(VarType::String),
            real_parameters,
            real_inputs,
            max_vr: vars.iter().map(|v| v.vr).max().unwrap_or(0),
            refs3: [
                VarType::Real,
                VarType::Integer,
                VarType::Boolean,
                VarType::String,
            ]
            .map(|t| vars3.iter().filter(|v| v.ty == t).map(|v| v.vr).collect()),
            inner3: vars3
                .iter()
                .flat_map(|v| v.elements.iter().skip(1).copied())
                .collect(),
            vars3,
            vars,
            api3,
            _lib3: lib3,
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

    /// The function table of `std`.
    pub fn abi(&self, std: Std) -> Abi<'_> {
        match std {
            Std::Fmi2 => Abi::V2(&self.api),
            Std::Fmi3 => Abi::V3(&self.api3),
        }
    }

    /// The FMI 3.0 variable whose value reference is `vr` (not an element's).
    pub fn var3(&self, vr: u32) -> Option<&Var3> {
        self.vars3
            .binary_search_by_key(&vr, |v| v.vr)
            .ok()
            .map(|i| &self.vars3[i])
    }

    /// The FMI 3.0 variable holding the element of FMI 2.0 value reference `vr`, and the
    /// element's index in it.
    pub fn array_of(&self, vr: u32) -> Option<(&Var3, usize)> {
        let i = self.vars3.partition_point(|v| v.vr <= vr).checked_sub(1)?;
        let v = &self.vars3[i];
        v.elements.iter().position(|e| *e == vr).map(|k| (v, k))
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.vars
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{} has no variable {name}", self.identifier))
            .vr
    }
}
