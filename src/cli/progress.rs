//! Progress bars on stderr, with ETA; hidden with `--quiet` or when stderr is not a terminal.

use std::cell::RefCell;
use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use preshape::experiment::Progress;

/// A terminal progress bar per phase of a protocol.
pub struct Bars {
    shown: bool,
    bar: RefCell<ProgressBar>,
}

impl Bars {
    /// Bars that show unless `quiet` or stderr is not a terminal.
    pub fn new(quiet: bool) -> Self {
        Self { shown: !quiet && std::io::stderr().is_terminal(), bar: RefCell::new(ProgressBar::hidden()) }
    }
}

impl Progress for Bars {
    fn start(&self, label: &str, len: u64, done: u64) {
        if !self.shown {
            return;
        }
        let pb = ProgressBar::new(len);
        let style = ProgressStyle::with_template("{prefix:>8} [{bar:32}] {pos}/{len} {per_sec} eta {eta} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        pb.set_style(style);
        pb.set_prefix(label.to_string());
        pb.set_position(done);
        *self.bar.borrow_mut() = pb;
    }

    fn step(&self) {
        self.bar.borrow().inc(1);
    }

    fn finish(&self) {
        self.bar.borrow().finish_and_clear();
    }
}
