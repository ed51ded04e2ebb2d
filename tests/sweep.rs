//! Sweeps end to end through the real binary: plan → run → merge equals the individual
//! `compare` runs, an interrupted `run --all` completes only what is missing, the task lock,
//! bad input, and (where a Slurm cluster answers) the job array merging to the same bytes.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_preshape"))
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("preshape-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str]) -> String {
    let out = bin().args(args).arg("--quiet").output().expect("binary runs");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Two keys × two values × three seeds of a tiny compare (12 tasks).
fn plan(dir: &Path) {
    run(&[
        "sweep",
        "plan",
        "--grid",
        "render.noise_sigma=0.01,0.2",
        "--grid",
        "hand.fingertip_friction=0.3,0.8",
        "--seeds",
        "1..3",
        "--train",
        "5",
        "--test",
        "3",
        "--set",
        "reach.train_objects=8",
        "--set",
        "reach.check_objects=2",
        "--out",
        dir.to_str().unwrap(),
    ]);
}

const MERGED: [&str; 3] = ["sweep.csv", "summary.json", "sweep.png"];

#[test]
fn merged_sweep_equals_the_individual_compare_runs() {
    let dir = out_dir("merge");
    plan(&dir);
    let d = dir.to_str().unwrap();
    let ran = run(&["sweep", "run", d, "--all", "--jobs", "2"]);
    assert!(ran.contains("12 ran, 0 already complete"), "{ran}");
    run(&["sweep", "merge", d]);
    for f in MERGED {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let merged = json(&dir.join("summary.json"));
    let points = merged["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    assert_eq!(merged["missing"].as_array().unwrap().len(), 0);
    // The last point (noise 0.2, friction 0.8): each seed's own compare run gives the task's
    // figures exactly, and the merged means are their means.
    let point = &points[3];
    assert_eq!(point["values"], serde_json::json!(["0.2", "0.8"]));
    let mut per_seed = Vec::new();
    for seed in 1..=3 {
        let own = out_dir(&format!("merge-own-{seed}"));
        run(&[
            "compare",
            "--train",
            "5",
            "--test",
            "3",
            "--seed",
            &seed.to_string(),
            "--set",
            "render.noise_sigma=0.2",
            "--set",
            "hand.fingertip_friction=0.8",
            "--set",
            "reach.train_objects=8",
            "--set",
            "reach.check_objects=2",
            "--out",
            own.to_str().unwrap(),
        ]);
        let own_summary = json(&own.join("summary.json"));
        let task = json(&dir.join(format!("tasks/{}/summary.json", 9 + seed - 1)));
        assert_eq!(own_summary["conditions"], task["conditions"], "seed {seed}");
        per_seed.push(own_summary);
    }
    for cond in ["haptic2", "haptic3", "cued", "cued_vision_reach", "oracle"] {
        for metric in ["good_rate", "probes_mean", "long_rate", "held_rate", "mu0_median"] {
            let vals: Vec<f64> = per_seed.iter().map(|s| s["conditions"][cond][metric].as_f64().unwrap()).collect();
            let mean = vals.iter().sum::<f64>() / 3.0;
            let got = point["conditions"][cond]["metrics"][metric]["mean"].as_f64().unwrap();
            assert!((got - mean).abs() < 1e-12, "{cond} {metric}: merged {got}, runs {vals:?}");
            let ci = &point["conditions"][cond]["metrics"][metric]["seed_ci"];
            assert!(ci[0].as_f64().unwrap() <= mean + 1e-12 && mean <= ci[1].as_f64().unwrap() + 1e-12);
        }
        assert_eq!(point["conditions"][cond]["n"], 9);
    }
    let paired = &point["paired"];
    assert!(paired["against"] == "haptic2" || paired["against"] == "haptic3");
    assert_eq!(paired["pairs"], 9);
    let p = paired["p_value"].as_f64().unwrap();
    assert!(p > 0.0 && p <= 1.0);
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert!(csv.starts_with("# mean:"), "the header says what the intervals are");
    assert_eq!(csv.lines().count(), 2 + 4 * 5, "comment, header, a row per point and condition");

    // Run again: nothing to do, and the merge is the same bytes.
    let before: Vec<Vec<u8>> = MERGED.iter().map(|f| std::fs::read(dir.join(f)).unwrap()).collect();
    let again = run(&["sweep", "run", d, "--all"]);
    assert!(again.contains("0 ran, 12 already complete"), "{again}");
    run(&["sweep", "merge", d]);
    let after: Vec<Vec<u8>> = MERGED.iter().map(|f| std::fs::read(dir.join(f)).unwrap()).collect();
    assert!(before == after, "merging twice gives the same bytes");

    slurm_merges_to_the_same_bytes(&dir);
}

/// The same plan through `sbatch --wait --array` merges to the same bytes as `run --all`.
/// Runs where a Slurm cluster answers (`tools/slurm/start.sh` starts one; CI does so and sets
/// PRESHAPE_REQUIRE_SLURM=1, which makes a missing cluster a failure here).
fn slurm_merges_to_the_same_bytes(local: &Path) {
    let up = Command::new("sinfo").arg("-h").output().is_ok_and(|o| o.status.success());
    if !up {
        assert!(
            std::env::var("PRESHAPE_REQUIRE_SLURM").is_err(),
            "PRESHAPE_REQUIRE_SLURM is set but no Slurm cluster answers"
        );
        eprintln!("SKIPPED: no Slurm cluster answers (`sinfo` failed); the job-array path was not tested");
        return;
    }
    let dir = out_dir("slurm");
    plan(&dir);
    let status = Command::new("sbatch")
        .arg("--wait")
        .arg(dir.join("sweep.sbatch"))
        .stdout(Stdio::null())
        .status()
        .expect("sbatch runs");
    assert!(status.success(), "sbatch --wait failed: see {}", dir.join("logs").display());
    run(&["sweep", "merge", dir.to_str().unwrap()]);
    for f in MERGED {
        let (a, b) = (std::fs::read(local.join(f)).unwrap(), std::fs::read(dir.join(f)).unwrap());
        assert!(a == b, "{f} differs between the local run and the Slurm job array");
    }
}

/// Two friction values × two seeds of a very small compare (4 tasks) into `dir`.
fn plan_small(dir: &str) {
    run(&[
        "sweep",
        "plan",
        "--grid",
        "hand.fingertip_friction=0.4,0.6",
        "--seeds",
        "1..2",
        "--train",
        "4",
        "--test",
        "2",
        "--set",
        "reach.train_objects=8",
        "--set",
        "reach.check_objects=2",
        "--out",
        dir,
    ]);
}

#[test]
fn an_interrupted_run_all_completes_only_the_missing_tasks() {
    let dir = out_dir("resume");
    let d = dir.to_str().unwrap();
    plan_small(d);
    let mut child = bin().args(["sweep", "run", d, "--all", "--quiet"]).stdout(Stdio::null()).spawn().unwrap();
    let done0 = dir.join("tasks/0/task.json");
    let t0 = Instant::now();
    while !done0.exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "task 0 never finished");
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let stamp = std::fs::read(&done0).unwrap();
    let out = run(&["sweep", "run", d, "--all"]);
    assert!(out.contains("task 0: complete, skipped"), "{out}");
    assert!(!out.contains("task 0: done"), "{out}");
    for k in 1..4 {
        assert!(dir.join(format!("tasks/{k}/task.json")).is_file(), "task {k} incomplete: {out}");
    }
    assert_eq!(std::fs::read(&done0).unwrap(), stamp, "a complete task is not rewritten");
    // A log damaged after the run makes its task incomplete: it is run again.
    let summary1 = dir.join("tasks/1/summary.json");
    let before = json(&summary1)["conditions"].clone();
    std::fs::write(dir.join("tasks/1/episodes.jsonl"), b"garbage\n").unwrap();
    let again = run(&["sweep", "run", d, "--all"]);
    assert!(again.contains("task 1: done") && again.contains("1 ran, 3 already complete"), "{again}");
    assert_eq!(json(&summary1)["conditions"], before, "the rerun gives the same figures");
    // The interrupted plan's results equal an uninterrupted run's, task by task.
    let fresh = out_dir("resume-fresh");
    let f = fresh.to_str().unwrap();
    plan_small(f);
    run(&["sweep", "run", f, "--all", "--jobs", "2"]);
    run(&["sweep", "merge", d]);
    run(&["sweep", "merge", f]);
    assert_eq!(std::fs::read(dir.join("sweep.csv")).unwrap(), std::fs::read(fresh.join("sweep.csv")).unwrap());
}

fn fails_with_2(args: &[&str], needle: &str) {
    let out = bin().args(args).arg("--quiet").output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err:?} should name {needle:?}");
}

#[test]
fn bad_sweep_input_is_exit_2_naming_the_problem_and_a_locked_task_is_left_alone() {
    let dir = out_dir("bad");
    let d = dir.to_str().unwrap();
    fails_with_2(
        &["sweep", "plan", "--grid", "hand.fingertip_friction=0.3,-1", "--seeds", "1..2", "--out", d],
        "fingertip_friction",
    );
    fails_with_2(&["sweep", "plan", "--grid", "no_such.key=1", "--seeds", "1", "--out", d], "no_such");
    fails_with_2(&["sweep", "plan", "--grid", "render.noise_sigma", "--seeds", "1", "--out", d], "KEY=V1");
    fails_with_2(&["sweep", "plan", "--grid", "render.noise_sigma=0.1", "--seeds", "3..1", "--out", d], "--seeds");
    fails_with_2(
        &["sweep", "plan", "--grid", "render.noise_sigma=0.1", "--seeds", "1", "--episodes", "5", "--out", d],
        "--episodes",
    );
    fails_with_2(&["sweep", "run", d, "--task", "0"], "plan.json");
    run(&[
        "sweep",
        "plan",
        "--grid",
        "render.noise_sigma=0.1",
        "--seeds",
        "1",
        "--protocol",
        "learn",
        "--episodes",
        "3",
        "--out",
        d,
    ]);
    fails_with_2(&["sweep", "plan", "--grid", "render.noise_sigma=0.2", "--seeds", "1", "--out", d], "another plan");
    fails_with_2(&["sweep", "run", d, "--task", "5"], "--task 5");
    fails_with_2(&["sweep", "run", d, "--task", "0", "--set", "render.noise_sigma=0.3"], "plan.json");
    // A mesh file edited after planning changes the task's scene.
    let mdir = out_dir("bad-mesh");
    std::fs::create_dir_all(&mdir).unwrap();
    let obj = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/objects/frustum.obj")).unwrap();
    std::fs::write(mdir.join("m.obj"), &obj).unwrap();
    let scene = mdir.join("m.toml");
    std::fs::write(&scene, "name = \"m\"\n[objects]\nmix = { mesh = 1.0 }\nmesh = [\"m.obj\"]\n").unwrap();
    let plan_dir = mdir.join("plan");
    let pd = plan_dir.to_str().unwrap();
    run(&[
        "sweep",
        "plan",
        "--scene",
        scene.to_str().unwrap(),
        "--grid",
        "render.noise_sigma=0.1",
        "--seeds",
        "1",
        "--out",
        pd,
    ]);
    std::fs::write(mdir.join("m.obj"), obj.replacen("0.025000", "0.026000", 1)).unwrap();
    fails_with_2(&["sweep", "run", pd, "--task", "0"], "changed since the plan");
    // With the embedded scene, relative mesh paths would depend on where a task starts.
    fails_with_2(
        &[
            "sweep",
            "plan",
            "--set",
            "objects.mesh=[\"m.obj\"]",
            "--grid",
            "render.noise_sigma=0.1",
            "--seeds",
            "1",
            "--out",
            d,
        ],
        "absolute paths",
    );
    let _lock = preshape::experiment::output::OutLock::acquire(&dir.join("tasks/0")).unwrap();
    fails_with_2(&["sweep", "run", d, "--task", "0"], "in use");
    let all = run(&["sweep", "run", d, "--all"]);
    assert!(all.contains("task 0: in use by another runner"), "{all}");
    assert!(!dir.join("tasks/0/task.json").exists());
}
