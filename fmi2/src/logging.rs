//! Logging through the host's `fmi2CallbackLogger` (FMI 2.0) or `fmi3LogMessageCallback`
//! (FMI 3.0, used by the `fmi3` layer): one logger, one category mask and one rule for what is
//! always sent, whichever standard the instance was created through.
//!
//! Every message goes out as `logger(env, instanceName, status, category, "%s", message)`: the
//! message is never used as a format string. Errors, fatal errors and discards (the reason a
//! call did not return fmi2OK) are always sent when the host gave a logger; everything else only
//! when its category is enabled (`loggingOn` at
//! instantiation enables all categories, `fmi2SetDebugLogging` adds or removes some).

use crate::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status};
use core::ffi::CStr;
use core::ffi::{c_char, c_int, c_void};
use std::ffi::CString;
use std::fmt::{self, Write as _};

/// The log categories declared in `<LogCategories>` (index = bit in the enable mask).
pub const CATEGORIES: [(&CStr, &str); 6] = [
    (
        c"logEvents",
        "Informational messages from the model (initialization, parameter changes, events)",
    ),
    (
        c"logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        c"logStatusDiscard",
        "Messages of calls that return fmi2Discard",
    ),
    (
        c"logStatusError",
        "Messages of calls that return fmi2Error (always sent when a logger exists)",
    ),
    (
        c"logStatusFatal",
        "Messages of calls that return fmi2Fatal (always sent when a logger exists)",
    ),
    (c"logCalls", "A trace line for every FMI function call"),
];
/// `logAll` is accepted by `fmi2SetDebugLogging` as "every category" and is declared too.
pub const LOG_ALL: (&CStr, &str) = (c"logAll", "All of the categories above");

/// Category indices.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
    Calls = 5,
}

const ALL_MASK: u32 = (1 << CATEGORIES.len()) - 1;

/// `fmi3LogMessageCallback` (FMI 3.0 `fmi3FunctionTypes.h`): not variadic, no instance name,
/// the status as a C enum (an `int`). Declared here because [`Log`] sends through it; the
/// `fmi3` crate's C types name the same type.
pub type Fmi3LogMessage = unsafe extern "C" fn(
    instance_environment: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// The host's callback, of the standard the instance was created through.
#[derive(Copy, Clone)]
enum Sink {
    Fmi2(fmi2CallbackLogger),
    Fmi3(Fmi3LogMessage),
}

/// The logger of one instance. Models receive `&mut Log` in their hooks and `do_step`.
pub struct Log {
    logger: Option<Sink>,
    env: fmi2ComponentEnvironment,
    instance_name: CString,
    mask: u32,
    buf: String,
}

// The environment pointer is only handed back to the host's own callback; the host is
// responsible for its thread affinity (FMI forbids concurrent calls on one instance).
unsafe impl Send for Log {}

impl Log {
    pub(crate) fn new(
        logger: Option<fmi2CallbackLogger>,
        env: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self::with_sink(logger.map(Sink::Fmi2), env, instance_name, logging_on)
    }

    /// The logger of an FMI 3.0 instance: `logMessage` may be NULL (FMI 3.0 allows it; the
    /// instance then logs nothing).
    #[doc(hidden)]
    pub fn new_fmi3(
        logger: Option<Fmi3LogMessage>,
        env: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Self::with_sink(logger.map(Sink::Fmi3), env, instance_name, logging_on)
    }

    fn with_sink(
        logger: Option<Sink>,
        env: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        let name = CString::new(instance_name.replace('\0', " ")).unwrap_or_default();
        Log {
            logger,
            env,
            instance_name: name,
            mask: if logging_on { ALL_MASK } else { 0 },
            buf: String::new(),
        }
    }

    /// A logger that drops everything (for tests of model code outside an FMU).
    pub fn silent() -> Self {
        Self::new(None, core::ptr::null_mut(), "", false)
    }

    /// Is `cat` switched on? (Errors are sent regardless.)
    pub fn enabled(&self, cat: Category) -> bool {
        self.logger.is_some() && (self.mask & (1 << cat as u32)) != 0
    }

    /// Informational message (category `logEvents`, status OK).
    pub fn info(&mut self, args: fmt::Arguments<'_>) {
        self.log(fmi2Status::OK, Category::Events, args);
    }

    /// Warning (category `logStatusWarning`). The call still returns fmi2OK unless the model
    /// reports otherwise.
    pub fn warning(&mut self, args: fmt::Arguments<'_>) {
        self.log(fmi2Status::Warning, Category::StatusWarning, args);
    }

    /// Send one message if its category is enabled, or unconditionally for Discard/Error/Fatal.
    pub fn log(&mut self, status: fmi2Status, cat: Category, args: fmt::Arguments<'_>) {
        let Some(logger) = self.logger else { return };
        let always = matches!(
            status,
            fmi2Status::Discard | fmi2Status::Error | fmi2Status::Fatal
        );
        if !always && (self.mask & (1 << cat as u32)) == 0 {
            return;
        }
        self.buf.clear();
        let _ = self.buf.write_fmt(args);
        // Interior NULs would truncate the message; show them instead.
        if self.buf.contains('\0') {
            self.buf = self.buf.replace('\0', "\\0");
        }
        self.buf.push('\0');
        let category = CATEGORIES[cat as usize].0;
        let message = self.buf.as_ptr() as *const c_char;
        match logger {
            // SAFETY: the host gave us this C-variadic logger; "%s" consumes exactly one
            // `char*`, which is our NUL-terminated buffer, alive for the duration of the call.
            Sink::Fmi2(f) => unsafe {
                f(
                    self.env,
                    self.instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message,
                );
            },
            // SAFETY: the host's fmi3LogMessageCallback; both strings are NUL-terminated and
            // alive for the call. fmi2Status and fmi3Status share the values 0..=4, and only
            // those are logged (fmi2Pending is never a log status).
            Sink::Fmi3(f) => unsafe { f(self.env, status as c_int, category.as_ptr(), message) },
        }
    }

    /// `fmi2SetDebugLogging` semantics: with no categories, switch all on (`on`) or off;
    /// otherwise add (`on`) or remove the listed ones. Unknown names are rejected before
    /// anything changes.
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        let mut bits = 0u32;
        for name in categories {
            if *name == LOG_ALL.0.to_str().unwrap_or_default() {
                bits |= ALL_MASK;
                continue;
            }
            match CATEGORIES
                .iter()
                .position(|(c, _)| c.to_bytes() == name.as_bytes())
            {
                Some(i) => bits |= 1 << i,
                None => {
                    return Err(format!(
                        "unknown log category \"{name}\" (declared: {}, logAll)",
                        CATEGORIES
                            .iter()
                            .map(|(c, _)| c.to_string_lossy())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                }
            }
        }
        if categories.is_empty() {
            bits = ALL_MASK;
        }
        if on {
            self.mask |= bits;
        } else {
            self.mask &= !bits;
        }
        Ok(())
    }
}
