//! The FMI 3.0 view of a variable table: every indexed block of the table
//! ([`fmi_core::blocks::block`], marked in [`Variable::block`]) is one array variable, every other
//! variable a scalar. The table stays the only description: the FMI 2.0 layer reads its
//! elements (`y[1]`…`y[12]`), this module groups them (`y`, `<Dimension start="12"/>`).
//!
//! An array's value reference is its first element's, so an FMI 3.0 reference is a table
//! reference and the shared core's index finds it in O(1); the other elements' references are
//! not FMI 3.0 references (refused by name).

use fmi_core::instance::Fail;
use fmi_core::table::{self, TableError, VarType, Variable};

/// One FMI 3.0 variable: `len` consecutive table entries from `first`.
#[derive(Clone, Debug, PartialEq)]
pub struct Var3 {
    /// The FMI 3.0 name: the block's base name (`y` for `y[1]`…), or the scalar's name.
    pub name: String,
    pub vr: u32,
    /// Table position of the first element.
    pub first: usize,
    pub len: usize,
    /// `true` for a block (declared with `<Dimension>`), even of one element.
    pub array: bool,
}

/// The FMI 3.0 variables of a table.
#[derive(Debug)]
pub struct Layout {
    pub table: &'static [Variable],
    pub vars: Vec<Var3>,
    /// `owner[i]` = the FMI 3.0 variable that table entry `i` belongs to.
    owner: Vec<u32>,
    index: &'static table::VrIndex,
    /// The position in `vars` of the FMI 3.0 variable with a given reference, when the
    /// references are dense enough for an array (as the core's index): every getter and
    /// setter call starts with this lookup.
    by_vr: Option<table::DensePositions>,
}

/// The FMI 3.0 type name of a table type.
pub const fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
    }
}

/// `base` of `base[k]`, if the name has that form with `k` = `index` + 1.
fn base_name(name: &str, index: u32) -> Option<&str> {
    let suffix = format!("[{}]", index + 1);
    name.strip_suffix(suffix.as_str()).filter(|b| !b.is_empty())
}

impl Layout {
    /// Group a validated table (see [`fmi_core::table::validate`]); a block whose elements are
    /// not `base[1]`…`base[n]` with consecutive value references and the same type,
    /// causality, variability and initial is an error naming it.
    pub fn new(vars: &'static [Variable]) -> Result<Layout, TableError> {
        table::validate(vars)?;
        let mut problems = Vec::new();
        let mut out = Vec::new();
        let mut owner = vec![0u32; vars.len()];
        let mut i = 0;
        while i < vars.len() {
            let v = &vars[i];
            let (name, len, array) = match v.block {
                None => (v.name.to_owned(), 1, false),
                Some(b) if b.index == 0 => match base_name(v.name, 0) {
                    Some(base) => (base.to_owned(), b.len as usize, true),
                    None => {
                        problems.push(format!(
                            "\"{}\" starts a block but is not named base[1]",
                            v.name
                        ));
                        (v.name.to_owned(), 1, false)
                    }
                },
                Some(b) => {
                    problems.push(format!(
                        "\"{}\" is element {} of a block whose first element is missing",
                        v.name,
                        b.index + 1
                    ));
                    (v.name.to_owned(), 1, false)
                }
            };
            let end = (i + len).min(vars.len());
            for (k, e) in vars[i..end].iter().enumerate() {
                let fits = e
                    .block
                    .is_some_and(|b| b.index as usize == k && b.len as usize == len)
                    && base_name(e.name, k as u32) == Some(name.as_str())
                    && e.vr == v.vr + k as u32
                    && e.ty == v.ty
                    && e.causality == v.causality
                    && e.variability == v.variability
                    && e.effective_initial() == v.effective_initial();
                if array && !fits {
                    problems.push(format!(
                        "\"{}\" does not continue the block \"{name}\" (element {} of {len}: \
                         name {name}[{}], value reference {}, same type, causality, variability \
                         and initial)",
                        e.name,
                        k + 1,
                        k + 1,
                        v.vr + k as u32
                    ));
                }
                owner[i + k] = out.len() as u32;
            }
            if end - i < len {
                problems.push(format!(
                    "the block \"{name}\" has fewer than {len} elements"
                ));
            }
            out.push(Var3 {
                name,
                vr: v.vr,
                first: i,
                len: end - i,
                array,
            });
            i = end;
        }
        let mut names: Vec<&str> = out.iter().map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        for w in names.windows(2) {
            if w[0] == w[1] {
                problems.push(format!("two FMI 3.0 variables are named \"{}\"", w[0]));
            }
        }
        if !problems.is_empty() {
            return Err(TableError { problems });
        }
        let by_vr = table::DensePositions::new(out.iter().map(|v| v.vr));
        Ok(Layout {
            table: vars,
            vars: out,
            owner,
            index: table::index_of(vars),
            by_vr,
        })
    }

    /// The table's elements of an FMI 3.0 variable.
    pub fn elements(&self, v: &Var3) -> &'static [Variable] {
        &self.table[v.first..v.first + v.len]
    }

    /// The FMI 3.0 variable with value reference `vr`, or why there is none.
    #[inline]
    pub fn get(&self, vr: u32) -> Result<&Var3, String> {
        if let Some(k) = self.by_vr.as_ref().and_then(|d| d.get(vr)) {
            return Ok(&self.vars[k]);
        }
        self.get_by_index(vr)
    }

    /// [`Layout::get`] through the core's index: a sparse table, and every error.
    #[cold]
    fn get_by_index(&self, vr: u32) -> Result<&Var3, String> {
        match self.index.get(vr) {
            Some(i) => {
                let v = &self.vars[self.owner[i] as usize];
                if v.first == i {
                    Ok(v)
                } else {
                    Err(unknown_element(v, vr))
                }
            }
            None => Err(format!("unknown value reference {vr}")),
        }
    }

    /// The FMI 3.0 variable that table entry `i` belongs to.
    pub fn owner_of(&self, i: usize) -> &Var3 {
        &self.vars[self.owner[i] as usize]
    }

    /// Append the table value references of `vrs` (each expanded to its elements) to `out`,
    /// after checking each is an FMI 3.0 variable of type `ty`; then check that they hold
    /// `n_values` values in total. On error `out` may hold a part (the caller clears it).
    pub fn expand(
        &self,
        vrs: &[u32],
        ty: VarType,
        n_values: usize,
        out: &mut Vec<u32>,
    ) -> Result<(), String> {
        for &vr in vrs {
            let v = self.get_typed(vr, ty)?;
            out.extend((0..v.len as u32).map(|k| v.vr + k));
        }
        if out.len() != n_values {
            return Err(count_mismatch(vrs.len(), out.len(), n_values));
        }
        Ok(())
    }

    /// The FMI 3.0 variable with value reference `vr`, if it is one of type `ty`.
    #[inline]
    pub fn get_typed(&self, vr: u32, ty: VarType) -> Result<&Var3, String> {
        let v = self.get(vr)?;
        let is = self.table[v.first].ty;
        if is != ty {
            return Err(mistyped(v, is, ty));
        }
        Ok(v)
    }

    /// Visit the FMI 3.0 variables of `vrs`, each of type `ty`, with the range of the call's
    /// `values` it owns (arrays back to back, in the order of `vrs`): the whole-array path of
    /// the Float64 functions, which reach the model a variable at a time instead of an
    /// element at a time. Every reference is checked, and the sizes must add up to
    /// `n_values`, before the first visit: a refused call reads and writes nothing.
    pub fn for_each_array(
        &self,
        vrs: &[u32],
        ty: VarType,
        n_values: usize,
        mut visit: impl FnMut(u32, core::ops::Range<usize>) -> Result<(), Fail>,
    ) -> Result<(), Fail> {
        // The sizes of the first references, kept from the check for the visits (a master
        // passes a handful; past them the visits look the reference up again).
        const KEPT: usize = 16;
        let mut sizes = [0usize; KEPT];
        let mut total = 0usize;
        for (k, &vr) in vrs.iter().enumerate() {
            let len = self.get_typed(vr, ty).map_err(Fail::Arg)?.len;
            if let Some(size) = sizes.get_mut(k) {
                *size = len;
            }
            total = total.saturating_add(len);
        }
        if total != n_values {
            return Err(Fail::Arg(count_mismatch(vrs.len(), total, n_values)));
        }
        let mut at = 0;
        for (k, &vr) in vrs.iter().enumerate() {
            let len = match sizes.get(k) {
                Some(&len) => len,
                None => self.get_typed(vr, ty).map_err(Fail::Arg)?.len,
            };
            visit(vr, at..at + len)?;
            at += len;
        }
        Ok(())
    }
}

#[cold]
fn unknown_element(v: &Var3, vr: u32) -> String {
    format!(
        "unknown value reference {vr} (element {} of the array \"{}\", whose value reference is {})",
        vr - v.vr + 1,
        v.name,
        v.vr
    )
}

#[cold]
fn mistyped(v: &Var3, is: VarType, wanted: VarType) -> String {
    format!(
        "value reference {} is \"{}\" of type {}, not {}",
        v.vr,
        v.name,
        type_name(is),
        type_name(wanted)
    )
}

#[cold]
fn count_mismatch(nvr: usize, total: usize, n_values: usize) -> String {
    format!(
        "nValues = {n_values}, but the {nvr} value references hold {total} values (the sum of their array sizes)"
    )
}

/// The [`Layout`] of a table, built on first use (at instantiation or XML generation) and
/// kept for the process's life, like [`fmi_core::table::index_of`].
pub fn layout_of(vars: &'static [Variable]) -> Result<&'static Layout, TableError> {
    use std::sync::Mutex;
    static LAYOUTS: Mutex<Vec<&'static Layout>> = Mutex::new(Vec::new());
    let mut known = LAYOUTS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(found) = known.iter().find(|l| core::ptr::eq(l.table, vars)) {
        return Ok(found);
    }
    let l: &'static Layout = Box::leak(Box::new(Layout::new(vars)?));
    known.push(l);
    Ok(l)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::blocks::{block, concat};
    use fmi_core::indexed_names;

    const T: [Variable; 1] = [Variable::real("time", 0).independent()];
    const Y: [Variable; 3] = block(
        Variable::real("", 0).output().depends_on(&[]),
        100,
        indexed_names!("y"; 1 2 3),
        ["a", "b", "c"],
    );
    const K: [Variable; 1] = [Variable::integer("k", 200).parameter(1.0)];
    static TABLE: [Variable; 5] = concat(&[&T, &Y, &K]);

    #[test]
    fn blocks_become_arrays_and_other_variables_scalars() {
        let l = Layout::new(&TABLE).unwrap();
        let v: Vec<(&str, u32, usize, bool)> = l
            .vars
            .iter()
            .map(|v| (v.name.as_str(), v.vr, v.len, v.array))
            .collect();
        assert_eq!(
            v,
            [
                ("time", 0, 1, false),
                ("y", 100, 3, true),
                ("k", 200, 1, false)
            ]
        );
    }

    #[test]
    fn expand_checks_references_types_and_the_value_count() {
        let l = Layout::new(&TABLE).unwrap();
        let mut out = Vec::new();
        l.expand(&[100, 0], VarType::Real, 4, &mut out).unwrap();
        assert_eq!(out, [100, 101, 102, 0]);
        let err = |vrs: &[u32], ty, n| {
            let mut out = Vec::new();
            l.expand(vrs, ty, n, &mut out).unwrap_err()
        };
        assert!(err(&[100], VarType::Real, 1).contains("nValues = 1"));
        assert!(err(&[100], VarType::Real, 4).contains("hold 3 values"));
        assert!(err(&[101], VarType::Real, 1).contains("element 2 of the array \"y\""));
        assert!(err(&[200], VarType::Real, 1).contains("\"k\" of type Int32, not Float64"));
        assert!(err(&[7], VarType::Real, 1).contains("unknown value reference 7"));
    }

    #[test]
    fn each_array_is_visited_with_its_range_after_the_whole_call_is_checked() {
        let l = Layout::new(&TABLE).unwrap();
        let visits = |vrs: &[u32], n| {
            let mut seen = Vec::new();
            let r = l.for_each_array(vrs, VarType::Real, n, |vr, range| {
                seen.push((vr, range));
                Ok(())
            });
            let why = |e| match e {
                Fail::Arg(m) => m,
                other => format!("not an argument error: {other:?}"),
            };
            (r.map_err(why), seen)
        };
        assert_eq!(
            visits(&[100, 0, 100], 7),
            (Ok(()), vec![(100, 0..3), (0, 3..4), (100, 4..7)])
        );
        assert_eq!(visits(&[], 0), (Ok(()), vec![]));
        // A wrong count, an element's reference, another type, an unknown reference, each
        // after a valid one: refused before the first visit.
        for (vrs, n, why) in [
            (
                &[100u32, 0][..],
                5,
                "nValues = 5, but the 2 value references hold 4 values",
            ),
            (&[100, 0], 3, "nValues = 3"),
            (&[0, 101], 2, "element 2 of the array \"y\""),
            (&[0, 200], 2, "\"k\" of type Int32, not Float64"),
            (&[0, 7], 2, "unknown value reference 7"),
        ] {
            let (r, seen) = visits(vrs, n);
            assert!(r.as_ref().is_err_and(|e| e.contains(why)), "{vrs:?}: {r:?}");
            assert!(seen.is_empty(), "{vrs:?}: visited {seen:?}");
        }
        // More references than the sizes kept from the check: the later ones looked up again.
        let many = vec![0u32; 40];
        let (r, seen) = visits(&many, 40);
        assert_eq!(r, Ok(()));
        assert_eq!(seen.len(), 40);
        assert!(
            seen.iter()
                .enumerate()
                .all(|(k, (vr, range))| *vr == 0 && *range == (k..k + 1))
        );
    }

    #[test]
    fn a_broken_block_is_refused_by_name() {
        static BAD: [Variable; 3] = {
            let mut y = Y;
            y[2].vr = 105;
            concat(&[&y])
        };
        let e = Layout::new(&BAD).unwrap_err().to_string();
        assert!(
            e.contains("\"y[3]\" does not continue the block \"y\""),
            "{e}"
        );
    }
}
