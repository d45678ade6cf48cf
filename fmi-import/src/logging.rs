//! Per-instance collection of the FMU's log messages, whichever standard's logger delivers
//! them (FMI 2.0's variadic one through `fmi2_import`'s C shim, FMI 3.0's `logMessage`): each
//! instance gives its FMU an environment pointing at its own [`LogBuffer`], so no global state
//! is involved.

use std::collections::VecDeque;
use std::ffi::c_int;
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

/// The messages of one instance: a bounded queue of (sequence number, message).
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

#[cfg(test)]
mod tests {
    use super::*;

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
