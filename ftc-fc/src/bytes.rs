//! Little-endian fields in a fixed order, read or written by one pass over a format (so each
//! format's order is written once): the gains blob here, the run and trace files of fc-loop.
//! Neither side can panic: a short buffer sets a flag instead.

use octorotor::PlantParams;

/// One pass over a format's fields.
pub trait Visit {
    fn f64(&mut self, x: &mut f64);
    fn u32(&mut self, x: &mut u32);
    fn u64(&mut self, x: &mut u64);
    fn i32(&mut self, x: &mut i32);
    fn bytes(&mut self, x: &mut [u8]);

    fn f64s(&mut self, xs: &mut [f64]) {
        for x in xs {
            self.f64(x);
        }
    }
}

/// Writes into a buffer from `at`; a buffer too short sets `overflow`.
pub struct Writer<'a> {
    pub buffer: &'a mut [u8],
    pub at: usize,
    pub overflow: bool,
}

impl<'a> Writer<'a> {
    pub fn new(buffer: &'a mut [u8]) -> Self {
        Self {
            buffer,
            at: 0,
            overflow: false,
        }
    }

    pub fn put(&mut self, src: &[u8]) {
        match self.buffer.get_mut(self.at..self.at + src.len()) {
            Some(dst) => dst.copy_from_slice(src),
            None => self.overflow = true,
        }
        self.at += src.len();
    }
}

impl Visit for Writer<'_> {
    fn f64(&mut self, x: &mut f64) {
        self.put(&x.to_le_bytes());
    }
    fn u32(&mut self, x: &mut u32) {
        self.put(&x.to_le_bytes());
    }
    fn u64(&mut self, x: &mut u64) {
        self.put(&x.to_le_bytes());
    }
    fn i32(&mut self, x: &mut i32) {
        self.put(&x.to_le_bytes());
    }
    fn bytes(&mut self, x: &mut [u8]) {
        self.put(x);
    }
}

/// Reads a buffer from `at`; reading past its end sets `short` and gives zeros.
pub struct Reader<'a> {
    pub bytes: &'a [u8],
    pub at: usize,
    pub short: bool,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self {
            bytes,
            at: 0,
            short: false,
        }
    }

    pub fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0; N];
        self.fill(&mut out);
        out
    }

    fn fill(&mut self, out: &mut [u8]) {
        match self.bytes.get(self.at..self.at + out.len()) {
            Some(src) => out.copy_from_slice(src),
            None => {
                out.fill(0);
                self.short = true;
            }
        }
        self.at += out.len();
    }
}

impl Visit for Reader<'_> {
    fn f64(&mut self, x: &mut f64) {
        *x = f64::from_le_bytes(self.take());
    }
    fn u32(&mut self, x: &mut u32) {
        *x = u32::from_le_bytes(self.take());
    }
    fn u64(&mut self, x: &mut u64) {
        *x = u64::from_le_bytes(self.take());
    }
    fn i32(&mut self, x: &mut i32) {
        *x = i32::from_le_bytes(self.take());
    }
    fn bytes(&mut self, x: &mut [u8]) {
        self.fill(x);
    }
}

/// The numbers of an airframe, in the order of its FMU parameters (m, g, Ixx, Iyy, Izz, Jr, b,
/// d, l, Omega_max, tau_motor); each format writes the geometry's code its own way.
pub fn airframe<V: Visit>(v: &mut V, p: &mut PlantParams) {
    for x in [
        &mut p.m,
        &mut p.g,
        &mut p.ixx,
        &mut p.iyy,
        &mut p.izz,
        &mut p.jr,
        &mut p.b,
        &mut p.d,
        &mut p.l,
        &mut p.omega_max,
        &mut p.tau_motor,
    ] {
        v.f64(x);
    }
}

/// The first `N` values of `xs` as an array (zeros past its end).
pub fn array<const N: usize>(xs: &[f64]) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, x) in out.iter_mut().zip(xs) {
        *o = *x;
    }
    out
}
