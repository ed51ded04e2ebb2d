//! How a protocol reports its progress: a trait the caller implements. The library never
//! draws anything itself; the binary shows a bar on the terminal (`src/cli/progress.rs`).

/// Receives a protocol's progress: one phase at a time, each of a known length.
pub trait Progress {
    /// A phase named `label` of `len` steps begins, `done` of them already done (a resume).
    fn start(&self, label: &str, len: u64, done: u64);
    /// One more step of the current phase is done.
    fn step(&self);
    /// The current phase is over.
    fn finish(&self);
}

/// Progress that nobody watches.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn start(&self, _label: &str, _len: u64, _done: u64) {}
    fn step(&self) {}
    fn finish(&self) {}
}
