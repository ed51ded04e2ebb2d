//! Thread CPU time of measuring the benchmark image (`benches/vision.rs`), for a machine
//! whose cores are shared: wall-clock medians then mostly measure the share of the CPU one
//! gets, CPU time much less so. Linux only (reads /proc/thread-self/schedstat); ignored by
//! default: `cargo test --release --test vision_speed -- --ignored --nocapture`.
mod vision_support;

use preshape::vision::{Measurements, VisionParams};
use vision_support::{prism_image, Prism};

/// Nanoseconds this thread has run on a CPU.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

#[test]
#[ignore = "timing, run by hand"]
fn measurements_cpu_time() {
    let Some(_) = cpu_ns() else { return };
    let p = VisionParams::default();
    let img = prism_image(Prism::Square, 0.3, 1.0, [0.0, 0.0], 1);
    let mut t = Vec::new();
    for i in 0..260 {
        let t0 = cpu_ns().unwrap();
        std::hint::black_box(Measurements::new(std::hint::black_box(&img), &p).unwrap());
        if i >= 20 {
            t.push(cpu_ns().unwrap() - t0);
        }
    }
    t.sort_unstable();
    println!("measurements_128x128 CPU time: median {:.3} ms over {} runs", t[t.len() / 2] as f64 * 1e-6, t.len());
}
