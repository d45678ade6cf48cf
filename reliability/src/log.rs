//! The log messages an FMU sends to the harness's logger (`csrc/logger.c`), per instance.
//!
//! The `componentEnvironment` handed to `fmi2Instantiate` points at a [`Sink`] owned by the
//! harness for as long as the instance lives (and for a failed instantiation, for the call), so
//! every message is filed with the instance that sent it and nothing is global.

use core::ffi::{c_char, c_int, c_void};
use fmi_abi::fmi2::CallbackFunctions;
use std::cell::RefCell;
use std::ffi::CStr;

/// One message as a C master sees it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Entry {
    pub instance: String,
    pub status: i32,
    pub category: String,
    /// The format string the FMU passed: the layer always passes `"%s"`.
    pub format: Option<String>,
    /// The message after `vsnprintf`.
    pub message: String,
}

/// Every message of one instance, in order.
#[derive(Default, Debug)]
pub struct Sink {
    entries: RefCell<Vec<Entry>>,
}

impl Sink {
    pub fn len(&self) -> usize {
        self.entries.borrow().len()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The messages from index `from` on.
    pub fn since(&self, from: usize) -> Vec<Entry> {
        self.entries.borrow()[from.min(self.len())..].to_vec()
    }
    pub fn all(&self) -> Vec<Entry> {
        self.entries.borrow().clone()
    }
    pub fn clear(&self) {
        self.entries.borrow_mut().clear();
    }
    /// Does any message contain `needle`?
    pub fn has(&self, needle: &str) -> bool {
        self.entries
            .borrow()
            .iter()
            .any(|e| e.message.contains(needle))
    }
}

unsafe extern "C" {
    /// `csrc/logger.c`; the status travels as a C `int`, which is what a C enum is.
    fn reliability_c_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// Called by `csrc/logger.c` with the formatted message.
///
/// # Safety
/// `env` is the [`Sink`] given as `componentEnvironment`; the strings are NULL or valid.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn reliability_record_log(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    formatted: *const c_char,
) {
    let s = |p: *const c_char| {
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    };
    if env.is_null() {
        return;
    }
    // SAFETY: per the contract; the harness keeps the sink alive while the FMU may log.
    let sink = unsafe { &*(env as *const Sink) };
    sink.entries.borrow_mut().push(Entry {
        instance: s(instance).unwrap_or_default(),
        status,
        category: s(category).unwrap_or_default(),
        format: s(format),
        message: s(formatted).unwrap_or_default(),
    });
}

/// Callbacks whose logger files messages into `sink` (or no logger at all).
pub fn callbacks(sink: *const Sink, with_logger: bool) -> CallbackFunctions {
    CallbackFunctions {
        logger: with_logger.then_some(reliability_c_logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: sink as *mut c_void,
    }
}
