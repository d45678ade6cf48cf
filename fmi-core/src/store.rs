//! The values an FMU keeps exactly as the master set them: its parameters and inputs.
//!
//! A model with many parameters (one per physical constant and per fault channel) would
//! otherwise need one struct field, one getter arm and one setter arm per variable. A [`Store`]
//! holds every Real, Integer and Boolean parameter or input of a table in fixed arrays indexed
//! by table position, starts them at the table's start values (so the table stays the single
//! source of the defaults), and is allocation-free to read and write. The model maps the stored
//! values into its own configuration types where it needs them (at initialization), and
//! computes its outputs itself. Strings are not stored here (they own heap memory).

use crate::model::ModelError;
use crate::state::{Reader, Writer};
use crate::table::{self, Causality, Start, VarType, Variable};

/// Parameters and inputs of a table of N variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Store<const N: usize> {
    vars: &'static [Variable],
    index: &'static table::VrIndex,
    reals: [f64; N],
    integers: [i32; N],
    booleans: [bool; N],
}

/// Is this variable kept in a [`Store`]?
pub fn is_stored(v: &Variable) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input) && v.ty != VarType::String
}

impl<const N: usize> Store<N> {
    /// Every stored variable at its start value. `vars` must have exactly N entries, sorted by
    /// value reference (a validated table).
    pub fn new(vars: &'static [Variable]) -> Self {
        assert_eq!(
            vars.len(),
            N,
            "Store<{N}> made for a table of {}",
            vars.len()
        );
        let mut s = Store {
            vars,
            index: table::index_of(vars),
            reals: [0.0; N],
            integers: [0; N],
            booleans: [false; N],
        };
        for (i, v) in vars.iter().enumerate() {
            match v.start {
                Some(Start::Real(x)) => s.reals[i] = x,
                Some(Start::Integer(x)) => s.integers[i] = x,
                Some(Start::Boolean(x)) => s.booleans[i] = x,
                _ => {}
            }
        }
        s
    }

    /// Table position of a stored variable of type `ty`.
    #[inline]
    fn slot(&self, vr: u32, ty: VarType) -> Option<usize> {
        let i = self.index.get(vr)?;
        let v = &self.vars[i];
        (v.ty == ty && is_stored(v)).then_some(i)
    }

    #[inline]
    pub fn real(&self, vr: u32) -> Option<f64> {
        self.slot(vr, VarType::Real).map(|i| self.reals[i])
    }
    /// `false` (and nothing written) when `vr` is not a stored Real.
    #[inline]
    pub fn set_real(&mut self, vr: u32, x: f64) -> bool {
        self.slot(vr, VarType::Real)
            .map(|i| self.reals[i] = x)
            .is_some()
    }
    /// Write the stored Reals with value references `first_vr, first_vr + 1, …` (a vector
    /// input set in one call). `false`, and nothing written, unless every one is a stored Real.
    #[inline]
    pub fn set_real_run(&mut self, first_vr: u32, values: &[f64]) -> bool {
        if values.is_empty() {
            return true;
        }
        let Some(start) = self.slot(first_vr, VarType::Real) else {
            return false;
        };
        let stored = self
            .stored_real_run(start, first_vr, values.len())
            .is_some();
        if stored {
            self.reals[start..start + values.len()].copy_from_slice(values);
        }
        stored
    }
    pub fn integer(&self, vr: u32) -> Option<i32> {
        self.slot(vr, VarType::Integer).map(|i| self.integers[i])
    }
    pub fn set_integer(&mut self, vr: u32, x: i32) -> bool {
        self.slot(vr, VarType::Integer)
            .map(|i| self.integers[i] = x)
            .is_some()
    }
    pub fn boolean(&self, vr: u32) -> Option<bool> {
        self.slot(vr, VarType::Boolean).map(|i| self.booleans[i])
    }
    pub fn set_boolean(&mut self, vr: u32, x: bool) -> bool {
        self.slot(vr, VarType::Boolean)
            .map(|i| self.booleans[i] = x)
            .is_some()
    }

    /// [`Store::set_real`] as a model's `set_real`: an unknown reference is the model's error.
    pub fn put_real(&mut self, vr: u32, x: f64) -> Result<(), ModelError> {
        self.set_real(vr, x)
            .then_some(())
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    /// [`Store::integer`] as a model's `get_integer`.
    pub fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.integer(vr).ok_or_else(|| ModelError::unknown_vr(vr))
    }

    /// [`Store::set_integer`] as a model's `set_integer`.
    pub fn put_integer(&mut self, vr: u32, x: i32) -> Result<(), ModelError> {
        self.set_integer(vr, x)
            .then_some(())
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    /// [`Store::boolean`] as a model's `get_boolean`.
    pub fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        self.boolean(vr).ok_or_else(|| ModelError::unknown_vr(vr))
    }

    /// [`Store::set_boolean`] as a model's `set_boolean`.
    pub fn put_boolean(&mut self, vr: u32, x: bool) -> Result<(), ModelError> {
        self.set_boolean(vr, x)
            .then_some(())
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    /// The K stored Reals with value references `first_vr, first_vr + 1, …` (a vector
    /// parameter or input). Panics if they are not K consecutive stored Reals: the value
    /// references are the model's own constants, so that is a programming error, caught by its
    /// tests (and by the layer as `fmi2Fatal`, never a crash).
    pub fn reals<const K: usize>(&self, first_vr: u32) -> [f64; K] {
        let start = self
            .slot(first_vr, VarType::Real)
            .unwrap_or_else(|| panic!("vr {first_vr} is not a stored Real"));
        let mut out = [0.0; K];
        match self.stored_real_run(start, first_vr, K) {
            Some(values) => out.copy_from_slice(values),
            None => panic!("vr {first_vr} does not start {K} consecutive stored Reals"),
        }
        out
    }

    /// The stored values of the `len` table entries from position `start`, if they are stored
    /// Reals with the references `first_vr, first_vr + 1, …` ([`table::consecutive`]).
    #[inline]
    fn stored_real_run(&self, start: usize, first_vr: u32, len: usize) -> Option<&[f64]> {
        let run = table::consecutive(self.vars, start, first_vr, len)?;
        let stored = run.iter().all(|v| v.ty == VarType::Real && is_stored(v));
        stored.then(|| &self.reals[start..start + len])
    }

    /// Append every stored value (little-endian; see [`crate::state`]).
    pub fn save(&self, w: &mut Writer<'_>) {
        w.f64s(&self.reals);
        for x in self.integers {
            w.i32(x);
        }
        for b in self.booleans {
            w.bool(b);
        }
    }

    /// Read values written by [`Store::save`] for the same table. Every stored value must be one
    /// `fmi2SetXXX` accepts (finite, inside the variable's `[min, max]`): a re-signed FMUstate can
    /// carry anything, and would otherwise inject a NaN input (docs/reliability.md, F7).
    pub fn restore(&self, r: &mut Reader<'_>) -> Result<Self, String> {
        let mut s = self.clone();
        for x in &mut s.reals {
            *x = r.f64()?;
        }
        for x in &mut s.integers {
            *x = r.i32()?;
        }
        for b in &mut s.booleans {
            *b = r.bool()?;
        }
        for (i, v) in self.vars.iter().enumerate() {
            if !is_stored(v) {
                continue;
            }
            let x = match v.ty {
                VarType::Real => s.reals[i],
                VarType::Integer => f64::from(s.integers[i]),
                _ => continue,
            };
            if !x.is_finite() || v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
                return Err(format!(
                    "the stored value {x} of \"{}\" is not one fmi2Set{} accepts",
                    v.name,
                    v.ty.xml_name()
                ));
            }
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VARS: [Variable; 6] = [
        Variable::real("time", 0).independent(),
        Variable::real("u[1]", 1).input(0.5),
        Variable::real("u[2]", 2).input(1.5),
        Variable::real("y", 3).output().depends_on(&[]),
        Variable::integer("n", 4).parameter(7.0),
        Variable::boolean("on", 5).parameter(1.0),
    ];

    #[test]
    fn starts_at_the_table_values_and_stores_only_parameters_and_inputs() {
        let mut s = Store::<6>::new(&VARS);
        assert_eq!(s.reals::<2>(1), [0.5, 1.5]);
        assert_eq!(s.integer(4), Some(7));
        assert_eq!(s.boolean(5), Some(true));
        assert_eq!(s.real(3), None, "outputs are the model's to compute");
        assert_eq!(s.real(4), None, "wrong type");
        assert!(!s.set_real(3, 1.0));
        assert!(s.set_real(2, -2.0));
        assert_eq!(s.real(2), Some(-2.0));
    }

    #[test]
    fn save_and_restore_round_trip() {
        let mut s = Store::<6>::new(&VARS);
        s.set_real(1, 9.0);
        s.set_integer(4, -3);
        s.set_boolean(5, false);
        let mut out = Vec::new();
        s.save(&mut Writer(&mut out));
        let fresh = Store::<6>::new(&VARS);
        let mut r = Reader::new(&out);
        assert_eq!(fresh.restore(&mut r).unwrap(), s);
        r.finish().unwrap();
        assert!(fresh.restore(&mut Reader::new(&out[..5])).is_err());
    }

    #[test]
    fn restore_refuses_values_a_setter_would_refuse() {
        const BOUNDED: [Variable; 3] = [
            Variable::real("time", 0).independent(),
            Variable::real("u", 1).input(0.5).min(0.0).max(1.0),
            Variable::integer("n", 2).parameter(1.0).min(0.0).max(4.0),
        ];
        let s = Store::<3>::new(&BOUNDED);
        for (u, n) in [(f64::NAN, 1), (2.0, 1), (-0.5, 1), (0.5, 5), (0.5, -1)] {
            let mut out = Vec::new();
            let mut t = s.clone();
            t.reals[1] = u;
            t.integers[2] = n;
            t.save(&mut Writer(&mut out));
            assert!(
                s.restore(&mut Reader::new(&out)).is_err(),
                "u = {u}, n = {n}"
            );
        }
    }

    #[test]
    #[should_panic(expected = "vr 1 does not start 3 consecutive stored Reals")]
    fn a_block_read_past_its_end_is_a_programming_error() {
        Store::<6>::new(&VARS).reals::<3>(1);
    }

    #[test]
    fn a_run_is_written_whole_or_not_at_all() {
        let mut s = Store::<6>::new(&VARS);
        assert!(s.set_real_run(1, &[3.0, 4.0]));
        assert_eq!(s.reals::<2>(1), [3.0, 4.0]);
        assert!(s.set_real_run(2, &[5.0]));
        assert!(
            s.set_real_run(7, &[]),
            "an empty run writes nothing and succeeds"
        );
        // Into an output, past the table's end, from an output, from an unknown reference,
        // from a stored Real of the wrong type: refused, nothing written.
        assert!(!s.set_real_run(1, &[6.0, 7.0, 8.0]));
        assert!(!s.set_real_run(2, &[6.0, 7.0, 8.0, 9.0, 10.0]));
        assert!(!s.set_real_run(3, &[6.0]));
        assert!(!s.set_real_run(9, &[6.0]));
        assert!(!s.set_real_run(4, &[6.0]));
        assert_eq!(s.reals::<2>(1), [3.0, 5.0]);
    }

    #[test]
    fn a_run_over_a_gap_in_the_references_is_refused() {
        const GAP: [Variable; 3] = [
            Variable::real("time", 0).independent(),
            Variable::real("a", 1).input(0.0),
            Variable::real("b", 3).input(0.0),
        ];
        let mut s = Store::<3>::new(&GAP);
        // Entries 1 and 2 are stored Reals, but their references are 1 and 3, not 1 and 2.
        assert!(!s.set_real_run(1, &[1.0, 2.0]));
        assert_eq!((s.real(1), s.real(3)), (Some(0.0), Some(0.0)));
    }
}
