//! The status every function returns, in neither standard's C type: `fmi2Status` and
//! `fmi3Status` share these five values (0..=4), and each export layer converts at its
//! boundary. The core never returns FMI 2.0's `fmi2Pending` (steps are synchronous).

/// The outcome of a call, as both standards number it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(u8)]
pub enum Status {
    OK = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}
