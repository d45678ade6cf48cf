//! A generic FMU whose variable table is built at run time from a file in its `resources/`
//! (what the generated FMUs of any user system need): the channel count is read at
//! instantiation, the table and its GUID follow from it, and a tool writes the matching
//! modelDescription.xml from the same file with the same builder, no compiler involved. The
//! FMI 2.0 functions are called in-process, as the export macro's wrappers call them.

use fmi_core::{
    CoSimModel, InstantiationInfo, Interface, Log, ModelError, ModelInfo, StepOutcome, Variable,
    intern_str, intern_vrs,
};
use fmi2::types::*;
use std::ffi::CString;
use std::path::Path;

/// `y[i] = k · u[i]` for `n` channels, `n` from `resources/channels.txt`.
struct Gains {
    n: u32,
    k: f64,
    u: Vec<f64>,
    y: Vec<f64>,
}

const INFO: ModelInfo = ModelInfo::new("gains", "Gains");

/// The table of `n` channels: what the binary builds at instantiation and a tool writes the
/// XML from.
fn table(n: u32) -> Vec<Variable> {
    let mut vars = vec![
        Variable::real("time", 0).independent(),
        Variable::real("k", 1).parameter(2.0),
    ];
    for i in 0..n {
        let name = intern_str(&format!("u[{}]", i + 1));
        vars.push(Variable::real(name, 100 + i).input(0.0));
    }
    for i in 0..n {
        let name = intern_str(&format!("y[{}]", i + 1));
        vars.push(
            Variable::real(name, 200 + i)
                .output()
                .depends_on(intern_vrs(&[])),
        );
    }
    vars
}

/// The channel count of a resources directory.
fn channels(dir: &Path) -> Result<u32, ModelError> {
    let text = std::fs::read_to_string(dir.join("channels.txt"))
        .map_err(|e| ModelError::invalid(format!("resources/channels.txt: {e}")))?;
    text.trim()
        .parse()
        .map_err(|e| ModelError::invalid(format!("resources/channels.txt: {e}")))
}

impl CoSimModel for Gains {
    fn interface(info: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        let dir = info
            .resource_dir
            .as_deref()
            .ok_or_else(|| ModelError::invalid("this FMU needs its resources/channels.txt"))?;
        Ok(Interface::intern(INFO, table(channels(dir)?))?)
    }
    fn new(_: &InstantiationInfo, interface: &'static Interface) -> Result<Self, ModelError> {
        let n = interface
            .variables()
            .iter()
            .filter(|v| v.name.starts_with("u["))
            .count() as u32;
        Ok(Gains {
            n,
            k: 2.0,
            u: vec![0.0; n as usize],
            y: vec![0.0; n as usize],
        })
    }
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        match vr {
            1 => Ok(self.k),
            100.. if vr < 100 + self.n => Ok(self.u[(vr - 100) as usize]),
            200.. if vr < 200 + self.n => Ok(self.y[(vr - 200) as usize]),
            _ => Err(ModelError::unknown_vr(vr)),
        }
    }
    fn set_real(&mut self, vr: u32, v: f64) -> Result<(), ModelError> {
        match vr {
            1 => self.k = v,
            100.. if vr < 100 + self.n => self.u[(vr - 100) as usize] = v,
            _ => return Err(ModelError::unknown_vr(vr)),
        }
        Ok(())
    }
    fn do_step(&mut self, _t: f64, _h: f64, _: &mut Log) -> Result<StepOutcome, ModelError> {
        for (y, u) in self.y.iter_mut().zip(&self.u) {
            *y = self.k * u;
        }
        Ok(StepOutcome::Complete)
    }
    fn save_state(&self, out: &mut Vec<u8>) {
        fmi_core::state::Writer(out)
            .f64(self.k)
            .f64s(&self.u)
            .f64s(&self.y);
    }
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let mut r = fmi_core::state::Reader::new(bytes);
        let bad = |e: String| ModelError::invalid(e);
        let k = r.f64().map_err(bad)?;
        let mut read = |n: u32| (0..n).map(|_| r.f64()).collect::<Result<Vec<f64>, _>>();
        let (u, y) = (read(self.n).map_err(bad)?, read(self.n).map_err(bad)?);
        r.finish().map_err(bad)?;
        (self.k, self.u, self.y) = (k, u, y);
        Ok(())
    }
}

fmi2::export_fmi2!(Gains, interface_at_instantiation);

/// A resources directory with `n` channels, and its `file:` URI.
fn resources(n: u32) -> (tempfile::TempDir, CString) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("channels.txt"), format!("{n}\n")).unwrap();
    let uri = format!("file://{}/", dir.path().display());
    (dir, CString::new(uri).unwrap())
}

/// The GUID a tool writes into the modelDescription.xml of an `n`-channel FMU.
fn written_guid(n: u32) -> CString {
    let interface = Interface::intern(INFO, table(n)).unwrap();
    let xml = fmi2::xml::model_description(interface.info(), interface.variables()).unwrap();
    let guid = xml
        .split("guid=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(guid, interface.guid());
    CString::new(guid).unwrap()
}

fn instantiate(uri: &CString, guid: &CString) -> fmi2Component {
    use fmi2_export::*;
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    unsafe {
        fmi2Instantiate(
            c"gains".as_ptr(),
            fmi2Type::CoSimulation,
            guid.as_ptr(),
            uri.as_ptr(),
            &cb,
            fmi2False,
            fmi2False,
        )
    }
}

#[test]
fn the_table_comes_from_the_resources_and_steps_through_the_fmi2_functions() {
    use fmi2_export::*;
    let (_dir, uri) = resources(3);
    let c = instantiate(&uri, &written_guid(3));
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status::OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Status::OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Status::OK);
        let (u, y) = ([100u32, 101, 102], [200u32, 201, 202]);
        let values = [1.0, -2.0, 0.5];
        assert_eq!(
            fmi2SetReal(c, u.as_ptr(), 3, values.as_ptr()),
            fmi2Status::OK
        );
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, fmi2True), fmi2Status::OK);
        let mut out = [0.0; 3];
        assert_eq!(
            fmi2GetReal(c, y.as_ptr(), 3, out.as_mut_ptr()),
            fmi2Status::OK
        );
        assert_eq!(out, [2.0, -4.0, 1.0]);
        // A fourth channel is not in this instance's table.
        assert_eq!(
            fmi2GetReal(c, [203u32].as_ptr(), 1, out.as_mut_ptr()),
            fmi2Status::Error
        );
        fmi2FreeInstance(c);
    }
}

#[test]
fn an_xml_written_for_another_system_is_refused_and_one_system_is_one_interface() {
    use fmi2_export::*;
    let (_dir, uri) = resources(2);
    // The XML of a 5-channel system with the binary given a 2-channel one: the GUIDs differ.
    assert!(instantiate(&uri, &written_guid(5)).is_null());
    // Two instances of one system share its interface (kept once per content).
    let guid = written_guid(2);
    let (a, b) = (instantiate(&uri, &guid), instantiate(&uri, &guid));
    assert!(!a.is_null() && !b.is_null());
    let info = InstantiationInfo {
        instance_name: "x".into(),
        resource_location: None,
        resource_dir: Some(_dir.path().to_owned()),
        visible: false,
    };
    assert!(core::ptr::eq(
        Gains::interface(&info).unwrap(),
        Gains::interface(&info).unwrap()
    ));
    // No resources: no table, a NULL instance (and no texts at build time).
    assert!(instantiate(&CString::new("").unwrap(), &guid).is_null());
    assert!(fmi2::model_description::<Gains>().is_err());
    unsafe {
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
}
