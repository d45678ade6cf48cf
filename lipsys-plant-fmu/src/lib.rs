//! The generic plant FMU of a system file: [`lipsys_fmu::PlantModel`] through both standards.

use lipsys_fmu::PlantModel;

fmi2::export_fmi2!(PlantModel, interface_at_instantiation);
// The same binary is the FMI 3.0 FMU: all its symbols are fmi3*, none clashes (docs/fmi.md).
fmi3::export_fmi3!(PlantModel, interface_at_instantiation);
