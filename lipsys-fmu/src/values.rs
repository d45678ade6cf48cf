//! The parameters and inputs of a table built at run time, as the master set them: what
//! `fmi_core::store::Store` is for a compiled table (whose size is a constant), sized from
//! the interface instead. Reals and Integers by table position, starting at the table's start
//! values; no allocation to read or write.

use fmi_core::state::{Reader, Writer};
use fmi_core::store::is_stored;
use fmi_core::table::{Start, VarType};
use fmi_core::{Interface, ModelError};

#[derive(Clone, Debug)]
pub struct Values {
    interface: &'static Interface,
    reals: Box<[f64]>,
    integers: Box<[i32]>,
}

impl Values {
    pub fn new(interface: &'static Interface) -> Self {
        let vars = interface.variables();
        let mut reals = vec![0.0; vars.len()].into_boxed_slice();
        let mut integers = vec![0; vars.len()].into_boxed_slice();
        for (i, v) in vars.iter().enumerate() {
            match v.start {
                Some(Start::Real(x)) => reals[i] = x,
                Some(Start::Integer(x)) => integers[i] = x,
                _ => {}
            }
        }
        Values {
            interface,
            reals,
            integers,
        }
    }

    /// Table position of a stored variable of type `ty`.
    #[inline]
    fn slot(&self, vr: u32, ty: VarType) -> Option<usize> {
        let i = self.interface.index().get(vr)?;
        let v = &self.interface.variables()[i];
        (v.ty == ty && is_stored(v)).then_some(i)
    }

    /// The stored Real `vr`, if it is one.
    #[inline]
    pub fn real(&self, vr: u32) -> Option<f64> {
        self.slot(vr, VarType::Real).map(|i| self.reals[i])
    }

    /// The stored Reals from `first_vr` on, `len` of them, as one slice (a group of the table:
    /// consecutive positions). Empty when `len` is 0.
    #[inline]
    pub fn reals(&self, first_vr: u32, len: usize) -> &[f64] {
        match self.interface.index().get(first_vr) {
            Some(i) if len > 0 => &self.reals[i..i + len],
            _ => &[],
        }
    }

    pub fn put_real(&mut self, vr: u32, x: f64) -> Result<(), ModelError> {
        let i = self
            .slot(vr, VarType::Real)
            .ok_or_else(|| ModelError::unknown_vr(vr))?;
        self.reals[i] = x;
        Ok(())
    }

    pub fn integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.slot(vr, VarType::Integer)
            .map(|i| self.integers[i])
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    pub fn put_integer(&mut self, vr: u32, x: i32) -> Result<(), ModelError> {
        let i = self
            .slot(vr, VarType::Integer)
            .ok_or_else(|| ModelError::unknown_vr(vr))?;
        self.integers[i] = x;
        Ok(())
    }

    pub fn save(&self, w: &mut Writer) {
        w.f64s(&self.reals);
        for x in self.integers.iter() {
            w.i32(*x);
        }
    }

    /// The values of a [`save`](Self::save) of the same interface; `self` unchanged. Every
    /// stored value must be one a setter accepts (finite, inside its `[min, max]`): a re-signed
    /// FMUstate can carry anything (docs/reliability.md, F7).
    pub fn restore(&self, r: &mut Reader) -> Result<Values, String> {
        let mut out = self.clone();
        for x in out.reals.iter_mut() {
            *x = r.f64()?;
        }
        for x in out.integers.iter_mut() {
            *x = r.i32()?;
        }
        for (i, v) in self.interface.variables().iter().enumerate() {
            if !is_stored(v) {
                continue;
            }
            let x = match v.ty {
                VarType::Real => out.reals[i],
                VarType::Integer => f64::from(out.integers[i]),
                _ => continue,
            };
            let below = v.min.is_some_and(|lo| x < lo);
            let above = v.max.is_some_and(|hi| x > hi);
            if !x.is_finite() || below || above {
                return Err(format!(
                    "stored `{}` = {x} is not a value it accepts",
                    v.name
                ));
            }
        }
        Ok(out)
    }
}
