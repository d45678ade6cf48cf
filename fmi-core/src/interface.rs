//! The interface of a model: its [`ModelInfo`] and variable table, validated once, with what
//! every call needs derived from it (the value-reference index, the states each variable may
//! be set in, the GUID). An instance holds a `&'static Interface`; nothing is derived again at
//! instantiation or in a step.
//!
//! Two ways to make one, with the same result:
//! - [`Interface::compiled`]: a table written as `const` blocks (`crate::blocks`), what the
//!   octorotor FMUs and the fixture do;
//! - [`Interface::intern`]: a table built at run time — for a generic FMU binary whose
//!   variables come from a system file in its `resources/` (read at instantiation), and for a
//!   tool that writes such an FMU's modelDescription.xml from the same file without a compiler.
//!   Its strings are made `'static` with [`intern_str`], and the interface itself is kept once
//!   per distinct content: a binary instantiated a thousand times with one system file holds
//!   one copy, as a compiled table is one copy.
//!
//! Both are kept for the life of the process (as [`crate::table::index_of`] keeps an index):
//! the memory is bounded by the number of distinct interfaces a process meets.

use crate::guid;
use crate::instance::settable_states;
use crate::model::ModelInfo;
use crate::table::{self, TableError, VarType, Variable, VrIndex};
use std::collections::HashSet;
use std::sync::Mutex;

/// A validated model interface (see the module documentation).
#[derive(Debug)]
pub struct Interface {
    info: ModelInfo,
    variables: &'static [Variable],
    index: &'static VrIndex,
    /// `settable[i]`: the states (as [`crate::MachineState::bit`]s) in which variable `i` may be
    /// set — the per-variable rule of every setter, looked up instead of derived per value.
    settable: Box<[u16]>,
    guid16: [u8; 16],
    guid: String,
}

impl Interface {
    /// Validate `variables` ([`table::validate`]) and derive the index, the settable states and
    /// the GUID. The model information is checked where XML is written
    /// ([`crate::xml::check_info`]).
    pub fn new(info: ModelInfo, variables: &'static [Variable]) -> Result<Self, TableError> {
        table::validate(variables)?;
        let guid16 = guid::guid_bytes(&info, variables);
        Ok(Interface {
            info,
            variables,
            index: table::index_of(variables),
            settable: variables.iter().map(settable_states).collect(),
            guid16,
            guid: guid::format_guid(&guid16),
        })
    }

    /// The interface of a table compiled into the binary, made on first use and kept: one per
    /// table per process. An invalid table is an error every time (it is never kept).
    pub fn compiled(
        info: &'static ModelInfo,
        variables: &'static [Variable],
    ) -> Result<&'static Interface, TableError> {
        static COMPILED: Mutex<Vec<&'static Interface>> = Mutex::new(Vec::new());
        let mut known = COMPILED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(found) = known
            .iter()
            .find(|i| core::ptr::eq(i.variables, variables) && i.info == *info)
        {
            return Ok(found);
        }
        let made: &'static Interface = Box::leak(Box::new(Interface::new(*info, variables)?));
        known.push(made);
        Ok(made)
    }

    /// The interface of a table built at run time, kept once per distinct content: a second
    /// call with an equal table returns the first one's interface (and frees `variables`).
    /// Make the table's strings with [`intern_str`] and its dependency lists with
    /// [`intern_vrs`].
    pub fn intern(
        info: ModelInfo,
        variables: Vec<Variable>,
    ) -> Result<&'static Interface, TableError> {
        static INTERNED: Mutex<Vec<&'static Interface>> = Mutex::new(Vec::new());
        let mut known = INTERNED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(found) = known
            .iter()
            .find(|i| i.info == info && i.variables == variables.as_slice())
        {
            return Ok(found);
        }
        table::validate(&variables)?;
        let variables: &'static [Variable] = Box::leak(variables.into_boxed_slice());
        let made: &'static Interface = Box::leak(Box::new(Interface::new(info, variables)?));
        known.push(made);
        Ok(made)
    }

    pub fn info(&self) -> &ModelInfo {
        &self.info
    }

    /// The variable table, sorted by value reference.
    #[inline]
    pub fn variables(&self) -> &'static [Variable] {
        self.variables
    }

    /// Table positions by value reference.
    #[inline]
    pub fn index(&self) -> &'static VrIndex {
        self.index
    }

    /// The states each variable may be set in, by table position
    /// ([`crate::instance::settable_states`]).
    #[inline]
    pub fn settable(&self) -> &[u16] {
        &self.settable
    }

    /// The first 16 bytes of the interface hash: the GUID's bytes, which an FMUstate carries.
    pub fn guid_bytes(&self) -> &[u8; 16] {
        &self.guid16
    }

    /// The GUID (FMI 2.0) and instantiation token (FMI 3.0), `{8-4-4-4-12}`.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// How many variables of type `ty` the table has.
    pub fn count(&self, ty: VarType) -> usize {
        self.variables.iter().filter(|v| v.ty == ty).count()
    }
}

/// `s` as a `&'static str`, kept once per distinct text for the process's life: the names,
/// units and descriptions of a table built at run time ([`Interface::intern`]).
pub fn intern_str(s: &str) -> &'static str {
    static STRINGS: Mutex<Option<HashSet<&'static str>>> = Mutex::new(None);
    let mut known = STRINGS.lock().unwrap_or_else(|e| e.into_inner());
    let set = known.get_or_insert_with(HashSet::new);
    if let Some(found) = set.get(s) {
        return found;
    }
    let made: &'static str = Box::leak(s.to_owned().into_boxed_str());
    set.insert(made);
    made
}

/// `vrs` as a `&'static [u32]`, kept once per distinct list: the dependency lists of a table
/// built at run time.
pub fn intern_vrs(vrs: &[u32]) -> &'static [u32] {
    static LISTS: Mutex<Vec<&'static [u32]>> = Mutex::new(Vec::new());
    let mut known = LISTS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(found) = known.iter().find(|l| **l == vrs) {
        return found;
    }
    let made: &'static [u32] = Box::leak(vrs.to_vec().into_boxed_slice());
    known.push(made);
    made
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::MachineState;

    const INFO: ModelInfo = ModelInfo::new("gain", "Gain");

    /// A table of `n` gains `k[i]`, inputs `u[i]` and outputs `y[i]`, built at run time as a
    /// generic FMU builds one from its system file.
    fn runtime_table(n: u32) -> Vec<Variable> {
        let mut vars = vec![Variable::real("time", 0).independent()];
        for (group, make) in [
            (
                100,
                (|v: Variable| v.input(0.0)) as fn(Variable) -> Variable,
            ),
            (200, |v: Variable| v.parameter(1.0)),
            (300, |v: Variable| v.output().depends_on(intern_vrs(&[]))),
        ] {
            let base = ["u", "k", "y"][(group / 100 - 1) as usize];
            for i in 0..n {
                let name = intern_str(&format!("{base}[{}]", i + 1));
                vars.push(make(Variable::real(name, group + i)));
            }
        }
        vars
    }

    #[test]
    fn a_table_built_at_run_time_is_kept_once_per_content() {
        let a = Interface::intern(INFO, runtime_table(3)).unwrap();
        let b = Interface::intern(INFO, runtime_table(3)).unwrap();
        let c = Interface::intern(INFO, runtime_table(4)).unwrap();
        assert!(core::ptr::eq(a, b), "the same content is one interface");
        assert!(!core::ptr::eq(a, c));
        assert_eq!(a.variables().len(), 10);
        assert_eq!(c.variables()[5].name, "k[1]");
        assert!(core::ptr::eq(a.variables()[1].name, b.variables()[1].name));
        assert_ne!(a.guid(), c.guid(), "the GUID follows the table");
        // What every setter looks up: an input may be set in Step Mode, a parameter not.
        let at = |vr| a.index().get(vr).unwrap();
        assert_ne!(a.settable()[at(100)] & MachineState::StepComplete.bit(), 0);
        assert_eq!(a.settable()[at(200)] & MachineState::StepComplete.bit(), 0);
        let bad = vec![
            Variable::real("x", 1).output(),
            Variable::real("x", 0).output(),
        ];
        assert!(Interface::intern(INFO, bad).is_err());
    }

    #[test]
    fn a_compiled_table_is_one_interface_per_process_with_the_guid_of_its_table() {
        static VARS: [Variable; 2] = [
            Variable::real("time", 0).independent(),
            Variable::real("u", 1).input(0.0),
        ];
        static INFO2: ModelInfo = ModelInfo::new("m", "M");
        let a = Interface::compiled(&INFO2, &VARS).unwrap();
        assert!(core::ptr::eq(
            a,
            Interface::compiled(&INFO2, &VARS).unwrap()
        ));
        assert_eq!(a.guid(), guid::guid(&INFO2, &VARS));
        assert_eq!(a.count(VarType::Real), 2);
    }
}
