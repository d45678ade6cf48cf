//! Logging through the host's callback, whichever standard the instance was created through:
//! one logger, one category mask and one rule for what is always sent. How a message reaches
//! the host is the standard's [`Sink`]: FMI 2.0's variadic `fmi2CallbackLogger` (called as
//! `logger(env, instanceName, status, category, "%s", message)`, so a message is never a format
//! string), FMI 3.0's `fmi3LogMessageCallback`.
//!
//! Errors, fatal errors and discards (the reason a call did not return OK) are always sent
//! when the host gave a logger; everything else only when its category is enabled (`loggingOn`
//! at instantiation enables all categories, SetDebugLogging adds or removes some).

use crate::status::Status;
use core::ffi::CStr;
use core::ffi::{c_char, c_void};
use std::ffi::CString;
use std::fmt::{self, Write as _};

/// The placeholder for a standard's function prefix in [`CATEGORIES`]' descriptions (`fmi2`,
/// `fmi3`: "calls that return fmi3Error"), replaced where the XML is written.
pub const PREFIX: &str = "{prefix}";

/// The log categories declared in `<LogCategories>` (index = bit in the enable mask).
pub const CATEGORIES: [(&CStr, &str); 6] = [
    (
        c"logEvents",
        "Informational messages from the model (initialization, parameter changes, events)",
    ),
    (
        c"logStatusWarning",
        "Messages of calls that return {prefix}Warning",
    ),
    (
        c"logStatusDiscard",
        "Messages of calls that return {prefix}Discard",
    ),
    (
        c"logStatusError",
        "Messages of calls that return {prefix}Error (always sent when a logger exists)",
    ),
    (
        c"logStatusFatal",
        "Messages of calls that return {prefix}Fatal (always sent when a logger exists)",
    ),
    (c"logCalls", "A trace line for every FMI function call"),
];
/// `logAll` is accepted by SetDebugLogging as "every category" and is declared too.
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

/// How a standard's layer calls its host's callback with one message: `callback` is the
/// host's function pointer as [`Sink::new`] was given it, the strings are NUL-terminated and
/// alive for the call.
pub type Emit = unsafe fn(
    callback: *const (),
    env: *mut c_void,
    instance_name: &CStr,
    status: Status,
    category: &CStr,
    message: &CStr,
);

/// The host's logging callback and the standard's way of calling it.
#[derive(Copy, Clone)]
pub struct Sink {
    emit: Emit,
    callback: *const (),
}

impl Sink {
    /// # Safety
    /// `emit` must call `callback` (the host's function pointer, cast to `*const ()`) with the
    /// signature it has, and nothing else.
    pub unsafe fn new(emit: Emit, callback: *const ()) -> Self {
        Sink { emit, callback }
    }
}

/// The logger of one instance. Models receive `&mut Log` in their hooks and `do_step`.
pub struct Log {
    logger: Option<Sink>,
    env: *mut c_void,
    instance_name: CString,
    mask: u32,
    buf: String,
}

// The environment pointer is only handed back to the host's own callback; the host is
// responsible for its thread affinity (FMI forbids concurrent calls on one instance).
unsafe impl Send for Log {}

impl Log {
    /// The logger of an instance named `instance_name`, sending through `logger` (None: the
    /// host gave no callback, nothing is sent) with the host's environment pointer `env`.
    pub fn new(
        logger: Option<Sink>,
        env: *mut c_void,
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
        self.log(Status::OK, Category::Events, args);
    }

    /// Warning (category `logStatusWarning`). The call still returns OK unless the model
    /// reports otherwise.
    pub fn warning(&mut self, args: fmt::Arguments<'_>) {
        self.log(Status::Warning, Category::StatusWarning, args);
    }

    /// Send one message if its category is enabled, or unconditionally for Discard/Error/Fatal.
    pub fn log(&mut self, status: Status, cat: Category, args: fmt::Arguments<'_>) {
        let Some(logger) = self.logger else { return };
        let always = matches!(status, Status::Discard | Status::Error | Status::Fatal);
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
        // SAFETY: one NUL at the end, none inside (replaced above).
        let message = unsafe { CStr::from_ptr(self.buf.as_ptr() as *const c_char) };
        // SAFETY: the sink's contract (`Sink::new`); every string is alive for the call.
        unsafe {
            (logger.emit)(
                logger.callback,
                self.env,
                &self.instance_name,
                status,
                category,
                message,
            )
        };
    }

    /// SetDebugLogging semantics: with no categories, switch all on (`on`) or off;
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
