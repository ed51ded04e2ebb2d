//! Bad input through the real binary: exit code 2 and a message naming the problem.

use std::process::Command;

fn preshape(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_preshape")).args(args).output().expect("binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("preshape-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn malformed_scene_exits_2_naming_file_and_key() {
    let p = temp_file("bad_key.toml", "[render]\nwidht = 64\n");
    let (code, err) = preshape(&["render", "--scene", p.to_str().unwrap(), "--out", "/tmp/x.png"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad_key.toml") && err.contains("widht"), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    let p = temp_file("bad_range.toml", "[render]\nlight_elevation_deg = -10.0\n");
    let (code, err) = preshape(&["render", "--scene", p.to_str().unwrap(), "--out", "/tmp/x.png"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("render.light_elevation_deg"), "{err}");

    let p = temp_file("bad_toml.toml", "[render\nwidth = 1\n");
    let (code, err) = preshape(&["render", "--scene", p.to_str().unwrap(), "--out", "/tmp/x.png"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("bad_toml.toml"), "{err}");
}

#[test]
fn missing_scene_file_and_bad_override_exit_2() {
    let (code, err) = preshape(&["haptic", "--scene", "/nonexistent/scene.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/nonexistent/scene.toml"), "{err}");
    let (code, err) = preshape(&["haptic", "--set", "render.noise_sigma"]);
    assert_eq!(code, 2, "{err}");
    let (code, err) = preshape(&["haptic", "--set", "render.noise_sigma=-1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("render.noise_sigma"), "{err}");
}

#[test]
fn malformed_urdf_exits_2_naming_file_and_problem() {
    let p = temp_file("broken.urdf", "<robot name=\"x\"><link name=\"palm\"></robot>");
    let (code, err) = preshape(&["grasp", "--object", "cube", "--fingers", "2", "--urdf", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("broken.urdf"), "{err}");
    assert!(!err.contains("panicked"), "{err}");

    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/stanford_jpl_hand.urdf")).unwrap();
    // Drop the thumb's fingertip link: an incomplete model.
    let start = text.find("<link name=\"f0_tip\"").expect("the model names its thumb tip f0_tip");
    let end = start + text[start..].find("</link>").unwrap() + "</link>".len();
    let p = temp_file("no_tip.urdf", &format!("{}{}", &text[..start], &text[end..]));
    let (code, err) = preshape(&["grasp", "--object", "cube", "--fingers", "2", "--urdf", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no_tip.urdf") && err.contains("f0_tip"), "{err}");
}

#[test]
fn unreadable_image_exits_2() {
    let p = temp_file("not_a.png", "hello");
    let (code, err) = preshape(&["features", "--image", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not_a.png"), "{err}");
}

#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    use std::io::Read;
    use std::process::Stdio;
    // Far more output than a pipe buffers (the contact sheet has thousands of salient points).
    let image = concat!(env!("CARGO_MANIFEST_DIR"), "/renders/contact_sheet.png");
    let mut child = Command::new(env!("CARGO_BIN_EXE_preshape"))
        .args(["features", "--image", image, "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 8];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then the pipe is closed
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}

#[test]
fn an_image_over_the_pixel_limit_is_refused_from_its_header() {
    // 4000 x 4000 black pixels: a small file (it compresses to kilobytes) that decodes to 16 MP.
    let dir = std::env::temp_dir().join(format!("preshape-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("black_4000.png");
    image::GrayImage::new(4000, 4000).save(&big).unwrap();
    let t = std::time::Instant::now();
    let (code, err) = preshape(&["features", "--image", big.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("black_4000.png") && err.contains("4000x4000") && err.contains("--max-pixels"), "{err}");
    assert!(t.elapsed() < std::time::Duration::from_secs(5), "took {:?}", t.elapsed());

    // The limit is a flag: a small image passes the default and fails a tighter limit.
    let small = dir.join("black_64.png");
    image::GrayImage::new(64, 64).save(&small).unwrap();
    let (code, err) = preshape(&["features", "--image", small.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = preshape(&["features", "--image", small.to_str().unwrap(), "--max-pixels", "4095"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("black_64.png") && err.contains("4096 pixels"), "{err}");
    let (code, _) = preshape(&["features", "--image", small.to_str().unwrap(), "--max-pixels", "0"]);
    assert_eq!(code, 2);
    // A directory where the image should be.
    let (code, err) = preshape(&["features", "--image", dir.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn scene_shapes_are_strict_and_overrides_are_blamed_for_their_own_errors() {
    for (name, text, key) in [
        ("mix_array.toml", "[objects]\nmix = [0.0, 0.0, 1.0]\n", "objects.mix"),
        ("render_array.toml", "render = [64, 64]\n", "render"),
        ("albedo_long.toml", "[objects]\nalbedo_range = [0.5, 0.6, 0.7, \"x\"]\n", "objects.albedo_range"),
    ] {
        let p = temp_file(name, text);
        let (code, err) = preshape(&["render", "--scene", p.to_str().unwrap(), "--out", "/tmp/x.png"]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(name) && err.contains(key), "{err}");
    }
    let p = temp_file("plain.toml", "name = \"plain\"\n");
    let (code, err) =
        preshape(&["render", "--scene", p.to_str().unwrap(), "--set", "render.width=1.5", "--out", "/tmp/x.png"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--set render.width") && !err.contains("plain.toml:"), "{err}");
    for set in [
        "learner.mu0_poor=1e308",
        "vision.compound_radius=1e308",
        "objects.mix={cube = 0.0}",
        "objects.mix=[1.0, 1.0, 1.0]",
        "render.width=5000",
        "learner.prune_min_age=-1",
    ] {
        let (code, err) = preshape(&["render", "--set", set, "--out", "/tmp/x.png"]);
        assert_eq!(code, 2, "{set}: {err}");
        let key = set.split('=').next().unwrap();
        assert!(err.contains(&format!("--set {key}")), "{set}: {err}");
    }
}

#[test]
fn counts_that_cannot_be_run_are_refused_up_front() {
    // Each of these allocated or spawned far beyond the machine and aborted.
    for args in [
        &["haptic", "--episodes", "100000000000000", "--out", "/tmp/preshape-never"][..],
        &["compare", "--train", "0", "--test", "10000000000000000", "--out", "/tmp/preshape-never"],
        &["learn", "--episodes", "18446744073709551615", "--out", "/tmp/preshape-never"],
        &["render", "--count", "4000000000", "--out", "/tmp/preshape-never.png"],
        &["render", "--threads", "100000", "--out", "/tmp/preshape-never.png"],
        &["render", "--threads", "0", "--out", "/tmp/preshape-never.png"],
        &["learn", "--checkpoint-every", "0", "--out", "/tmp/preshape-never"],
    ] {
        let (code, err) = preshape(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    assert!(!std::path::Path::new("/tmp/preshape-never").exists());
}
