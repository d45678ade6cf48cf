//! A pointer-free, versioned byte format for saving and restoring states.
//!
//! Plain little-endian numbers behind a 4-byte tag and a format version, so a state saved by one
//! process restores in another (the FMUs' serialised FMUstate is built from these bytes).

/// Writes numbers in order.
#[cfg(feature = "std")]
#[derive(Debug, Default)]
pub struct Writer {
    bytes: Vec<u8>,
}

#[cfg(feature = "std")]
impl Writer {
    /// Starts a snapshot with a tag naming its owner and the owner's format version.
    pub fn new(tag: [u8; 4], version: u32) -> Self {
        let mut w = Self {
            bytes: Vec::with_capacity(1024),
        };
        w.bytes.extend_from_slice(&tag);
        w.u32(version);
        w
    }

    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    pub fn f64s(&mut self, values: &[f64]) {
        for &v in values {
            self.f64(v);
        }
    }

    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }

    pub fn bool(&mut self, v: bool) {
        self.bytes.push(u8::from(v));
    }

    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

/// Why a snapshot could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SnapshotError {
    #[error("state snapshot has tag {found:?}, expected {expected:?}")]
    WrongTag { expected: [u8; 4], found: [u8; 4] },
    #[error("state snapshot format version {found}, this build reads version {expected}")]
    WrongVersion { expected: u32, found: u32 },
    #[error("state snapshot is truncated (needed {needed} more bytes at offset {offset})")]
    Truncated { offset: usize, needed: usize },
    #[error("state snapshot has {0} trailing bytes")]
    Trailing(usize),
    #[error("state snapshot holds an invalid value: {0}")]
    Invalid(&'static str),
}

/// Reads numbers back in the order they were written.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    offset: usize,
}

impl<'a> Reader<'a> {
    /// Checks the tag and version written by [`Writer::new`].
    pub fn new(bytes: &'a [u8], tag: [u8; 4], version: u32) -> Result<Self, SnapshotError> {
        let mut r = Self { bytes, offset: 0 };
        let found: [u8; 4] = r.take::<4>()?;
        if found != tag {
            return Err(SnapshotError::WrongTag {
                expected: tag,
                found,
            });
        }
        let found = r.u32()?;
        if found != version {
            return Err(SnapshotError::WrongVersion {
                expected: version,
                found,
            });
        }
        Ok(r)
    }

    fn take<const N: usize>(&mut self) -> Result<[u8; N], SnapshotError> {
        let end = self.offset + N;
        if end > self.bytes.len() {
            return Err(SnapshotError::Truncated {
                offset: self.offset,
                needed: end - self.bytes.len(),
            });
        }
        let mut out = [0u8; N];
        out.copy_from_slice(&self.bytes[self.offset..end]);
        self.offset = end;
        Ok(out)
    }

    pub fn f64(&mut self) -> Result<f64, SnapshotError> {
        Ok(f64::from_le_bytes(self.take::<8>()?))
    }

    pub fn f64s(&mut self, out: &mut [f64]) -> Result<(), SnapshotError> {
        for v in out.iter_mut() {
            *v = self.f64()?;
        }
        Ok(())
    }

    pub fn u64(&mut self) -> Result<u64, SnapshotError> {
        Ok(u64::from_le_bytes(self.take::<8>()?))
    }

    pub fn u32(&mut self) -> Result<u32, SnapshotError> {
        Ok(u32::from_le_bytes(self.take::<4>()?))
    }

    pub fn bool(&mut self) -> Result<bool, SnapshotError> {
        match self.take::<1>()?[0] {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(SnapshotError::Invalid("boolean byte is neither 0 nor 1")),
        }
    }

    /// Fails when bytes are left over: a snapshot of another layout must not half-restore.
    pub fn finish(self) -> Result<(), SnapshotError> {
        match self.bytes.len() - self.offset {
            0 => Ok(()),
            n => Err(SnapshotError::Trailing(n)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_corruption_is_detected() {
        let mut w = Writer::new(*b"TEST", 3);
        w.f64(1.5);
        w.u64(7);
        w.bool(true);
        let bytes = w.finish();
        let mut r = Reader::new(&bytes, *b"TEST", 3).unwrap();
        assert_eq!(r.f64().unwrap(), 1.5);
        assert_eq!(r.u64().unwrap(), 7);
        assert!(r.bool().unwrap());
        r.finish().unwrap();
        assert!(matches!(
            Reader::new(&bytes, *b"TSET", 3),
            Err(SnapshotError::WrongTag { .. })
        ));
        assert!(matches!(
            Reader::new(&bytes, *b"TEST", 4),
            Err(SnapshotError::WrongVersion { .. })
        ));
        let mut r = Reader::new(&bytes[..bytes.len() - 2], *b"TEST", 3).unwrap();
        r.f64().unwrap();
        assert!(matches!(r.u64(), Err(SnapshotError::Truncated { .. })));
    }
}
