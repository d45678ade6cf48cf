//! The generic FTC controller FMU of a system file: [`lipsys_fmu::FtcModel`] through both standards.

use lipsys_fmu::FtcModel;

fmi2::export_fmi2!(FtcModel, interface_at_instantiation);
// The same binary is the FMI 3.0 FMU: all its symbols are fmi3*, none clashes (docs/fmi.md).
fmi3::export_fmi3!(FtcModel, interface_at_instantiation);
