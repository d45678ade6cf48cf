//! The FMUstate byte format (version 1) and little-endian helpers for model payloads.
//!
//! One format serves both GetFMUstate (the in-memory state *is* its serialized form) and
//! SerializeFMUstate, in FMI 2.0 and FMI 3.0 alike, so a state saved in one process (or
//! through one standard) restores in another, and there is a single parser to get right. All
//! integers and floats are little-endian. The magic word names the standard the format was
//! made for first; it is the same for both.
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | magic `b"FMI2STAT"` |
//! | 8 | 2 | format version (1) |
//! | 10 | 2 | reserved, 0 |
//! | 12 | 16 | interface hash: the 16 bytes of the GUID |
//! | 28 | 1 | machine state (1 instantiated, 2 initializationMode, 3 stepComplete, 4 stepFailed, 5 terminated, 6 error) |
//! | 29 | 1 | flags: bit 0 experiment set up, 1 stop time defined, 2 tolerance defined, 3 terminate requested |
//! | 30 | 2 | reserved, 0 |
//! | 32 | 8 | time (f64) |
//! | 40 | 8 | start time (f64) |
//! | 48 | 8 | stop time (f64, meaningful if flag 1) |
//! | 56 | 8 | tolerance (f64, meaningful if flag 2) |
//! | 64 | 8 | last successful time (f64) |
//! | 72 | 8 | N = model payload length (u64) |
//! | 80 | N | model payload ([`crate::CoSimModel::save_state`]) |
//! | 80+N | 32 | SHA-256 of bytes `[0, 80+N)` |

use sha2::{Digest, Sha256};

pub const MAGIC: [u8; 8] = *b"FMI2STAT";
pub const FORMAT_VERSION: u16 = 1;
pub const HEADER_LEN: usize = 80;
pub const CHECKSUM_LEN: usize = 32;

pub(crate) const FLAG_SETUP: u8 = 1;
pub(crate) const FLAG_STOP: u8 = 2;
pub(crate) const FLAG_TOL: u8 = 4;
pub(crate) const FLAG_TERMINATE: u8 = 8;

/// The instance-level part of a saved state.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(crate) struct Header {
    pub machine: u8,
    pub flags: u8,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub last_successful_time: f64,
}

/// Write a complete state into `out` (cleared first; its capacity is reused). `payload_fn`
/// appends the model's bytes.
pub(crate) fn encode(
    out: &mut Vec<u8>,
    guid16: &[u8; 16],
    h: &Header,
    payload_fn: impl FnOnce(&mut Vec<u8>),
) {
    out.clear();
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&[0, 0]);
    out.extend_from_slice(guid16);
    out.push(h.machine);
    out.push(h.flags);
    out.extend_from_slice(&[0, 0]);
    for x in [
        h.time,
        h.start_time,
        h.stop_time,
        h.tolerance,
        h.last_successful_time,
    ] {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out.extend_from_slice(&0u64.to_le_bytes()); // payload length, patched below
    debug_assert_eq!(out.len(), HEADER_LEN);
    payload_fn(out);
    let n = (out.len() - HEADER_LEN) as u64;
    out[72..80].copy_from_slice(&n.to_le_bytes());
    let digest = Sha256::digest(&out[..]);
    out.extend_from_slice(&digest);
}

/// Check a buffer completely and return its header and model payload. Never panics on any
/// input.
pub(crate) fn decode<'a>(bytes: &'a [u8], guid16: &[u8; 16]) -> Result<(Header, &'a [u8]), String> {
    if bytes.len() < HEADER_LEN + CHECKSUM_LEN {
        return Err(format!(
            "state buffer of {} bytes is too short (at least {} expected)",
            bytes.len(),
            HEADER_LEN + CHECKSUM_LEN
        ));
    }
    if bytes[0..8] != MAGIC {
        return Err("not an FMU state of this layer (bad magic)".into());
    }
    let version = u16::from_le_bytes([bytes[8], bytes[9]]);
    if version != FORMAT_VERSION {
        return Err(format!(
            "unsupported state format version {version} (this FMU reads version {FORMAT_VERSION})"
        ));
    }
    let n = u64::from_le_bytes(bytes[72..80].try_into().unwrap_or_default());
    let expected = (HEADER_LEN as u64)
        .checked_add(n)
        .and_then(|x| x.checked_add(CHECKSUM_LEN as u64));
    if expected != Some(bytes.len() as u64) {
        return Err(format!(
            "state buffer is {} bytes but its header announces {} (truncated or padded)",
            bytes.len(),
            expected.map_or_else(|| "an impossible size".to_string(), |e| e.to_string())
        ));
    }
    let body = bytes.len() - CHECKSUM_LEN;
    let digest = Sha256::digest(&bytes[..body]);
    if digest[..] != bytes[body..] {
        return Err("state checksum mismatch (corrupted buffer)".into());
    }
    if bytes[12..28] != guid16[..] {
        return Err("state was saved by an FMU with a different interface (GUID mismatch)".into());
    }
    let f = |o: usize| f64::from_le_bytes(bytes[o..o + 8].try_into().unwrap_or_default());
    let h = Header {
        machine: bytes[28],
        flags: bytes[29],
        time: f(32),
        start_time: f(40),
        stop_time: f(48),
        tolerance: f(56),
        last_successful_time: f(64),
    };
    if !(1..=6).contains(&h.machine) {
        return Err(format!(
            "invalid machine state {} in state buffer",
            h.machine
        ));
    }
    if h.flags & !0x0f != 0 {
        return Err(format!("unknown flags {:#x} in state buffer", h.flags));
    }
    if !h.time.is_finite() || !h.start_time.is_finite() || !h.last_successful_time.is_finite() {
        return Err("non-finite time in state buffer".into());
    }
    // What this layer writes and nothing else: a checksum is no signature, so a buffer can be
    // edited and re-signed, and the header must then hold what fmi2SetupExperiment accepts
    // (docs/reliability.md, F7).
    if bytes[10..12] != [0, 0] || bytes[30..32] != [0, 0] {
        return Err("reserved header bytes are not zero".into());
    }
    if h.flags & (FLAG_STOP | FLAG_TOL) != 0 && h.flags & FLAG_SETUP == 0 {
        return Err("a stop time or tolerance without an experiment set up".into());
    }
    if h.flags & FLAG_SETUP == 0 && h.start_time.to_bits() != 0 {
        return Err("a start time without an experiment set up".into());
    }
    match h.flags & FLAG_STOP != 0 {
        true if !(h.stop_time.is_finite() && h.stop_time >= h.start_time) => {
            return Err(format!(
                "stop time {} before the start time {} or not finite",
                h.stop_time, h.start_time
            ));
        }
        false if h.stop_time.to_bits() != 0 => {
            return Err("a stop time without its flag".into());
        }
        _ => {}
    }
    match h.flags & FLAG_TOL != 0 {
        true if !(h.tolerance.is_finite() && h.tolerance >= 0.0) => {
            return Err(format!("tolerance {} is not finite and >= 0", h.tolerance));
        }
        false if h.tolerance.to_bits() != 0 => {
            return Err("a tolerance without its flag".into());
        }
        _ => {}
    }
    Ok((h, &bytes[HEADER_LEN..body]))
}

/// Little-endian writer for model payloads.
pub struct Writer<'a>(pub &'a mut Vec<u8>);

impl Writer<'_> {
    pub fn f64(&mut self, x: f64) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    pub fn f64s(&mut self, xs: &[f64]) -> &mut Self {
        for x in xs {
            self.f64(*x);
        }
        self
    }
    pub fn i32(&mut self, x: i32) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    pub fn u32(&mut self, x: u32) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    pub fn u64(&mut self, x: u64) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    pub fn bool(&mut self, b: bool) -> &mut Self {
        self.0.push(b as u8);
        self
    }
    /// Length-prefixed (u32) UTF-8.
    pub fn str(&mut self, s: &str) -> &mut Self {
        self.u32(s.len() as u32);
        self.0.extend_from_slice(s.as_bytes());
        self
    }
    /// Length-prefixed (u64) opaque bytes, e.g. a model library's own snapshot.
    pub fn bytes(&mut self, b: &[u8]) -> &mut Self {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
        self
    }
}

/// Little-endian reader for model payloads; every method fails cleanly on short input.
pub struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, pos: 0 }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .pos
            .checked_add(n)
            .filter(|e| *e <= self.bytes.len())
            .ok_or_else(|| format!("model state truncated at byte {}", self.pos))?;
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or_default(),
        ))
    }
    pub fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().unwrap_or_default(),
        ))
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().unwrap_or_default(),
        ))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().unwrap_or_default(),
        ))
    }
    pub fn bool(&mut self) -> Result<bool, String> {
        match self.take(1)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!("invalid boolean byte {b} in model state")),
        }
    }
    pub fn str(&mut self) -> Result<&'a str, String> {
        let n = self.u32()? as usize;
        std::str::from_utf8(self.take(n)?).map_err(|_| "invalid UTF-8 in model state".to_string())
    }
    /// Bytes written by [`Writer::bytes`].
    pub fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = usize::try_from(self.u64()?)
            .map_err(|_| "byte-blob length does not fit in memory".to_string())?;
        self.take(n)
    }
    /// Fail unless every byte was consumed.
    pub fn finish(&self) -> Result<(), String> {
        if self.pos == self.bytes.len() {
            Ok(())
        } else {
            Err(format!(
                "{} unexpected trailing bytes in model state",
                self.bytes.len() - self.pos
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<u8> {
        let h = Header {
            machine: 3,
            flags: FLAG_SETUP | FLAG_STOP,
            time: 1.5,
            start_time: 0.0,
            stop_time: 10.0,
            tolerance: 0.0,
            last_successful_time: 1.5,
        };
        let mut out = Vec::new();
        encode(&mut out, &[7; 16], &h, |o| o.extend_from_slice(b"payload"));
        out
    }

    #[test]
    fn payload_helpers_round_trip_and_reject_truncation() {
        let mut out = Vec::new();
        Writer(&mut out).f64(1.5).bytes(b"blob").str("s").bool(true);
        let mut r = Reader::new(&out);
        assert_eq!(r.f64().unwrap(), 1.5);
        assert_eq!(r.bytes().unwrap(), b"blob");
        assert_eq!(r.str().unwrap(), "s");
        assert!(r.bool().unwrap());
        r.finish().unwrap();
        let mut short = Reader::new(&out[..12]);
        short.f64().unwrap();
        assert!(
            short.bytes().is_err(),
            "a blob longer than the buffer is refused"
        );
    }

    #[test]
    fn round_trip_and_layout() {
        let b = sample();
        assert_eq!(b.len(), HEADER_LEN + 7 + CHECKSUM_LEN);
        let (h, p) = decode(&b, &[7; 16]).unwrap();
        assert_eq!(p, b"payload");
        assert_eq!(h.time, 1.5);
        assert_eq!(&b[0..8], b"FMI2STAT");
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_rejected() {
        let b = sample();
        for n in 0..b.len() {
            assert!(decode(&b[..n], &[7; 16]).is_err(), "truncated to {n}");
        }
        for i in 0..b.len() {
            let mut c = b.clone();
            c[i] ^= 0x40;
            assert!(decode(&c, &[7; 16]).is_err(), "flipped byte {i}");
        }
        assert!(decode(&b, &[8; 16]).unwrap_err().contains("GUID"));
    }

    /// Re-sign after an edit, as a master that edits a buffer could.
    fn resigned(mut b: Vec<u8>, edit: impl FnOnce(&mut [u8])) -> Vec<u8> {
        edit(&mut b);
        let body = b.len() - CHECKSUM_LEN;
        let digest = Sha256::digest(&b[..body]);
        b[body..].copy_from_slice(&digest);
        b
    }

    #[test]
    fn a_resigned_header_must_hold_what_setup_experiment_accepts() {
        let b = sample();
        assert!(decode(&resigned(b.clone(), |_| {}), &[7; 16]).is_ok());
        let f64_at =
            |o: usize, x: f64| move |b: &mut [u8]| b[o..o + 8].copy_from_slice(&x.to_le_bytes());
        // An edit of the header bytes, and the phrase the refusal must contain.
        type Case = (Box<dyn FnOnce(&mut [u8])>, &'static str);
        let cases: Vec<Case> = vec![
            (Box::new(f64_at(48, f64::NAN)), "stop time"),
            (Box::new(f64_at(48, -1.0)), "stop time"),
            (
                Box::new(|b: &mut [u8]| b[29] = FLAG_STOP),
                "without an experiment",
            ),
            (Box::new(|b: &mut [u8]| b[29] = 0), "without its flag"),
            (Box::new(f64_at(56, 1e-6)), "tolerance without its flag"),
            (Box::new(|b: &mut [u8]| b[11] = 1), "reserved"),
            (Box::new(|b: &mut [u8]| b[31] = 1), "reserved"),
        ];
        for (edit, why) in cases {
            let e = decode(&resigned(b.clone(), edit), &[7; 16]).unwrap_err();
            assert!(e.contains(why), "{why}: {e}");
        }
    }
}
