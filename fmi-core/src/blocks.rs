//! Building large variable tables in `const` context, and reading their vector outputs fast
//! ([`read_blocks`]).
//!
//! An FMU with vector-valued signals (`y[1]`…`y[12]`, `Omega[1]`…`Omega[8]`) would otherwise
//! spell out every element. These helpers make an indexed block from a template variable and
//! concatenate blocks into one table, all at compile time, so the table stays a `const` (what
//! [`crate::Interface::compiled`] takes) and a length mistake is a compile error.
//!
//! ```
//! use fmi_core::blocks::{block, concat};
//! use fmi_core::{indexed_names, Variable};
//! const Y: [Variable; 3] = block(
//!     Variable::real("", 0).output().unit("m").depends_on(&[]),
//!     100,
//!     indexed_names!("y"; 1 2 3),
//!     ["first", "second", "third"],
//! );
//! const TIME: [Variable; 1] = [Variable::real("time", 0).independent().unit("s")];
//! const TABLE: [Variable; 4] = concat(&[&TIME, &Y]);
//! assert_eq!(TABLE[2].name, "y[2]");
//! assert_eq!(TABLE[2].vr, 101);
//! fmi_core::table::validate(&TABLE).unwrap();
//! ```

use crate::table::Variable;

/// `["y[1]", …, "y[n]"]` from literal indices: `indexed_names!("y"; 1 2 3)`.
#[macro_export]
macro_rules! indexed_names {
    ($base:literal; $($i:literal)+) => {
        [$(concat!($base, "[", $i, "]")),+]
    };
}

/// N variables made from `template`, with consecutive value references from `first_vr` and the
/// given names and descriptions (everything else — type, causality, unit, bounds — comes from
/// the template).
pub const fn block<const N: usize>(
    template: Variable,
    first_vr: u32,
    names: [&'static str; N],
    descriptions: [&'static str; N],
) -> [Variable; N] {
    let mut out = [template; N];
    let mut i = 0;
    while i < N {
        out[i].name = names[i];
        out[i].vr = first_vr + i as u32;
        out[i].description = descriptions[i];
        out[i].block = Some(crate::table::BlockPos {
            index: i as u32,
            len: N as u32,
        });
        i += 1;
    }
    out
}

/// The same block with one unit per element (for vectors whose channels have different units,
/// such as a state `[x, y, z, φ, θ, ψ, …]` in m and rad).
pub const fn with_units<const N: usize>(
    mut vars: [Variable; N],
    units: [&'static str; N],
) -> [Variable; N] {
    let mut i = 0;
    while i < N {
        vars[i].unit = Some(units[i]);
        i += 1;
    }
    vars
}

/// Total number of variables in `blocks` (to size the table).
pub const fn total_len(blocks: &[&[Variable]]) -> usize {
    let mut n = 0;
    let mut b = 0;
    while b < blocks.len() {
        n += blocks[b].len();
        b += 1;
    }
    n
}

/// Concatenate blocks into one table of exactly N variables (a compile-time error otherwise).
pub const fn concat<const N: usize>(blocks: &[&[Variable]]) -> [Variable; N] {
    assert!(
        total_len(blocks) == N,
        "the table length N differs from the blocks' total length"
    );
    assert!(N > 0, "an empty table");
    let mut first = 0;
    while blocks[first].is_empty() {
        first += 1;
    }
    let mut out = [blocks[first][0]; N];
    let mut at = 0;
    let mut b = 0;
    while b < blocks.len() {
        let mut i = 0;
        while i < blocks[b].len() {
            out[at] = blocks[b][i];
            at += 1;
            i += 1;
        }
        b += 1;
    }
    out
}

/// `[first, first + 1, …, first + N − 1]`: the value references of a block, for dependency
/// lists.
pub const fn vr_range<const N: usize>(first: u32) -> [u32; N] {
    let mut out = [0; N];
    let mut i = 0;
    while i < N {
        out[i] = first + i as u32;
        i += 1;
    }
    out
}

/// Position of `vr` in a table, at compile time (panics in const evaluation if absent).
pub const fn index_of(vars: &[Variable], vr: u32) -> usize {
    let mut i = 0;
    while i < vars.len() {
        if vars[i].vr == vr {
            return i;
        }
        i += 1;
    }
    panic!("value reference not in the table")
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: Variable = Variable::real("", 0).parameter(1.0).unit("m");
    const A: [Variable; 2] = with_units(
        block(T, 10, crate::indexed_names!("a"; 1 2), ["a1", "a2"]),
        ["m", "rad"],
    );
    const B: [Variable; 1] = [Variable::real("b", 20).parameter(0.0)];
    const TABLE: [Variable; 3] = concat(&[&A, &B]);

    #[test]
    fn blocks_get_consecutive_vrs_names_and_units() {
        assert_eq!(
            TABLE.map(|v| (v.name, v.vr, v.unit)),
            [
                ("a[1]", 10, Some("m")),
                ("a[2]", 11, Some("rad")),
                ("b", 20, None)
            ]
        );
        assert_eq!(TABLE[1].description, "a2");
        crate::table::validate(&TABLE).unwrap();
        assert_eq!(index_of(&TABLE, 20), 2);
        assert_eq!(vr_range::<3>(7), [7, 8, 9]);
    }
}

/// The fast path of [`crate::CoSimModel::get_reals`] for a table whose value references are
/// `group_size · group + index` and whose outputs are vectors: `block(group)` gives the slice of
/// one group, indexed by `vr % group_size`. A master reads whole vectors in order, so the block
/// is looked up once per run of references into one group, not once per value. `false` as soon
/// as a reference is not in a block (a parameter, the time, an unknown one): the layer then
/// reads value by value, and whatever was written to `out` is overwritten.
#[inline]
pub fn read_blocks<'a>(
    vrs: &[u32],
    out: &mut [f64],
    group_size: u32,
    block: impl Fn(u32) -> Option<&'a [f64]>,
) -> bool {
    let mut current: (u32, &[f64]) = (u32::MAX, &[]);
    for (o, &vr) in out.iter_mut().zip(vrs) {
        let group = vr - vr % group_size;
        if group != current.0 {
            match block(group) {
                Some(b) => current = (group, b),
                None => return false,
            }
        }
        match current.1.get((vr % group_size) as usize) {
            Some(&x) => *o = x,
            None => return false,
        }
    }
    true
}

/// The fast path of [`crate::CoSimModel::get_real_run`] for the tables [`read_blocks`] serves:
/// the run from `first_vr` copied from its group's block in one go; `false` when the run is not
/// inside one block.
#[inline]
pub fn read_run<'a>(
    first_vr: u32,
    out: &mut [f64],
    group_size: u32,
    block: impl Fn(u32) -> Option<&'a [f64]>,
) -> bool {
    let offset = (first_vr % group_size) as usize;
    match block(first_vr - first_vr % group_size).and_then(|b| b.get(offset..offset + out.len())) {
        Some(values) => {
            out.copy_from_slice(values);
            true
        }
        None => false,
    }
}

#[cfg(test)]
mod read_blocks_tests {
    use super::{read_blocks, read_run};

    const A: [f64; 3] = [1.0, 2.0, 3.0];
    const B: [f64; 1] = [9.0];

    fn block(group: u32) -> Option<&'static [f64]> {
        match group {
            100 => Some(&A),
            200 => Some(&B),
            _ => None,
        }
    }

    #[test]
    fn reads_runs_and_jumps_between_groups() {
        let mut out = [0.0; 5];
        assert!(read_blocks(
            &[102, 100, 200, 101, 102],
            &mut out,
            100,
            block
        ));
        assert_eq!(out, [3.0, 1.0, 9.0, 2.0, 3.0]);
    }

    #[test]
    fn refuses_a_reference_outside_every_block() {
        let mut out = [0.0; 2];
        // Past the end of a block, and a group with no block.
        assert!(!read_blocks(&[100, 103], &mut out, 100, block));
        assert!(!read_blocks(&[100, 300], &mut out, 100, block));
        assert!(!read_blocks(&[201], &mut out, 100, block));
        assert!(read_blocks(&[], &mut out, 100, block));
    }

    #[test]
    fn a_run_is_read_whole_from_one_block_or_not_at_all() {
        let mut out = [0.0; 2];
        assert!(read_run(101, &mut out, 100, block));
        assert_eq!(out, [2.0, 3.0]);
        let mut one = [0.0; 1];
        assert!(read_run(200, &mut one, 100, block));
        assert_eq!(one, [9.0]);
        // Past the block's end, and a group with no block: nothing written.
        let mut out = [-1.0; 2];
        assert!(!read_run(102, &mut out, 100, block));
        assert!(!read_run(300, &mut out, 100, block));
        assert_eq!(out, [-1.0; 2]);
    }
}
