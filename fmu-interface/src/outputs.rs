//! What both FMUs do with their outputs, written once over [`Parts`]: the output structs of
//! `octorotor` and `ftc` are lists of vectors (`parts`), each a value-reference group of
//! `100 · group` whose elements are consecutive, recorded in part order.

use ftc::ControllerOutputs;
use octorotor::PlantOutputs;

use crate::{Block, LengthError, block_len};

/// An FMU's outputs as parts, in the order of its `OUTPUTS` blocks.
pub(crate) trait Parts: Default {
    fn part(&self, i: usize) -> Option<&[f64]>;
    fn for_each_part(&self, f: impl FnMut(&[f64]));
    fn for_each_part_mut(&mut self, f: impl FnMut(&mut [f64]));
}

impl Parts for PlantOutputs {
    #[inline]
    fn part(&self, i: usize) -> Option<&[f64]> {
        PlantOutputs::part(self, i)
    }
    fn for_each_part(&self, f: impl FnMut(&[f64])) {
        self.parts().into_iter().for_each(f)
    }
    fn for_each_part_mut(&mut self, f: impl FnMut(&mut [f64])) {
        self.parts_mut().into_iter().for_each(f)
    }
}

impl Parts for ControllerOutputs {
    #[inline]
    fn part(&self, i: usize) -> Option<&[f64]> {
        ControllerOutputs::part(self, i)
    }
    fn for_each_part(&self, f: impl FnMut(&[f64])) {
        self.parts().into_iter().for_each(f)
    }
    fn for_each_part_mut(&mut self, f: impl FnMut(&mut [f64])) {
        self.parts_mut().into_iter().for_each(f)
    }
}

/// The part whose value-reference group is `group`, the parts' groups being `first`,
/// `first + 100`, …: a slice indexed by `vr % 100` (the FMUs' fast path of whole-vector reads).
#[inline]
pub(crate) fn block<O: Parts>(o: &O, first: u32, group: u32) -> Option<&[f64]> {
    if !group.is_multiple_of(100) {
        return None;
    }
    o.part((group.checked_sub(first)? / 100) as usize)
}

/// The output with value reference `vr`, if it is one.
#[inline]
pub(crate) fn value<O: Parts>(o: &O, first: u32, vr: u32) -> Option<f64> {
    block(o, first, vr - vr % 100)?
        .get((vr % 100) as usize)
        .copied()
}

/// Every output, part after part.
pub(crate) fn values<O: Parts>(o: &O, out: &mut Vec<f64>) {
    o.for_each_part(|part| out.extend_from_slice(part));
}

/// The inverse of [`values`]: `v` must hold exactly the blocks' values.
pub(crate) fn from_values<O: Parts>(
    v: &[f64],
    blocks: &[Block],
    what: &'static str,
) -> Result<O, LengthError> {
    let expected = block_len(blocks);
    if v.len() != expected {
        return Err(LengthError {
            what,
            expected,
            got: v.len(),
        });
    }
    let mut o = O::default();
    let mut at = 0;
    o.for_each_part_mut(|part| {
        part.copy_from_slice(&v[at..at + part.len()]);
        at += part.len();
    });
    Ok(o)
}

/// The output functions of one FMU's interface module over its outputs type `$ty`, whose
/// first part has the value-reference group `$first`: `output_block`, `output`,
/// `output_values` and `outputs_from_values`, the same four for both FMUs.
macro_rules! output_functions {
    ($ty:ty, $first:expr, $what:literal) => {
        /// The outputs of one value-reference group (`100 · group`), as a slice indexed by
        /// `vr % 100`: the FMU's fast path of whole-vector reads.
        #[inline]
        pub fn output_block(o: &$ty, group: u32) -> Option<&[f64]> {
            $crate::outputs::block(o, $first, group)
        }

        /// The output with value reference `vr`, if it is one.
        #[inline]
        pub fn output(o: &$ty, vr: u32) -> Option<f64> {
            $crate::outputs::value(o, $first, vr)
        }

        /// The outputs in [`OUTPUTS`] order.
        pub fn output_values(o: &$ty, out: &mut Vec<f64>) {
            $crate::outputs::values(o, out)
        }

        /// The inverse of [`output_values`].
        pub fn outputs_from_values(v: &[f64]) -> Result<$ty, $crate::LengthError> {
            $crate::outputs::from_values(v, &OUTPUTS, $what)
        }
    };
}
pub(crate) use output_functions;
