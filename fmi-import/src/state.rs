//! FMU states on the master's side, the same in both standards: an [`FmuState`] is an opaque
//! token usable only with the instance that made it, and [`States`] is an instance's book of
//! the states it holds (freed with it at the latest).

use std::ffi::c_void;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{CallError, Error, Status};
use crate::logging::LogMessage;

/// Distinguishes instances, so a state cannot be handed to one that did not make it.
static NEXT_INSTANCE_ID: AtomicU64 = AtomicU64::new(1);

/// A saved FMU state (`fmi2FMUstate`, `fmi3FMUState`), usable only with the instance that
/// made it; freed with its instance at the latest.
#[derive(Debug)]
pub struct FmuState {
    ptr: *mut c_void,
    owner: u64,
}

// SAFETY: an opaque token; it is only ever dereferenced by the FMU, through the owning
// (non-Sync) instance.
unsafe impl Send for FmuState {}

impl FmuState {
    /// The FMU's pointer, for the instance that owns it.
    pub fn ptr(&self) -> *mut c_void {
        self.ptr
    }
}

/// The states one instance holds.
#[derive(Debug)]
pub struct States {
    id: u64,
    live: Vec<*mut c_void>,
}

// SAFETY: the pointers are tokens of states owned by the (non-Sync) instance holding this.
unsafe impl Send for States {}

impl Default for States {
    fn default() -> Self {
        States {
            id: NEXT_INSTANCE_ID.fetch_add(1, Ordering::Relaxed),
            live: Vec::new(),
        }
    }
}

impl States {
    /// A new instance's book: no states, an identity no other instance has.
    pub fn new() -> Self {
        Self::default()
    }

    /// `state` is a live state of this instance, or [`Error::ForeignState`].
    pub fn check(&self, state: &FmuState) -> Result<(), Error> {
        if state.owner == self.id && self.live.contains(&state.ptr) {
            Ok(())
        } else {
            Err(Error::ForeignState)
        }
    }

    /// Track a state `function` of instance `instance` just made; a NULL pointer with an OK
    /// status is the FMU's failure, reported as a [`CallError`] of that function.
    pub fn adopt(
        &mut self,
        p: *mut c_void,
        function: &'static str,
        instance: &str,
    ) -> Result<FmuState, Error> {
        if p.is_null() {
            let status = Status::Error;
            return Err(Error::Call(CallError {
                function,
                status,
                instance: instance.to_owned(),
                messages: vec![LogMessage {
                    status,
                    category: "fmi_import".into(),
                    instance: instance.to_owned(),
                    message: format!(
                        "{function} returned {} but no state",
                        Status::Ok.spelled_for(function)
                    ),
                }],
            }));
        }
        self.live.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
        })
    }

    /// The FMU replaced the object of `state` by `p` (FMI 2.0 overwrite of a state): track the
    /// new pointer.
    pub fn replace(&mut self, state: &mut FmuState, p: *mut c_void) {
        if p != state.ptr {
            for slot in &mut self.live {
                if *slot == state.ptr {
                    *slot = p;
                }
            }
            state.ptr = p;
        }
    }

    /// Stop tracking a checked state (about to be freed); its pointer.
    pub fn forget(&mut self, state: FmuState) -> *mut c_void {
        self.live.retain(|&p| p != state.ptr);
        state.ptr
    }

    /// Every state still held, no longer tracked (the instance frees them before itself).
    pub fn drain(&mut self) -> Vec<*mut c_void> {
        self.live.drain(..).collect()
    }

    /// How many states are held.
    pub fn len(&self) -> usize {
        self.live.len()
    }

    /// No state is held.
    pub fn is_empty(&self) -> bool {
        self.live.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_is_only_good_for_the_instance_that_made_it() {
        let (mut a, mut b) = (States::new(), States::new());
        let mut x = 1u8;
        let sa = a
            .adopt((&mut x as *mut u8).cast(), "fmi2GetFMUstate", "a")
            .unwrap();
        assert!(a.check(&sa).is_ok());
        assert!(matches!(b.check(&sa), Err(Error::ForeignState)));
        let err = b
            .adopt(core::ptr::null_mut(), "fmi3GetFMUState", "b")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("fmi3GetFMUState returned fmi3OK but no state"),
            "{err}"
        );
        let p = a.forget(sa);
        assert!(!p.is_null());
        assert!(a.is_empty());
    }
}
