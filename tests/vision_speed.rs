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
    for _ in 0..20 {
        std::hint::black_box(Measurements::new(&img, &p).unwrap());
    }
    // The kernel updates a running thread's CPU time at scheduler ticks (a few ms), so time
    // a long batch rather than each run: five batches of 300, the median batch mean.
    let mut means: Vec<f64> = (0..5)
        .map(|_| {
            let t0 = cpu_ns().unwrap();
            for _ in 0..300 {
                std::hint::black_box(Measurements::new(std::hint::black_box(&img), &p).unwrap());
            }
            (cpu_ns().unwrap() - t0) as f64 / 300.0
        })
        .collect();
    means.sort_by(f64::total_cmp);
    println!("measurements_128x128 CPU time per image: {:.3} ms (median of 5 batches of 300)", means[2] * 1e-6);
}
