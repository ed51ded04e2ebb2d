//! The experiments end to end through the real binary: files, schema, resume.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_preshape"))
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("preshape-e2e-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str]) -> String {
    let out = bin().args(args).arg("--quiet").output().expect("binary runs");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

const FIGURE_KEYS: [&str; 11] = [
    "n",
    "good_rate",
    "mu0_median",
    "mu0_mean",
    "probes_mean",
    "probes_median",
    "long_rate",
    "single_probe_rate",
    "held_rate",
    "by_object",
    "mu0_infinite_rate",
];

#[test]
fn short_compare_writes_every_file_with_the_documented_schema() {
    let out = out_dir("compare");
    run(&["compare", "--train", "6", "--test", "3", "--seed", "5", "--out", out.to_str().unwrap()]);
    for f in [
        "episodes.jsonl",
        "summary.json",
        "histograms.csv",
        "histograms.png",
        "learning_curve.csv",
        "learning_curve.png",
        "features.png",
        "learner.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let eps = lines(&out.join("episodes.jsonl"));
    assert_eq!(eps.len(), 6 + 3 * 4);
    let keys = [
        "condition",
        "episode",
        "seed",
        "object",
        "fingers",
        "initial_azimuth_deg",
        "final_azimuth_deg",
        "probes",
        "mu0",
        "mu0_infinite",
        "converged",
        "held",
        "object_shift_mm",
        "cued",
        "feature_id",
        "prediction_error_deg",
        "timing_ms",
    ];
    for e in &eps {
        for k in keys {
            assert!(e.get(k).is_some(), "episode lacks {k}: {e}");
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for cond in ["haptic2", "haptic3", "cued", "oracle", "online"] {
        let f = &summary["conditions"][cond];
        for k in FIGURE_KEYS {
            assert!(f.get(k).is_some(), "{cond} lacks {k}");
        }
    }
    assert_eq!(summary["conditions"]["oracle"]["n"], 3);
    for k in ["wall_s", "episodes_per_s", "render_ms", "vision_ms", "learn_ms", "physics_ms"] {
        assert!(summary["timing"][k].as_f64().is_some(), "timing lacks {k}");
    }
    assert!(summary["learner"]["features2"].as_u64().is_some());
    let csv = std::fs::read_to_string(out.join("histograms.csv")).unwrap();
    assert!(csv.starts_with("condition,metric,bin_lo,bin_hi,count\n"));
    // Four conditions × (20 probe bins + 21 μ0 bins), counts summing to the test objects.
    assert_eq!(csv.lines().count(), 1 + 4 * 41);
    let probes_total: u64 = csv
        .lines()
        .filter(|l| l.starts_with("cued,probes,"))
        .map(|l| l.rsplit(',').next().unwrap().parse::<u64>().unwrap())
        .sum();
    assert_eq!(probes_total, 3);
    let _ = std::fs::remove_dir_all(&out);
}

fn without_timing(mut v: Vec<serde_json::Value>) -> Vec<serde_json::Value> {
    for e in &mut v {
        e.as_object_mut().unwrap().remove("timing_ms");
    }
    v
}

#[test]
fn a_killed_learn_run_resumes_to_the_uninterrupted_result() {
    let n = "14";
    let full = out_dir("learn-full");
    run(&["learn", "--episodes", n, "--seed", "3", "--out", full.to_str().unwrap()]);

    let part = out_dir("learn-part");
    let mut child = bin()
        .args(["learn", "--episodes", n, "--seed", "3", "--quiet", "--out", part.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it once a few episodes are logged (or whenever it ends on its own).
    let log = part.join("episodes.jsonl");
    for _ in 0..600 {
        let logged = std::fs::read_to_string(&log).map(|t| t.lines().count()).unwrap_or(0);
        if logged >= 5 || child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    run(&["learn", "--episodes", n, "--seed", "3", "--resume", "--out", part.to_str().unwrap()]);

    assert_eq!(without_timing(lines(&full.join("episodes.jsonl"))), without_timing(lines(&log)));
    let learner = |d: &Path| {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("learner.json")).unwrap()).unwrap();
        v["learner"].clone()
    };
    assert_eq!(learner(&full), learner(&part));
    let _ = std::fs::remove_dir_all(&full);
    let _ = std::fs::remove_dir_all(&part);
}

#[test]
fn resume_with_another_seed_is_bad_input() {
    let out = out_dir("learn-seed");
    run(&["learn", "--episodes", "2", "--seed", "1", "--out", out.to_str().unwrap()]);
    let res = bin()
        .args(["learn", "--episodes", "4", "--seed", "2", "--resume", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(res.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&res.stderr).contains("--seed 1"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let (a, b) = (out_dir("threads-1"), out_dir("threads-2"));
    for (dir, threads) in [(&a, "1"), (&b, "2")] {
        run(&[
            "compare",
            "--train",
            "4",
            "--test",
            "4",
            "--seed",
            "8",
            "--threads",
            threads,
            "--out",
            dir.to_str().unwrap(),
        ]);
    }
    let (ea, eb) = (without_timing(lines(&a.join("episodes.jsonl"))), without_timing(lines(&b.join("episodes.jsonl"))));
    assert_eq!(ea.len(), 4 + 4 * 4);
    assert_eq!(ea, eb);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}
