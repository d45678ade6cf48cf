//! GUID = SHA-256 of the interface, formatted as `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
//!
//! The hash covers everything a binary and its modelDescription.xml must agree on: the model
//! identifier, the interface revision, the capability flags and state format version, the log
//! categories and, for every variable, vr, name, type, causality, variability, effective
//! initial, start, unit, min, max, nominal and both dependency lists. Descriptions, the model
//! name and the default experiment are not part of the interface and do not change the GUID.
//! Both standards' XML generators and instantiation compute it from the same table
//! ([`crate::Interface`]), so the binary needs no file to know its GUID, and the FMI 2.0 `guid`
//! and the FMI 3.0 `instantiationToken` of one model are the same string.

use crate::logging::{CATEGORIES, LOG_ALL};
use crate::model::ModelInfo;
use crate::table::{Start, Variable};
use sha2::{Digest, Sha256};

/// The capability flags as FMI 2.0's `<CoSimulation>` writes them (`fmi2::xml`); hashed into
/// the GUID of both standards (FMI 3.0's XML states the same capabilities in its own names).
pub const CAPABILITIES: [(&str, &str); 10] = [
    ("needsExecutionTool", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("canInterpolateInputs", "false"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "false"),
];

struct H(Sha256);

impl H {
    fn bytes(&mut self, b: &[u8]) {
        self.0.update((b.len() as u64).to_le_bytes());
        self.0.update(b);
    }
    fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    fn opt_f64(&mut self, x: Option<f64>) {
        match x {
            None => self.str("-"),
            Some(v) => self.bytes(&v.to_le_bytes()),
        }
    }
}

/// The 32-byte interface hash of a model.
pub fn interface_hash(info: &ModelInfo, vars: &[Variable]) -> [u8; 32] {
    let mut h = H(Sha256::new());
    // The hash's domain tag: it names the layer the GUIDs were first made by and is kept, so
    // that every GUID stays what it was.
    h.str("fmi2 interface v1");
    h.str(info.model_identifier);
    h.bytes(&info.interface_revision.to_le_bytes());
    h.bytes(&crate::state::FORMAT_VERSION.to_le_bytes());
    for (k, v) in CAPABILITIES {
        h.str(k);
        h.str(v);
    }
    for (c, _) in CATEGORIES.iter().chain(core::iter::once(&LOG_ALL)) {
        h.bytes(c.to_bytes());
    }
    h.bytes(&(vars.len() as u64).to_le_bytes());
    for v in vars {
        h.bytes(&v.vr.to_le_bytes());
        h.str(v.name);
        h.str(v.ty.xml_name());
        h.str(v.causality.xml_name());
        h.str(v.variability.xml_name());
        h.str(v.effective_initial().map_or("-", |i| i.xml_name()));
        match v.start {
            None => h.str("-"),
            Some(Start::Real(x)) => h.bytes(&x.to_le_bytes()),
            Some(Start::Integer(i)) => h.bytes(&i.to_le_bytes()),
            Some(Start::Boolean(b)) => h.bytes(&[b as u8]),
            Some(Start::String(s)) => h.str(s),
        }
        h.str(v.unit.unwrap_or("-"));
        h.opt_f64(v.min);
        h.opt_f64(v.max);
        h.opt_f64(v.nominal);
        for deps in [v.depends_on, v.initial_depends_on] {
            match deps {
                None => h.str("all"),
                Some(d) => {
                    h.bytes(&(d.len() as u64).to_le_bytes());
                    for x in d {
                        h.bytes(&x.to_le_bytes());
                    }
                }
            }
        }
    }
    h.0.finalize().into()
}

/// The first 16 bytes of the hash: what the FMUstate header stores.
pub fn guid_bytes(info: &ModelInfo, vars: &[Variable]) -> [u8; 16] {
    let h = interface_hash(info, vars);
    let mut g = [0u8; 16];
    g.copy_from_slice(&h[..16]);
    g
}

/// `{8-4-4-4-12}` lower-case hex of 16 bytes.
pub fn format_guid(g: &[u8; 16]) -> String {
    let hex: String = g.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The GUID string of a model.
pub fn guid(info: &ModelInfo, vars: &[Variable]) -> String {
    format_guid(&guid_bytes(info, vars))
}

#[cfg(test)]
mod tests {
    use super::*;

    const INFO: ModelInfo = ModelInfo::new("m", "M");

    #[test]
    fn guid_changes_with_the_interface_but_not_descriptions() {
        let a = [Variable::real("x", 0).output().unit("m")];
        let b = [Variable::real("x", 0).output().unit("m").describe("doc")];
        let c = [Variable::real("x", 0).output().unit("s")];
        let d = [Variable::real("y", 0).output().unit("m")];
        let e = [Variable::real("x", 1).output().unit("m")];
        assert_eq!(guid(&INFO, &a), guid(&INFO, &b));
        for other in [&c, &d, &e] {
            assert_ne!(guid(&INFO, &a), guid(&INFO, other));
        }
        assert_ne!(
            guid(&INFO, &a),
            guid(&INFO.interface_revision(1), &a),
            "interface_revision must change the GUID"
        );
        let g = guid(&INFO, &a);
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert_eq!(g.matches('-').count(), 4);
    }
}
