//! Exact order statistics of a stream of numbers in bounded memory: values stay in memory up to
//! a limit, then go to an unnamed temporary file (8 bytes each), and a rank is selected from
//! the file by radix selection — four passes over it, each a histogram of the next 16 bits of
//! the values' total-order keys (512 kB). The result is the value `sort_by(f64::total_cmp)`
//! would put at that rank, bit for bit, so a sweep's summary is the same at any size.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read as _, Seek as _, SeekFrom, Write as _};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// Values kept in memory before spilling (512 kB).
pub const MEMORY_LIMIT: usize = 1 << 16;

/// A key whose unsigned order is `f64::total_cmp`'s order.
fn key(v: f64) -> u64 {
    let bits = v.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

fn value(key: u64) -> f64 {
    if key >> 63 == 1 {
        f64::from_bits(key & !(1 << 63))
    } else {
        f64::from_bits(!key)
    }
}

/// A multiset of numbers whose order statistics are asked for once, at the end.
pub struct Values {
    memory: Vec<f64>,
    limit: usize,
    /// Where the temporary file goes (beside the output, not a possibly small /tmp).
    dir: PathBuf,
    spill: Option<BufWriter<File>>,
    spilled: usize,
}

impl Values {
    /// Spills past [`MEMORY_LIMIT`] values into an unnamed file in `dir`.
    pub fn new(dir: &Path) -> Self {
        Self::with_limit(dir, MEMORY_LIMIT)
    }

    pub fn with_limit(dir: &Path, limit: usize) -> Self {
        Values {
            memory: Vec::new(),
            limit: limit.max(1),
            dir: dir.to_path_buf(),
            spill: None,
            spilled: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.memory.len() + self.spilled
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether the values went to the file.
    pub fn spilled(&self) -> bool {
        self.spill.is_some()
    }

    pub fn push(&mut self, v: f64) -> Result<()> {
        self.memory.push(v);
        if self.memory.len() >= self.limit {
            self.flush_memory()?;
        }
        Ok(())
    }

    fn flush_memory(&mut self) -> Result<()> {
        if self.spill.is_none() {
            let file = tempfile::tempfile_in(&self.dir)
                .with_context(|| format!("creating a temporary file in {}", self.dir.display()))?;
            self.spill = Some(BufWriter::with_capacity(1 << 16, file));
        }
        let out = self.spill.as_mut().expect("just created");
        self.spilled += self.memory.len();
        for v in self.memory.drain(..) {
            out.write_all(&key(v).to_le_bytes())
                .context("writing the summary's temporary file")?;
        }
        Ok(())
    }

    /// The values at `ranks` (0-based) of the ascending `total_cmp` order; every rank < len.
    pub fn select(&mut self, ranks: &[usize]) -> Result<Vec<f64>> {
        debug_assert!(ranks.iter().all(|&r| r < self.len()));
        if self.spill.is_none() {
            self.memory.sort_by(f64::total_cmp);
            return Ok(ranks.iter().map(|&r| self.memory[r]).collect());
        }
        self.flush_memory()?;
        let writer = self.spill.take().expect("spilled");
        let mut file = writer
            .into_inner()
            .map_err(|e| e.into_error())
            .context("writing the summary's temporary file")?;
        let result = select_from_file(&mut file, ranks);
        self.spill = Some(BufWriter::new(file));
        result
    }
}

/// Radix selection over the keys in `file`: per rank, the key's 16-bit digits from the top,
/// one pass each, counting only the keys that share the digits found so far.
fn select_from_file(file: &mut File, ranks: &[usize]) -> Result<Vec<f64>> {
    // (prefix found so far, rank left within it)
    let mut state: Vec<(u64, usize)> = ranks.iter().map(|&r| (0, r)).collect();
    let mut histogram = vec![[0usize; 1 << 16]; ranks.len()];
    for pass in 0..4u32 {
        let shift = 48 - 16 * pass;
        histogram.iter_mut().for_each(|h| h.fill(0));
        file.seek(SeekFrom::Start(0))?;
        let mut reader = BufReader::with_capacity(1 << 16, &mut *file);
        let mut bytes = [0u8; 8];
        loop {
            match reader.read_exact(&mut bytes) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => break,
                Err(e) => return Err(e).context("reading the summary's temporary file"),
            }
            let k = u64::from_le_bytes(bytes);
            for (h, &(prefix, _)) in histogram.iter_mut().zip(&state) {
                // The digits above this pass's must match the prefix found so far.
                if pass == 0 || k >> (shift + 16) == prefix {
                    h[((k >> shift) & 0xFFFF) as usize] += 1;
                }
            }
        }
        for (h, (prefix, left)) in histogram.iter().zip(state.iter_mut()) {
            let mut digit = 0;
            while *left >= h[digit] {
                *left -= h[digit];
                digit += 1;
            }
            *prefix = (*prefix << 16) | digit as u64;
        }
    }
    Ok(state.into_iter().map(|(k, _)| value(k)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted_at(values: &[f64], ranks: &[usize]) -> Vec<u64> {
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        ranks.iter().map(|&r| v[r].to_bits()).collect()
    }

    #[test]
    fn keys_order_as_total_cmp_and_round_trip() {
        let mut v = vec![
            -f64::INFINITY,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            5e-324,
            1.0,
            1e300,
            f64::INFINITY,
        ];
        for pair in v.windows(2) {
            assert!(key(pair[0]) < key(pair[1]), "{pair:?}");
        }
        v.iter_mut()
            .for_each(|x| assert_eq!(value(key(*x)).to_bits(), x.to_bits()));
    }

    #[test]
    fn spilled_selection_equals_the_sorted_value_bit_for_bit() {
        let dir = tempfile::tempdir().unwrap();
        let mut state = 1u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            state
        };
        for n in [1usize, 2, 3, 17, 1000, 4097] {
            let data: Vec<f64> = (0..n)
                .map(|i| match next() % 7 {
                    0 => f64::INFINITY,
                    1 => 0.0,
                    2 => -0.0,
                    3 => (i % 5) as f64, // duplicates
                    _ => f64::from_bits(next() >> 2) * 1e-300,
                })
                .collect();
            let ranks = [0, n / 2, ((n - 1) as f64 * 0.9).round() as usize, n - 1];
            let mut memory = Values::with_limit(dir.path(), usize::MAX);
            let mut spilled = Values::with_limit(dir.path(), 64);
            for &x in &data {
                memory.push(x).unwrap();
                spilled.push(x).unwrap();
            }
            assert!(!memory.spilled());
            assert_eq!(spilled.spilled(), n >= 64);
            assert_eq!(spilled.len(), n);
            let want = sorted_at(&data, &ranks);
            let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
            assert_eq!(bits(memory.select(&ranks).unwrap()), want, "n = {n}");
            assert_eq!(bits(spilled.select(&ranks).unwrap()), want, "n = {n}");
        }
        // The temporary files are unnamed: nothing is left in the directory.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
