//! The call-sequence fuzzer: programs of FMI calls ([`ops`]) decoded from bytes, run against
//! both FMU binaries by [`world::World`], which checks the documented behaviour
//! ([`oracle`]) after every call — through their FMI 2.0 or their FMI 3.0 ABI
//! ([`Options::std`]), either pair ([`Options::fmus`]): the octorotor FMUs, or the generated
//! FMUs of a system file.

pub mod ops;
pub mod oracle;
pub mod world;

pub use ops::{Options, Std, decode};
pub use world::{Harness, Stats, World};

/// Decode and run one program; panics on the first invariant violation.
pub fn run_bytes(data: &[u8], options: &Options) -> Stats {
    let ops = decode(data, options);
    let mut world = World::with_std(Harness::global_for(options.fmus), options.std);
    world.run(&ops);
    std::mem::take(&mut world.stats)
}
