//! A bounded fuzz pass over the input entry points, run in CI: a few thousand
//! mutated scenes, `--set` values, URDFs and PNGs through the library's load and
//! validate functions in-process (no panic; what is accepted is usable), and a
//! few dozen through the binary (exit code 0 or 2, never a panic). The seeds are
//! fixed, so a failure reproduces; the long harness is `examples/fuzz_inputs.rs`.

mod fuzz_support;

use std::path::PathBuf;
use std::process::Command;

use fuzz_support::{png_bytes, scene_keys, scene_text, set_values, urdf_text, Gen};
use preshape::hand::{HandModel, HandParams};
use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::scene::load_str;
use preshape::world::GraspWorld;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32, seed: u64) -> Config {
    Config { cases, rng_seed: RngSeed::Fixed(seed), failure_persistence: None, ..Config::default() }
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("preshape-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

proptest! {
    #![proptest_config(config(1500, 11))]
    #[test]
    fn mutated_scenes_and_overrides_load_or_fail_cleanly(seed in any::<u64>()) {
        let keys = scene_keys();
        let mut g = Gen::new(seed);
        let text = scene_text(&mut g, &keys);
        let sets = if g.chance(0.6) { set_values(&mut g, &keys) } else { Vec::new() };
        match load_str(&text, "fuzz.toml", &sets) {
            Ok(scene) => {
                prop_assert!(scene.validate().is_ok());
                // What validates can be sampled: objects and their physics shapes.
                for i in 0..3 {
                    let o = ObjectSpec::sample(&scene.objects, &mut stream(seed, i, Stage::Object));
                    let _ = o.local_shape();
                    prop_assert!(o.mass().is_finite() && o.mass() > 0.0);
                }
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}

proptest! {
    #![proptest_config(config(1200, 12))]
    #[test]
    fn mutated_urdfs_load_or_fail_cleanly_and_accepted_ones_simulate(seed in any::<u64>()) {
        let text = urdf_text(&mut Gen::new(seed));
        if let Ok(model) = HandModel::from_urdf_str(&text, "fuzz.urdf") {
            let cube = ObjectSpec::sample_category(&ObjectParams::default(), Category::Cube, &mut stream(1, seed, Stage::Object));
            if let Ok(mut w) = GraspWorld::new(&cube, &model, &HandParams::default(), stream(1, seed, Stage::Sensor)) {
                for _ in 0..5 {
                    w.step();
                }
                prop_assert!(w.object_position().iter().all(|x| x.is_finite()));
            }
        }
    }
}

proptest! {
    #![proptest_config(config(300, 13))]
    #[test]
    fn damaged_pngs_load_or_fail_cleanly(seed in any::<u64>()) {
        let path = temp(&format!("img-{seed}.png"));
        std::fs::write(&path, png_bytes(&mut Gen::new(seed))).unwrap();
        let r = preshape::experiment::inputs::load_image(&path, 1 << 16);
        let _ = std::fs::remove_file(&path);
        if let Ok(img) = r {
            prop_assert!(img.width() as u64 * img.height() as u64 <= 1 << 16);
        }
    }
}

fn exit_code(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_preshape")).args(args).arg("--quiet").output().expect("binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_few_dozen_mutated_inputs_through_the_binary_exit_0_or_2() {
    let keys = scene_keys();
    let image = temp("plain.png");
    image::GrayImage::from_fn(64, 64, |x, y| image::Luma([if (x / 16 + y / 16) % 2 == 0 { 40 } else { 200 }]))
        .save(&image)
        .unwrap();
    let image = image.to_str().unwrap().to_string();
    let mut seen = [0usize; 2];
    for case in 0..48u64 {
        let mut g = Gen::new(1000 + case);
        let (code, err) = match case % 4 {
            // Scenes and overrides through `features` (validates the whole scene, runs vision).
            0 => {
                let p = temp(&format!("scene-{case}.toml"));
                std::fs::write(&p, scene_text(&mut g, &keys)).unwrap();
                exit_code(&["features", "--image", &image, "--scene", p.to_str().unwrap()])
            }
            1 => {
                let mut args = vec!["features".to_string(), "--image".into(), image.clone()];
                for s in set_values(&mut g, &keys) {
                    args.extend(["--set".into(), s]);
                }
                exit_code(&args.iter().map(String::as_str).collect::<Vec<_>>())
            }
            // URDFs through a physical grasp.
            2 => {
                let p = temp(&format!("hand-{case}.urdf"));
                std::fs::write(&p, urdf_text(&mut g)).unwrap();
                exit_code(&["grasp", "--object", "cube", "--fingers", "3", "--urdf", p.to_str().unwrap()])
            }
            _ => {
                let p = temp(&format!("image-{case}.png"));
                std::fs::write(&p, png_bytes(&mut g)).unwrap();
                exit_code(&["features", "--image", p.to_str().unwrap()])
            }
        };
        assert!(code == 0 || code == 2, "case {case}: exit {code}: {err}");
        assert!(!err.contains("panicked"), "case {case}: {err}");
        seen[(code == 2) as usize] += 1;
    }
    // The mutations reach both outcomes.
    assert!(seen[0] > 0 && seen[1] > 0, "{seen:?}");
}
