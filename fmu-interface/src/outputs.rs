//! The output functions both FMUs' interface modules have, written once: the output structs of
//! `octorotor` and `ftc` are lists of vectors (`parts()`), each a value-reference group of
//! `100 · group` whose elements are consecutive, recorded in part order.
//!
//! A macro rather than functions generic over the outputs type: measured, a generic version
//! (a trait over `parts`) cost 122 instructions a closed-loop step more (callgrind, FMI 2.0:
//! 17 616 against 17 494), the master flattening and rebuilding every output each step.

/// `output_block`, `output`, `output_values` and `outputs_from_values` of the outputs type
/// `$ty`, whose first part has the value-reference group `$first`, in the order of the
/// module's `OUTPUTS` (`$what` names them in a length error).
macro_rules! output_functions {
    ($ty:ty, $first:expr, $what:literal) => {
        /// The outputs of one value-reference group (`100 · group`), as a slice indexed by
        /// `vr % 100`: the FMU's fast path of whole-vector reads.
        #[inline]
        pub fn output_block(o: &$ty, group: u32) -> Option<&[f64]> {
            let part = group.checked_sub($first)? / 100;
            if !group.is_multiple_of(100) {
                return None;
            }
            o.part(part as usize)
        }

        /// The output with value reference `vr`, if it is one.
        #[inline]
        pub fn output(o: &$ty, vr: u32) -> Option<f64> {
            output_block(o, vr - vr % 100)?
                .get((vr % 100) as usize)
                .copied()
        }

        /// The outputs in [`OUTPUTS`] order.
        pub fn output_values(o: &$ty, out: &mut Vec<f64>) {
            for part in o.parts() {
                out.extend_from_slice(part);
            }
        }

        /// The inverse of [`output_values`].
        pub fn outputs_from_values(v: &[f64]) -> Result<$ty, $crate::LengthError> {
            let expected = $crate::block_len(&OUTPUTS);
            if v.len() != expected {
                return Err($crate::LengthError {
                    what: $what,
                    expected,
                    got: v.len(),
                });
            }
            let mut o = <$ty>::default();
            let mut at = 0;
            for part in o.parts_mut() {
                part.copy_from_slice(&v[at..at + part.len()]);
                at += part.len();
            }
            Ok(o)
        }
    };
}
pub(crate) use output_functions;
