//! The long fuzz harness (not run by CI): mutates scenes, `--set` values, URDFs
//! and PNGs with the mutators of `tests/fuzz_support`, runs each case through the
//! release binary and reports the counts by exit code (and, in-process, by
//! accepted / rejected / panicked). Any case that exits with something other
//! than 0 or 2, panics or times out is saved under `--keep DIR` to reproduce.
//!
//! ```sh
//! cargo build --release && cargo run --release --example fuzz_inputs -- --cases 10000
//! ```
//!
//! Scenes and `--set` values run `features` on a small image (three quarters)
//! or a physical `grasp` (a quarter); URDFs run a grasp; images run `features`.
//! Options: `--cases N` (total, split 40 % scenes, 30 % `--set`, 20 % URDFs,
//! 10 % images), `--seed S`, `--jobs J` (parallel cases), `--bin PATH` (default:
//! the `preshape` beside this example's folder), `--keep DIR` (default
//! `out/fuzz`), `--timeout SECS` (per case, default 120).

#[path = "../tests/fuzz_support/mod.rs"]
mod fuzz_support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use fuzz_support::{png_bytes, scene_keys, scene_text, set_values, urdf_text, Gen};

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Scene,
    Set,
    Urdf,
    Image,
}

struct Args {
    cases: u64,
    seed: u64,
    jobs: usize,
    bin: PathBuf,
    keep: PathBuf,
    timeout: Duration,
}

fn parse_args() -> Args {
    let mut a = Args {
        cases: 10_000,
        seed: 1,
        jobs: std::thread::available_parallelism().map_or(2, |n| n.get()),
        bin: std::env::current_exe()
            .ok()
            .and_then(|p| p.parent()?.parent().map(|d| d.join("preshape")))
            .unwrap_or_else(|| PathBuf::from("target/release/preshape")),
        keep: PathBuf::from("out/fuzz"),
        timeout: Duration::from_secs(120),
    };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        let v = args.get(i + 1).cloned().unwrap_or_default();
        match args[i].as_str() {
            "--cases" => a.cases = v.parse().expect("--cases N"),
            "--seed" => a.seed = v.parse().expect("--seed S"),
            "--jobs" => a.jobs = v.parse::<usize>().expect("--jobs J").max(1),
            "--bin" => a.bin = PathBuf::from(v),
            "--keep" => a.keep = PathBuf::from(v),
            "--timeout" => a.timeout = Duration::from_secs(v.parse().expect("--timeout SECS")),
            other => panic!("unknown option {other}"),
        }
        i += 2;
    }
    a
}

/// The input files and arguments of one case.
struct Case {
    files: Vec<(PathBuf, Vec<u8>)>,
    args: Vec<String>,
}

fn make_case(kind: Kind, seed: u64, dir: &Path, keys: &[String], image: &str) -> Case {
    let mut g = Gen::new(seed);
    let file = |ext: &str| dir.join(format!("case-{seed}.{ext}"));
    // A quarter of the scene cases run a physical grasp (render, vision, physics, μ0);
    // the rest the vision pipeline on a small image.
    let command = |g: &mut Gen| -> Vec<String> {
        if g.chance(0.25) {
            let object = *g.pick(&["cube", "triangle", "cylinder"]);
            let fingers = *g.pick(&["2", "3"]);
            ["grasp", "--object", object, "--fingers", fingers].iter().map(|s| s.to_string()).collect()
        } else {
            vec!["features".into(), "--image".into(), image.into()]
        }
    };
    match kind {
        Kind::Scene => {
            let p = file("toml");
            let text = scene_text(&mut g, keys);
            let mut args = command(&mut g);
            args.extend(["--scene".into(), p.display().to_string()]);
            Case { files: vec![(p, text.into_bytes())], args }
        }
        Kind::Set => {
            let sets = set_values(&mut g, keys);
            let mut args = command(&mut g);
            for s in sets {
                args.extend(["--set".into(), s]);
            }
            Case { files: Vec::new(), args }
        }
        Kind::Urdf => {
            let p = file("urdf");
            let text = urdf_text(&mut g);
            let fingers = if g.chance(0.5) { "2" } else { "3" };
            let object = *g.pick(&["cube", "triangle", "cylinder"]);
            let args = ["grasp", "--object", object, "--fingers", fingers, "--urdf"]
                .iter()
                .map(|s| s.to_string())
                .chain([p.display().to_string()])
                .collect();
            Case { files: vec![(p, text.into_bytes())], args }
        }
        Kind::Image => {
            let p = file("png");
            let bytes = png_bytes(&mut g);
            let args = vec!["features".into(), "--image".into(), p.display().to_string(), "--json".into()];
            Case { files: vec![(p, bytes)], args }
        }
    }
}

/// Exit code of a case (-1: killed by a signal, -2: timed out) and whether stderr shows a panic.
fn run_case(bin: &Path, case: &Case, timeout: Duration) -> (i32, bool, String) {
    for (p, bytes) in &case.files {
        std::fs::write(p, bytes).expect("write the case's input");
    }
    let mut child = Command::new(bin)
        .args(&case.args)
        .arg("--quiet")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the binary");
    let mut stderr = child.stderr.take().expect("stderr is piped");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = std::io::Read::read_to_string(&mut stderr, &mut s);
        s
    });
    let start = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().expect("wait for the binary") {
            break status.code().unwrap_or(-1);
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            break -2;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let err = reader.join().unwrap_or_default();
    (code, err.contains("panicked"), err)
}

/// In-process: accepted, rejected, or panicked (caught).
fn in_process(kind: Kind, seed: u64, keys: &[String], dir: &Path) -> &'static str {
    let mut g = Gen::new(seed);
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match kind {
        Kind::Scene => preshape::scene::load_str(&scene_text(&mut g, keys), "fuzz.toml", &[]).is_ok(),
        Kind::Set => {
            let sets = set_values(&mut g, keys);
            preshape::scene::load_str(preshape::scene::DEFAULT_SCENE, "default.toml", &sets).is_ok()
        }
        Kind::Urdf => preshape::hand::HandModel::from_urdf_str(&urdf_text(&mut g), "fuzz.urdf").is_ok(),
        Kind::Image => {
            let p = dir.join(format!("inproc-{seed}.png"));
            std::fs::write(&p, png_bytes(&mut g)).expect("write");
            let ok = preshape::experiment::inputs::load_image(&p, 1 << 22).is_ok();
            let _ = std::fs::remove_file(&p);
            ok
        }
    }));
    match r {
        Ok(true) => "accepted",
        Ok(false) => "rejected",
        Err(_) => "panicked",
    }
}

fn main() {
    let a = parse_args();
    assert!(a.bin.is_file(), "no binary at {} (cargo build --release, or --bin PATH)", a.bin.display());
    let work = std::env::temp_dir().join(format!("preshape-fuzz-harness-{}", std::process::id()));
    std::fs::create_dir_all(&work).expect("work folder");
    let image = work.join("plain.png");
    image::GrayImage::from_fn(64, 64, |x, y| image::Luma([if (x / 16 + y / 16) % 2 == 0 { 40 } else { 200 }]))
        .save(&image)
        .expect("write the plain image");
    let image = image.display().to_string();
    let keys = scene_keys();
    let kinds: Vec<(Kind, u64)> = (0..a.cases)
        .map(|i| {
            let k = match i % 10 {
                0..=3 => Kind::Scene,
                4..=6 => Kind::Set,
                7 | 8 => Kind::Urdf,
                _ => Kind::Image,
            };
            (k, a.seed.wrapping_mul(1_000_003).wrapping_add(i))
        })
        .collect();

    // In-process first (fast), then every case through the binary.
    let mut inproc: BTreeMap<(Kind, &str), u64> = BTreeMap::new();
    let std_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for &(k, s) in &kinds {
        *inproc.entry((k, in_process(k, s, &keys, &work))).or_default() += 1;
    }
    std::panic::set_hook(std_hook);

    let counts: Mutex<BTreeMap<(Kind, i32), u64>> = Mutex::new(BTreeMap::new());
    let bad: Mutex<Vec<(Kind, u64, i32, String)>> = Mutex::new(Vec::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    let t0 = Instant::now();
    std::thread::scope(|scope| {
        for _ in 0..a.jobs {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(&(kind, seed)) = kinds.get(i) else { break };
                let case = make_case(kind, seed, &work, &keys, &image);
                let (code, panicked, err) = run_case(&a.bin, &case, a.timeout);
                let code = if panicked { -3 } else { code };
                *counts.lock().unwrap().entry((kind, code)).or_default() += 1;
                if !(code == 0 || code == 2) {
                    let _ = std::fs::create_dir_all(&a.keep);
                    for (p, bytes) in &case.files {
                        let _ = std::fs::write(a.keep.join(p.file_name().unwrap_or_default()), bytes);
                    }
                    let _ = std::fs::write(
                        a.keep.join(format!("case-{seed}.txt")),
                        format!("{kind:?} seed {seed}\nargs: {:?}\nexit {code}\n{err}", case.args),
                    );
                    bad.lock().unwrap().push((kind, seed, code, err.lines().last().unwrap_or("").to_string()));
                }
                for (p, _) in &case.files {
                    let _ = std::fs::remove_file(p);
                }
                if i > 0 && i.is_multiple_of(1000) {
                    eprintln!("{i} cases, {:.0} s", t0.elapsed().as_secs_f64());
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(&work);

    println!(
        "fuzz_inputs: {} cases, seed {}, {:.0} s through {}",
        a.cases,
        a.seed,
        t0.elapsed().as_secs_f64(),
        a.bin.display()
    );
    println!("\nin-process (load / validate entry points):");
    println!("| input | accepted | rejected | panicked |\n|---|---|---|---|");
    for k in [Kind::Scene, Kind::Set, Kind::Urdf, Kind::Image] {
        let c = |o| inproc.get(&(k, o)).copied().unwrap_or(0);
        println!("| {k:?} | {} | {} | {} |", c("accepted"), c("rejected"), c("panicked"));
    }
    println!("\nthrough the binary, by exit code (-1 signal, -2 timeout, -3 panic message):");
    let counts = counts.into_inner().unwrap();
    let codes: std::collections::BTreeSet<i32> = counts.keys().map(|(_, c)| *c).collect();
    println!(
        "| input | {} | total |\n|---|{}---|",
        codes.iter().map(|c| format!("exit {c}")).collect::<Vec<_>>().join(" | "),
        "---|".repeat(codes.len())
    );
    let mut totals = BTreeMap::new();
    for k in [Kind::Scene, Kind::Set, Kind::Urdf, Kind::Image] {
        let row: Vec<u64> = codes.iter().map(|c| counts.get(&(k, *c)).copied().unwrap_or(0)).collect();
        for (c, n) in codes.iter().zip(&row) {
            *totals.entry(*c).or_insert(0u64) += n;
        }
        let n: u64 = row.iter().sum();
        println!("| {k:?} | {} | {n} |", row.iter().map(u64::to_string).collect::<Vec<_>>().join(" | "));
    }
    println!(
        "| all | {} | {} |",
        codes.iter().map(|c| totals[c].to_string()).collect::<Vec<_>>().join(" | "),
        totals.values().sum::<u64>()
    );
    let bad = bad.into_inner().unwrap();
    if !bad.is_empty() {
        println!("\n{} unexpected outcomes (inputs kept in {}):", bad.len(), a.keep.display());
        for (k, s, c, last) in bad.iter().take(30) {
            println!("  {k:?} seed {s}: exit {c}: {last}");
        }
        std::process::exit(1);
    }
}
