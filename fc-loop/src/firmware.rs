//! The firmware for QEMU's mps2-an500: `run.bin` in, `trace.bin` out, over semihosting.
//!
//! The controller's step runs on a stack of its own ([`CONTROLLER_STACK`], painted at reset),
//! so that the high-water mark read after the run is the controller's alone (the plant and the
//! I/O run on the main stack). cortex-m-rt's reset handler turns the FPU on before `main`.

use core::ffi::c_void;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln, nr, syscall};

use fc_loop::record::Record;
use fc_loop::spec::{self, RunSpec};
use fc_loop::trace::{HEADER, Trailer};
use fc_loop::{GAINS, Sink, StepArgs};

/// The controller's stack: 64 KB, twice the budget, so that an overrun is measured rather than
/// a corruption.
const STACK_WORDS: usize = 16 * 1024;
/// What the unused part of the controller's stack holds.
const PAINT: u32 = 0xC0FF_EE55;

#[repr(C, align(8))]
struct Stack([u32; STACK_WORDS]);
static mut CONTROLLER_STACK: Stack = Stack([0; STACK_WORDS]);

/// Records are written to the host in chunks of this many bytes.
const CHUNK: usize = 16 * 1024;
static mut BUFFER: [u8; CHUNK] = [0; CHUNK];

unsafe extern "C" {
    /// `thunk(args)` with the stack pointer at `stack_top` (8-byte aligned), then back.
    fn fc_call_on_stack(
        thunk: unsafe extern "C" fn(*mut c_void),
        args: *mut c_void,
        stack_top: *mut u32,
    );
}

// r0 = thunk, r1 = args, r2 = the new stack's top. r4 keeps the caller's stack pointer (callee
// saved, so the thunk preserves it); the push keeps the caller's stack 8-byte aligned.
core::arch::global_asm!(
    ".section .text.fc_call_on_stack,\"ax\",%progbits",
    ".global fc_call_on_stack",
    ".type fc_call_on_stack,%function",
    ".thumb_func",
    "fc_call_on_stack:",
    "push {{r4, lr}}",
    "mov r4, sp",
    "mov sp, r2",
    "mov r3, r0",
    "mov r0, r1",
    "blx r3",
    "mov sp, r4",
    "pop {{r4, pc}}",
    ".size fc_call_on_stack, . - fc_call_on_stack",
);

/// Opens `name` (NUL-terminated) in semihosting `mode`; `None` on failure.
fn open(name: &core::ffi::CStr, mode: usize) -> Option<usize> {
    let bytes = name.to_bytes();
    // SAFETY: a semihosting call with a valid string and its length.
    let fd = unsafe { syscall!(OPEN, bytes.as_ptr(), mode, bytes.len()) };
    (fd != usize::MAX).then_some(fd)
}

/// Writes all of `bytes` to `fd`; false on failure.
fn write(fd: usize, bytes: &[u8]) -> bool {
    // SAFETY: a semihosting call with a valid buffer; it returns the bytes *not* written.
    unsafe { syscall!(WRITE, fd, bytes.as_ptr(), bytes.len()) == 0 }
}

struct SemihostingSink {
    fd: usize,
    filled: usize,
    records: u64,
    failed: bool,
}

impl SemihostingSink {
    fn flush(&mut self) {
        // SAFETY: the buffer is only touched from here and `record`, on one core.
        let buffer = unsafe { &*(&raw const BUFFER) };
        self.failed |= !write(self.fd, &buffer[..self.filled]);
        self.filled = 0;
    }
}

impl Sink for SemihostingSink {
    fn call(&mut self, thunk: unsafe extern "C" fn(*mut c_void), args: &mut StepArgs) {
        // SAFETY: the stack is ours, and `args` lives across the call.
        unsafe {
            let top = (&raw mut CONTROLLER_STACK.0).cast::<u32>().add(STACK_WORDS);
            fc_call_on_stack(thunk, (args as *mut StepArgs).cast(), top);
        }
    }

    fn record(&mut self, record: &Record) {
        let bytes = record.encode();
        if self.filled + bytes.len() > CHUNK {
            self.flush();
        }
        // SAFETY: as in `flush`.
        let buffer = unsafe { &mut *(&raw mut BUFFER) };
        buffer[self.filled..self.filled + bytes.len()].copy_from_slice(&bytes);
        self.filled += bytes.len();
        self.records += 1;
    }
}

/// Bytes of the controller's stack that were ever written.
fn stack_used() -> usize {
    // SAFETY: read after the run, on one core.
    let words = unsafe { &(*(&raw const CONTROLLER_STACK)).0 };
    let untouched = words.iter().take_while(|w| **w == PAINT).count();
    (STACK_WORDS - untouched) * 4
}

fn fail(message: &str) -> ! {
    hprintln!("fc-loop: {}", message);
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}

#[entry]
fn main() -> ! {
    // SAFETY: nothing runs on the controller's stack yet.
    unsafe { (*(&raw mut CONTROLLER_STACK)).0.fill(PAINT) };
    let mut run = [0u8; spec::LEN];
    let Some(fd) = open(c"run.bin", nr::open::R_BINARY) else {
        fail("cannot open run.bin");
    };
    // SAFETY: a semihosting read into a buffer of the given length; returns the bytes not read.
    let unread = unsafe { syscall!(READ, fd, run.as_mut_ptr(), run.len()) };
    unsafe { syscall!(CLOSE, fd) };
    if unread != 0 {
        fail("run.bin is shorter than a run file");
    }
    let Ok(spec) = RunSpec::decode(&run) else {
        fail("run.bin is not a run file");
    };
    let Some(fd) = open(c"trace.bin", nr::open::W_TRUNC_BINARY) else {
        fail("cannot create trace.bin");
    };
    let mut sink = SemihostingSink {
        fd,
        filled: 0,
        records: 0,
        failed: !write(fd, &HEADER),
    };
    let outcome = fc_loop::run(&spec, GAINS, &mut sink);
    sink.flush();
    let mut trailer = Trailer::new(sink.records, outcome);
    trailer.stack_used = stack_used() as u64;
    trailer.stack_size = (STACK_WORDS * 4) as u64;
    let written = write(fd, &trailer.encode()) && !sink.failed;
    unsafe { syscall!(CLOSE, fd) };
    if !written {
        fail("cannot write trace.bin");
    }
    debug::exit(debug::EXIT_SUCCESS);
    loop {}
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    fail("panic");
}
