//! The call-sequence fuzzer: programs of FMI calls ([`ops`]) decoded from bytes, run against
//! both FMU binaries by [`world::World`], which checks the documented behaviour
//! ([`oracle`]) after every call.

pub mod ops;
pub mod oracle;
pub mod world;

pub use ops::{Options, decode};
pub use world::{Harness, Stats, World};

/// Decode and run one program; panics on the first invariant violation.
pub fn run_bytes(data: &[u8], options: &Options) -> Stats {
    let ops = decode(data, options);
    let mut world = World::new(Harness::global());
    world.run(&ops);
    std::mem::take(&mut world.stats)
}
