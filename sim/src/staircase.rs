//! A stack of (value, time) pairs that keeps its top in memory and its bottom in an unnamed
//! temporary file: the settle-time bookkeeping of `metrics::Accumulator` in bounded memory,
//! however long its staircase grows (an estimate error that keeps decreasing on a channel
//! without a fault adds an entry per sample).

use std::fs::File;
use std::io::{Read as _, Seek as _, SeekFrom, Write as _};

/// Entries kept in memory at most (64 kB); half of them move to the file when it is full.
const CAP: usize = 4096;
const ENTRY: usize = 16;

#[derive(Debug, Default)]
pub(crate) struct SpillStack {
    top: Vec<(f64, f64)>,
    file: Option<File>,
    /// Entries in the file (the bottom of the stack).
    spilled: usize,
    /// The first I/O error (then the stack stops spilling and keeps everything in memory).
    failed: Option<String>,
}

impl Clone for SpillStack {
    /// A clone holds the whole stack in memory (clones are for tests).
    fn clone(&self) -> Self {
        let mut all = self.bottom(self.spilled).unwrap_or_default();
        all.extend_from_slice(&self.top);
        SpillStack {
            top: all,
            file: None,
            spilled: 0,
            failed: self.failed.clone(),
        }
    }
}

fn encode(entries: &[(f64, f64)]) -> Vec<u8> {
    entries
        .iter()
        .flat_map(|(a, b)| a.to_le_bytes().into_iter().chain(b.to_le_bytes()))
        .collect()
}

fn decode(bytes: &[u8]) -> Vec<(f64, f64)> {
    bytes
        .chunks_exact(ENTRY)
        .map(|c| {
            let f = |r: &[u8]| f64::from_le_bytes(r.try_into().expect("8 bytes"));
            (f(&c[..8]), f(&c[8..]))
        })
        .collect()
}

impl SpillStack {
    pub(crate) fn len(&self) -> usize {
        self.top.len() + self.spilled
    }

    /// Entries held in memory.
    pub(crate) fn in_memory(&self) -> usize {
        self.top.len()
    }

    /// The first I/O error met, if any.
    pub(crate) fn error(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    #[inline]
    pub(crate) fn push(&mut self, entry: (f64, f64)) {
        self.top.push(entry);
        if self.top.len() >= CAP && self.failed.is_none() {
            self.spill_half();
        }
    }

    #[cold]
    fn spill_half(&mut self) {
        if let Err(e) = self.spill(CAP / 2) {
            self.failed = Some(format!("the settle-time staircase's temporary file: {e}"));
        }
    }

    fn spill(&mut self, n: usize) -> std::io::Result<()> {
        if self.file.is_none() {
            self.file = Some(tempfile::tempfile()?);
        }
        let file = self.file.as_mut().expect("just created");
        file.seek(SeekFrom::Start((self.spilled * ENTRY) as u64))?;
        file.write_all(&encode(&self.top[..n]))?;
        self.top.drain(..n);
        self.spilled += n;
        Ok(())
    }

    /// The `n` entries just below the memory part (the top of the file), bottom first.
    fn bottom(&self, n: usize) -> std::io::Result<Vec<(f64, f64)>> {
        let Some(mut file) = self.file.as_ref() else {
            return Ok(Vec::new());
        };
        let n = n.min(self.spilled);
        file.seek(SeekFrom::Start(((self.spilled - n) * ENTRY) as u64))?;
        let mut bytes = vec![0u8; n * ENTRY];
        file.read_exact(&mut bytes)?;
        Ok(decode(&bytes))
    }

    /// Brings entries back from the file when the memory part is empty (the per-sample path
    /// is this one test, inlined).
    #[inline]
    fn refill(&mut self) {
        if self.top.is_empty() && self.spilled > 0 {
            self.refill_from_file();
        }
    }

    #[cold]
    fn refill_from_file(&mut self) {
        match self.bottom(CAP / 2) {
            Ok(entries) => {
                self.spilled -= entries.len();
                self.top = entries;
            }
            Err(e) => {
                self.failed = Some(format!("the settle-time staircase's temporary file: {e}"));
                self.spilled = 0;
            }
        }
    }

    #[inline]
    pub(crate) fn last(&mut self) -> Option<(f64, f64)> {
        self.refill();
        self.top.last().copied()
    }

    #[inline]
    pub(crate) fn pop(&mut self) -> Option<(f64, f64)> {
        self.refill();
        self.top.pop()
    }

    /// The newest entry (from the top down) for which `wanted` holds.
    pub(crate) fn find_from_top(&self, wanted: impl Fn(&(f64, f64)) -> bool) -> Option<(f64, f64)> {
        if let Some(e) = self.top.iter().rev().find(|e| wanted(e)) {
            return Some(*e);
        }
        let mut left = self.spilled;
        while left > 0 {
            let n = left.min(CAP);
            let Ok(block) = self.bottom_range(left - n, n) else {
                return None;
            };
            if let Some(e) = block.iter().rev().find(|e| wanted(e)) {
                return Some(*e);
            }
            left -= n;
        }
        None
    }

    fn bottom_range(&self, from: usize, n: usize) -> std::io::Result<Vec<(f64, f64)>> {
        let Some(mut file) = self.file.as_ref() else {
            return Ok(Vec::new());
        };
        file.seek(SeekFrom::Start((from * ENTRY) as u64))?;
        let mut bytes = vec![0u8; n * ENTRY];
        file.read_exact(&mut bytes)?;
        Ok(decode(&bytes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a plain Vec: pushes and pops across many spills and refills.
    #[test]
    fn the_spilled_stack_behaves_as_a_vec() {
        let mut stack = SpillStack::default();
        let mut vec: Vec<(f64, f64)> = Vec::new();
        let mut state = 9u64;
        for i in 0..100_000 {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
            // Mostly pushes, bursts of pops.
            if (state >> 51) == 0 {
                for _ in 0..(state >> 20) % 6000 {
                    assert_eq!(stack.pop(), vec.pop());
                }
            } else {
                stack.push((i as f64, -(i as f64)));
                vec.push((i as f64, -(i as f64)));
            }
            assert_eq!(stack.len(), vec.len());
            assert!(stack.in_memory() <= CAP);
        }
        assert!(stack.spilled > 0, "never spilled");
        let probe = vec[vec.len() / 3].0;
        assert_eq!(
            stack.find_from_top(|e| e.0 <= probe),
            vec.iter().rev().find(|e| e.0 <= probe).copied()
        );
        assert_eq!(stack.find_from_top(|e| e.0 < -1.0), None);
        assert!(stack.error().is_none());
        let clone = stack.clone();
        assert_eq!(clone.top, vec);
    }
}
