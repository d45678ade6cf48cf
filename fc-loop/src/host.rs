//! The host twin: the same loop, files through std.

use std::io::Write;

use fc_loop::record::Record;
use fc_loop::spec::RunSpec;
use fc_loop::trace::{HEADER, Trailer};
use fc_loop::{GAINS, Sink, StepArgs};

struct FileSink {
    out: std::io::BufWriter<std::fs::File>,
    records: u64,
    error: Option<std::io::Error>,
}

impl Sink for FileSink {
    fn call(&mut self, thunk: unsafe extern "C" fn(*mut core::ffi::c_void), args: &mut StepArgs) {
        // SAFETY: `run` passes its own live arguments.
        unsafe { thunk((args as *mut StepArgs).cast()) };
    }

    fn record(&mut self, record: &Record) {
        if let Err(e) = self.out.write_all(&record.encode()) {
            self.error.get_or_insert(e);
        }
        self.records += 1;
    }
}

pub fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [run, trace] = args.as_slice() else {
        return Err("usage: fc-loop RUN.bin TRACE.bin".into());
    };
    let bytes = std::fs::read(run).map_err(|e| format!("{run}: {e}"))?;
    let spec = RunSpec::decode(&bytes).map_err(|e| format!("{run}: not a run file ({e:?})"))?;
    let file = std::fs::File::create(trace).map_err(|e| format!("{trace}: {e}"))?;
    let mut sink = FileSink {
        out: std::io::BufWriter::new(file),
        records: 0,
        error: None,
    };
    let write = |sink: &mut FileSink, bytes: &[u8]| {
        sink.out
            .write_all(bytes)
            .map_err(|e| format!("{trace}: {e}"))
    };
    write(&mut sink, &HEADER)?;
    let outcome = fc_loop::run(&spec, GAINS, &mut sink);
    let trailer = Trailer::new(sink.records, outcome);
    write(&mut sink, &trailer.encode())?;
    if let Some(e) = sink.error.take() {
        return Err(format!("{trace}: {e}"));
    }
    sink.out.flush().map_err(|e| format!("{trace}: {e}"))
}
