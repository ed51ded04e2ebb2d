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
    run(&[
        "compare",
        "--train",
        "6",
        "--test",
        "3",
        "--seed",
        "5",
        "--set",
        "reach.train_objects=12",
        "--set",
        "reach.check_objects=4",
        "--out",
        out.to_str().unwrap(),
    ]);
    for f in [
        "episodes.jsonl",
        "summary.json",
        "histograms.csv",
        "histograms.png",
        "learning_curve.csv",
        "learning_curve.png",
        "features.png",
        "learner.json",
        "reach_model.json",
        "reach_report.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let eps = lines(&out.join("episodes.jsonl"));
    assert_eq!(eps.len(), 6 + 3 * 5);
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
        "world_steps",
        "timing_ms",
    ];
    for e in &eps {
        for k in keys {
            assert!(e.get(k).is_some(), "episode lacks {k}: {e}");
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for cond in ["haptic2", "haptic3", "cued", "cued_vision_reach", "oracle", "online"] {
        let f = &summary["conditions"][cond];
        for k in FIGURE_KEYS {
            assert!(f.get(k).is_some(), "{cond} lacks {k}");
        }
    }
    assert_eq!(summary["conditions"]["oracle"]["n"], 3);
    for k in ["wall_s", "episodes_per_s", "render_ms", "vision_ms", "learn_ms", "physics_ms"] {
        assert!(summary["timing"][k].as_f64().is_some(), "timing lacks {k}");
    }
    // Mean world steps per simulated grasp: the motions add up to the total.
    let steps = &summary["timing"]["world_steps"];
    let by_motion: f64 = ["preshape", "approach", "probe", "lift"].iter().map(|k| steps[k].as_f64().unwrap()).sum();
    let total = steps["total"].as_f64().unwrap();
    assert!(total > 100.0 && (by_motion - total).abs() < 1e-6 * total, "world steps {steps}");
    assert!(steps["physics_us_per_step"].as_f64().unwrap() > 0.0, "world steps {steps}");
    assert!(summary["learner"]["features2"].as_u64().is_some());
    let csv = std::fs::read_to_string(out.join("histograms.csv")).unwrap();
    assert!(csv.starts_with("condition,metric,bin_lo,bin_hi,count\n"));
    // Five conditions × (20 probe bins + 21 μ0 bins), counts summing to the test objects.
    assert_eq!(csv.lines().count(), 1 + 5 * 41);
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

/// The log's lines with their `timing_ms` object cut out, as bytes.
fn log_without_timing(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .map(|l| {
            let start = l.find("\"timing_ms\":{").expect("every record has timing_ms");
            let end = start + l[start..].find('}').unwrap() + 1;
            format!("{}{}", &l[..start], &l[end..])
        })
        .collect()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Episodes the checkpoint in `dir` covers (0 while there is none).
fn checkpointed(dir: &Path) -> u64 {
    std::fs::read_to_string(dir.join("learner.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["episodes_done"].as_u64())
        .unwrap_or(0)
}

/// Starts `learn` with `args` into `dir` and SIGKILLs it once `ready(dir)` holds.
fn learn_killed_when(args: &[&str], dir: &Path, ready: impl Fn(&Path) -> bool) {
    let mut child = bin()
        .args(["learn", "--quiet"])
        .args(args)
        .arg("--out")
        .arg(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    for _ in 0..6000 {
        if ready(dir) || child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = child.kill(); // SIGKILL
    let _ = child.wait();
}

#[test]
fn a_killed_learn_run_resumes_to_the_uninterrupted_result() {
    let args = ["--episodes", "14", "--seed", "3", "--checkpoint-every", "3"];
    let full = out_dir("learn-full");
    run(&[&["learn"][..], &args, &["--out", full.to_str().unwrap()]].concat());

    let part = out_dir("learn-part");
    learn_killed_when(&args, &part, |d| checkpointed(d) >= 3);
    let at_kill = checkpointed(&part);
    assert!(at_kill >= 3, "killed before the first checkpoint");
    run(&[&["learn"][..], &args, &["--resume", "--out", part.to_str().unwrap()]].concat());

    assert_eq!(log_without_timing(&full.join("episodes.jsonl")), log_without_timing(&part.join("episodes.jsonl")));
    assert_eq!(json(&full.join("learner.json"))["learner"], json(&part.join("learner.json"))["learner"]);
    // The resumed process's timing covers only the episodes it ran.
    assert_eq!(json(&part.join("summary.json"))["timing"]["episodes"].as_u64(), Some(14 - at_kill));
    assert_eq!(json(&full.join("summary.json"))["timing"]["episodes"].as_u64(), Some(14));

    // A resume to the same length runs nothing and changes nothing.
    run(&[&["learn"][..], &args, &["--resume", "--out", part.to_str().unwrap()]].concat());
    assert_eq!(log_without_timing(&full.join("episodes.jsonl")), log_without_timing(&part.join("episodes.jsonl")));
    assert_eq!(json(&part.join("summary.json"))["timing"]["episodes"].as_u64(), Some(0));
    let _ = std::fs::remove_dir_all(&full);
    let _ = std::fs::remove_dir_all(&part);
}

#[test]
fn a_killed_fresh_run_into_an_old_folder_does_not_poison_the_resume() {
    let reference = out_dir("fresh-ref");
    run(&["learn", "--episodes", "8", "--seed", "4", "--out", reference.to_str().unwrap()]);
    let dir = out_dir("fresh-old");
    // An old, complete run of another length in the folder…
    run(&["learn", "--episodes", "3", "--seed", "4", "--out", dir.to_str().unwrap()]);
    // …then a fresh run into it, killed after it logged episodes but before any checkpoint of them.
    let log = dir.join("episodes.jsonl");
    learn_killed_when(&["--episodes", "8", "--seed", "4", "--checkpoint-every", "1000"], &dir, |_| {
        std::fs::read_to_string(&log).is_ok_and(|t| t.lines().count() >= 4)
    });
    assert_eq!(checkpointed(&dir), 0, "the fresh run's checkpoint of nothing replaces the old state");
    run(&["learn", "--episodes", "8", "--seed", "4", "--resume", "--out", dir.to_str().unwrap()]);
    assert_eq!(log_without_timing(&reference.join("episodes.jsonl")), log_without_timing(&log));
    let _ = std::fs::remove_dir_all(&reference);
    let _ = std::fs::remove_dir_all(&dir);
}

fn resume_err(dir: &Path, args: &[&str]) -> String {
    let res = bin().args(["learn", "--resume", "--quiet", "--out"]).arg(dir).args(args).output().unwrap();
    assert_eq!(res.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&res.stderr));
    String::from_utf8_lossy(&res.stderr).into_owned()
}

#[test]
fn resume_under_another_identity_or_a_shorter_run_is_bad_input() {
    let out = out_dir("learn-identity");
    run(&["learn", "--episodes", "3", "--seed", "1", "--out", out.to_str().unwrap()]);
    let err = resume_err(&out, &["--episodes", "4", "--seed", "2"]);
    assert!(err.contains("--seed 1, not 2"), "{err}");
    let err = resume_err(&out, &["--episodes", "4", "--seed", "1", "--set", "render.noise_sigma=0.03"]);
    assert!(err.contains("another scene") && err.contains("render.noise_sigma = 0.02 there, 0.03 now"), "{err}");
    let piater = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/piater2001.toml");
    let err = resume_err(&out, &["--episodes", "4", "--seed", "1", "--scene", piater]);
    assert!(err.contains("\"default\" there, \"piater2001\" now") && err.contains("objects.mix.cylinder"), "{err}");
    let urdf = std::env::temp_dir().join(format!("preshape-e2e-{}-other.urdf", std::process::id()));
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/stanford_jpl_hand.urdf")).unwrap();
    std::fs::write(&urdf, text.replacen("<mass value=\"0.3\"/>", "<mass value=\"0.31\"/>", 1)).unwrap();
    let err = resume_err(&out, &["--episodes", "4", "--seed", "1", "--urdf", urdf.to_str().unwrap()]);
    assert!(err.contains("another hand model"), "{err}");
    let err = resume_err(&out, &["--episodes", "2", "--seed", "1"]);
    assert!(err.contains("already holds 3 episodes") && err.contains("shrink"), "{err}");

    // A log cut below its checkpoint, or edited, is no interrupted run: refused, not replayed.
    let log = out.join("episodes.jsonl");
    let text = std::fs::read_to_string(&log).unwrap();
    let first_two: String = text.lines().take(2).map(|l| format!("{l}\n")).collect();
    std::fs::write(&log, &first_two).unwrap();
    let err = resume_err(&out, &["--episodes", "4", "--seed", "1"]);
    assert!(
        err.contains("episodes.jsonl") && err.contains("holds 2 complete episodes") && err.contains("covers 3"),
        "{err}"
    );
    std::fs::write(&log, text.replacen("\"seed\":1", "\"seed\":1 ", 1)).unwrap();
    let err = resume_err(&out, &["--episodes", "4", "--seed", "1"]);
    assert!(err.contains("not those learner.json covers"), "{err}");
    // A damaged checkpoint.
    std::fs::write(&log, &text).unwrap();
    std::fs::write(out.join("learner.json"), "{\"version\": 3, \"seed\": ").unwrap();
    let err = resume_err(&out, &["--episodes", "4", "--seed", "1"]);
    assert!(err.contains("learner.json"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&urdf);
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
            "--set",
            "reach.train_objects=12",
            "--set",
            "reach.check_objects=4",
            "--out",
            dir.to_str().unwrap(),
        ]);
    }
    let (ea, eb) = (without_timing(lines(&a.join("episodes.jsonl"))), without_timing(lines(&b.join("episodes.jsonl"))));
    assert_eq!(ea.len(), 4 + 4 * 5);
    assert_eq!(ea, eb);
    let model = |d: &Path| std::fs::read(d.join("reach_model.json")).unwrap();
    assert_eq!(model(&a), model(&b), "the grasp-point classifier does not depend on the thread count");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn the_printed_scene_reproduces_the_run_it_describes() {
    // `preshape scene` with a scene file and overrides prints a complete scene; fed back as
    // --scene (with nothing else), it gives the very same episodes.
    let scene_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/piater2001.toml");
    let scene = scene_path.to_str().unwrap();
    let sets = ["--set", "hand.fingertip_friction=0.3", "--set", "objects.height_mean=0.046"];
    let printed = run(&[&["scene", "--scene", scene][..], &sets[..]].concat());
    let dir = out_dir("scene-roundtrip");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("resolved.toml");
    std::fs::write(&file, &printed).unwrap();
    // Printing the printed scene again is a fixed point.
    assert_eq!(run(&["scene", "--scene", file.to_str().unwrap()]), printed);
    let (a, b) = (dir.join("direct"), dir.join("printed"));
    let common = ["haptic", "--episodes", "3", "--seed", "4"];
    run(&[&common[..], &["--scene", scene, "--out", a.to_str().unwrap()], &sets[..]].concat());
    run(&[&common[..], &["--scene", file.to_str().unwrap(), "--out", b.to_str().unwrap()]].concat());
    let (la, lb) = (log_without_timing(&a.join("episodes.jsonl")), log_without_timing(&b.join("episodes.jsonl")));
    assert_eq!(la.len(), 6);
    assert_eq!(la, lb);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_dissertation_literal_scene_runs_and_resumes() {
    // The learner by the dissertation's rules: a short on-line run, then a resume to more.
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/dissertation_literal.toml");
    let out = out_dir("dissertation-literal");
    let args = ["learn", "--scene", scene.to_str().unwrap(), "--seed", "2", "--out", out.to_str().unwrap()];
    run(&[&args[..], &["--episodes", "4"]].concat());
    run(&[&args[..], &["--episodes", "6", "--resume"]].concat());
    let recs = lines(&out.join("episodes.jsonl"));
    assert_eq!(recs.len(), 6);
    let state: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("learner.json")).unwrap()).unwrap();
    assert_eq!(state["learner"]["params"]["class_choice"], "expected_mu0_of_best");
    assert_eq!(state["episodes_done"], 6);
    let printed = run(&["scene", "--scene", scene.to_str().unwrap()]);
    assert!(printed.contains("correct_when = \"angle\""), "{printed}");
    let _ = std::fs::remove_dir_all(&out);
}
