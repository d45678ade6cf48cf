//! Per-instance collection of the FMU's log messages.
//!
//! The FMU calls the C variadic logger in `csrc/logger.c`, which formats the message and
//! calls [`log_sink`] with the finished string. The component environment handed to the
//! FMU is a [`LogEnv`] whose first field is that sink, so no global state is involved and
//! every instance gets its own messages.

use std::collections::VecDeque;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

use crate::error::{CallError, Outcome, Status};

/// One message an FMU passed to its logger, already formatted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogMessage {
    /// The status the FMU gave the message.
    pub status: Status,
    /// The category (e.g. `logStatusError`, or whatever the FMU uses).
    pub category: String,
    /// The instance name the FMU reported.
    pub instance: String,
    /// The formatted text.
    pub message: String,
}

impl fmt::Display for LogMessage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "[{}] {} {}: {}",
            self.instance, self.status, self.category, self.message
        )
    }
}

/// Where messages go besides the instance's buffer.
#[derive(Clone, Default)]
pub enum Echo {
    /// Only collected.
    #[default]
    Off,
    /// Also printed to standard error as they arrive.
    Stderr,
    /// Also passed to this function as they arrive (from whatever thread the FMU logs on).
    Callback(Arc<dyn Fn(&LogMessage) + Send + Sync>),
}

impl fmt::Debug for Echo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Echo::Off => f.write_str("Off"),
            Echo::Stderr => f.write_str("Stderr"),
            Echo::Callback(_) => f.write_str("Callback(..)"),
        }
    }
}

/// The messages of one instance: a bounded queue of (sequence number, message). Public for
/// `fmi3_import`, whose (non-variadic) FMI 3.0 logger fills the same buffer.
pub struct LogBuffer {
    queue: Mutex<VecDeque<(u64, LogMessage)>>,
    next: AtomicU64,
    capacity: usize,
    echo: Echo,
}

impl LogBuffer {
    /// Keeps the last `capacity` messages (at least one) and echoes each as `echo` says.
    pub fn new(capacity: usize, echo: Echo) -> Self {
        LogBuffer {
            queue: Mutex::new(VecDeque::new()),
            next: AtomicU64::new(0),
            capacity: capacity.max(1),
            echo,
        }
    }

    /// The sequence number the next message will get: take it before an FMI call, and
    /// [`since`](Self::since) gives what that call logged.
    #[inline]
    pub fn mark(&self) -> u64 {
        self.next.load(Ordering::Acquire)
    }

    fn lock(&self) -> MutexGuard<'_, VecDeque<(u64, LogMessage)>> {
        // A panicking echo callback cannot poison this: the sink catches it outside the lock.
        self.queue.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Echoes and stores one message, dropping the oldest when full.
    pub fn push(&self, message: LogMessage) {
        match &self.echo {
            Echo::Off => {}
            Echo::Stderr => eprintln!("{message}"),
            Echo::Callback(f) => f(&message),
        }
        let mut queue = self.lock();
        let seq = self.next.fetch_add(1, Ordering::AcqRel);
        if queue.len() == self.capacity {
            queue.pop_front();
        }
        queue.push_back((seq, message));
    }

    /// Maps a returned status for `instance`: `Ok` for OK (0) and Warning (1), else the
    /// [`CallError`] with what the FMU logged since `mark` (the same values in FMI 2.0 and 3.0,
    /// so both importers check their calls here).
    #[inline(always)]
    pub fn check(
        &self,
        raw: c_int,
        function: &'static str,
        instance: &str,
        mark: u64,
    ) -> Result<Outcome, CallError> {
        match raw {
            0 => Ok(Outcome::Ok),
            1 => Ok(Outcome::Warning),
            _ => Err(self.call_error(raw, function, instance, mark)),
        }
    }

    #[cold]
    #[inline(never)]
    fn call_error(
        &self,
        raw: c_int,
        function: &'static str,
        instance: &str,
        mark: u64,
    ) -> CallError {
        CallError {
            function,
            status: Status::from_raw(raw),
            instance: instance.to_owned(),
            messages: self.since(mark),
        }
    }

    /// The messages stored since [`mark`](Self::mark) returned `mark`.
    pub fn since(&self, mark: u64) -> Vec<LogMessage> {
        self.lock()
            .iter()
            .filter(|(seq, _)| *seq >= mark)
            .map(|(_, m)| m.clone())
            .collect()
    }

    /// A copy of every stored message, oldest first.
    pub fn snapshot(&self) -> Vec<LogMessage> {
        self.lock().iter().map(|(_, m)| m.clone()).collect()
    }

    /// Every stored message, oldest first, removing them.
    pub fn take(&self) -> Vec<LogMessage> {
        self.lock().drain(..).map(|(_, m)| m).collect()
    }
}

/// The signature of the Rust sink the C logger calls.
pub(crate) type SinkFn = unsafe extern "C" fn(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

/// What `componentEnvironment` points at. `#[repr(C)]` with the sink first: `csrc/logger.c`
/// reads only that field.
#[repr(C)]
pub(crate) struct LogEnv {
    sink: SinkFn,
    pub buffer: Arc<LogBuffer>,
}

impl LogEnv {
    pub fn new(buffer: Arc<LogBuffer>) -> Self {
        LogEnv {
            sink: log_sink,
            buffer,
        }
    }
}

unsafe extern "C" {
    /// `csrc/logger.c`: the variadic `fmi2CallbackLogger` given to every FMU.
    pub(crate) fn fmi2_import_c_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the C logger passes NUL-terminated strings (the FMU's own, or its
        // vsnprintf output), valid for the duration of this call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by `csrc/logger.c` with a formatted message.
///
/// # Safety
/// `env` must point at a live [`LogEnv`]; the strings must be NULL or NUL-terminated.
unsafe extern "C" fn log_sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the C side only calls us with the componentEnvironment we created, which the
    // owning Instance keeps alive until after fmi2FreeInstance.
    let env = unsafe { &*(env as *const LogEnv) };
    let message = LogMessage {
        status: Status::from_raw(status),
        category: text(category),
        instance: text(instance),
        message: text(message),
    };
    // Unwinding into C is undefined behaviour: a panicking echo callback loses its message.
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| env.buffer.push(message)));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_logger_formats_variadic_arguments() {
        let buffer = Arc::new(LogBuffer::new(8, Echo::Off));
        let mut env = LogEnv::new(buffer.clone());
        let env_ptr = &mut env as *mut LogEnv as *mut c_void;
        let long = "x".repeat(2000);
        let long_c = std::ffi::CString::new(long.clone()).unwrap();
        unsafe {
            fmi2_import_c_logger(
                env_ptr,
                c"inst".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"h = %g, n = %d, s = %s".as_ptr(),
                -0.5f64,
                42 as c_int,
                c"text".as_ptr(),
            );
            // Longer than the C side's stack buffer: exercises its heap path.
            fmi2_import_c_logger(
                env_ptr,
                c"inst".as_ptr(),
                0,
                c"logAll".as_ptr(),
                c"%s!".as_ptr(),
                long_c.as_ptr(),
            );
            fmi2_import_c_logger(
                env_ptr,
                std::ptr::null(),
                1,
                std::ptr::null(),
                std::ptr::null(),
            );
        }
        let got = buffer.take();
        assert_eq!(got.len(), 3);
        assert_eq!(got[0].message, "h = -0.5, n = 42, s = text");
        assert_eq!(got[0].status, Status::Error);
        assert_eq!(got[0].category, "logStatusError");
        assert_eq!(got[0].instance, "inst");
        assert_eq!(got[1].message, format!("{long}!"));
        assert_eq!(got[2].message, "");
        assert_eq!(got[2].status, Status::Warning);
    }

    #[test]
    fn buffer_is_bounded_and_marks_select_new_messages() {
        let buffer = LogBuffer::new(2, Echo::Off);
        let msg = |s: &str| LogMessage {
            status: Status::Ok,
            category: "c".into(),
            instance: "i".into(),
            message: s.into(),
        };
        buffer.push(msg("a"));
        let mark = buffer.mark();
        buffer.push(msg("b"));
        buffer.push(msg("c"));
        let since: Vec<_> = buffer.since(mark).into_iter().map(|m| m.message).collect();
        assert_eq!(since, ["b", "c"]);
        assert_eq!(buffer.snapshot().len(), 2, "capacity 2 drops the oldest");
    }

    #[test]
    fn echo_callback_sees_every_message() {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let sink = seen.clone();
        let buffer = LogBuffer::new(
            4,
            Echo::Callback(Arc::new(move |m: &LogMessage| {
                sink.lock().unwrap().push(m.message.clone())
            })),
        );
        buffer.push(LogMessage {
            status: Status::Ok,
            category: String::new(),
            instance: String::new(),
            message: "hello".into(),
        });
        assert_eq!(*seen.lock().unwrap(), ["hello"]);
    }
}
