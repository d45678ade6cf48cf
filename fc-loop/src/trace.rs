//! A run's trace file: a header, one [`Record`](crate::record::Record) per step, a trailer
//! with how the run ended and the controller stack's high-water mark.

use ftc_fc::bytes::{Reader, Visit, Writer};

use crate::{Ended, StartError};

pub const HEADER: [u8; 16] = *b"OCTOFCTR\x01\0\0\0\0\0\0\0";
const TRAILER_MAGIC: [u8; 8] = *b"OCTOFCEN";
/// Bytes of the trailer.
pub const TRAILER_LEN: usize = 8 + 8 + 4 + 4 + 8 + 8 + 8;

/// How the run ended, and what it measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trailer {
    /// Records written.
    pub records: u64,
    /// 0 completed, 1 the controller refused a step, 2 the plant diverged, 3 the run did not
    /// start (the plant's spec was refused), 4 `octoftc_init` refused.
    pub end: i32,
    /// The controller's status (refused step or init), 0 otherwise.
    pub status: i32,
    /// When it ended (s).
    pub t: f64,
    /// The most the controller's stack held (bytes) and its size; 0 and 0 on the host.
    pub stack_used: u64,
    pub stack_size: u64,
}

impl Trailer {
    pub fn new(records: u64, outcome: Result<Ended, StartError>) -> Self {
        let (end, status, t) = match outcome {
            Ok(Ended::Completed) => (0, 0, f64::NAN),
            Ok(Ended::Controller { t, status }) => (1, status as i32, t),
            Ok(Ended::Plant { t }) => (2, 0, t),
            Err(StartError::Plant) => (3, 0, f64::NAN),
            Err(StartError::Controller(status)) => (4, status as i32, f64::NAN),
        };
        Self {
            records,
            end,
            status,
            t,
            stack_used: 0,
            stack_size: 0,
        }
    }

    fn layout<V: Visit>(&mut self, v: &mut V) {
        v.u64(&mut self.records);
        v.i32(&mut self.end);
        v.i32(&mut self.status);
        v.f64(&mut self.t);
        v.u64(&mut self.stack_used);
        v.u64(&mut self.stack_size);
    }

    pub fn encode(&self) -> [u8; TRAILER_LEN] {
        let mut out = [0; TRAILER_LEN];
        let mut w = Writer::new(&mut out);
        w.put(&TRAILER_MAGIC);
        self.clone().layout(&mut w);
        out
    }

    pub fn decode(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != TRAILER_LEN {
            return None;
        }
        let mut r = Reader::new(bytes);
        if r.take::<8>() != TRAILER_MAGIC {
            return None;
        }
        let mut t = Trailer::new(0, Ok(Ended::Completed));
        t.layout(&mut r);
        Some(t)
    }
}
