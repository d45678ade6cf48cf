//! The FMI 2.0 logger: the FMU calls the C variadic logger in `csrc/logger.c`, which formats
//! the message and calls [`log_sink`] with the finished string. The component environment
//! handed to the FMU is a [`LogEnv`] whose first field is that sink and whose buffer is the
//! instance's `fmi_import::LogBuffer`.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::Arc;

use fmi_import::{LogBuffer, LogMessage, Status};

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
    use fmi_import::Echo;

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
}
