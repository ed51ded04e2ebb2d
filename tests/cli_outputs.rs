//! Output safety through the real binary: nothing but a regular file is replaced,
//! every I/O error names its path, no temporary file survives a failure, and two
//! runs cannot share an output folder.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_preshape"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("preshape-out-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn code_and_err(out: &Output) -> (i32, String) {
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn render_to(path: &Path) -> (i32, String) {
    code_and_err(&bin().args(["render", "--quiet", "--out"]).arg(path).output().unwrap())
}

fn temporaries(d: &Path) -> Vec<String> {
    std::fs::read_dir(d)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect()
}

#[test]
fn a_fifo_at_the_output_path_is_refused_without_blocking() {
    let d = dir("fifo");
    let fifo = d.join("view.png");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let (code, err) = render_to(&fifo);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&fifo.display().to_string()) && err.contains("FIFO"), "{err}");
    assert!(temporaries(&d).is_empty());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_symlink_or_device_at_an_output_path_is_refused_and_left_alone() {
    let d = dir("symlink");
    let target = d.join("precious.txt");
    std::fs::write(&target, "keep me").unwrap();
    let link = d.join("view.png");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (code, err) = render_to(&link);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&link.display().to_string()) && err.contains("symlink"), "{err}");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");

    // A symlink planted inside an output folder (learner.json) stops the run before it writes.
    let out = d.join("learn");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&target, out.join("learner.json")).unwrap();
    let res = bin().args(["learn", "--episodes", "1", "--quiet", "--out"]).arg(&out).output().unwrap();
    let (code, err) = code_and_err(&res);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("learner.json") && err.contains("symlink"), "{err}");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    // One written only at the end (summary.json) is found before the run starts.
    let out = d.join("learn2");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink(&target, out.join("summary.json")).unwrap();
    let res = bin().args(["learn", "--episodes", "50", "--quiet", "--out"]).arg(&out).output().unwrap();
    let (code, err) = code_and_err(&res);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("summary.json") && err.contains("symlink"), "{err}");
    assert!(!out.join("episodes.jsonl").exists(), "the run started before its outputs were checked");

    // A device node: /dev/full is a character device, never replaced.
    let (code, err) = render_to(Path::new("/dev/full"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("/dev/full") && err.contains("character device"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_output_folder_below_a_regular_file_is_bad_input_naming_the_path() {
    let d = dir("notdir");
    let file = d.join("plain");
    std::fs::write(&file, "x").unwrap();
    let res = bin().args(["haptic", "--episodes", "1", "--quiet", "--out"]).arg(file.join("out")).output().unwrap();
    let (code, err) = code_and_err(&res);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&file.display().to_string()), "{err}");
    // --out naming the regular file itself.
    let res = bin().args(["haptic", "--episodes", "1", "--quiet", "--out"]).arg(&file).output().unwrap();
    let (code, err) = code_and_err(&res);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is not a directory"), "{err}");
    let (code, err) = render_to(&file.join("view.png"));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&file.display().to_string()), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

/// Mounts a tmpfs of `size` with `options` at `at`; false where mounting is not permitted.
fn mount_tmpfs(at: &Path, options: &str) -> bool {
    std::fs::create_dir_all(at).unwrap();
    Command::new("mount")
        .args(["-t", "tmpfs", "-o", options, "tmpfs"])
        .arg(at)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn unmount(at: &Path) {
    let _ = Command::new("umount").arg(at).status();
}

#[test]
fn a_read_only_or_full_file_system_names_the_path_and_leaves_no_temporary() {
    let d = dir("mounts");
    let ro = d.join("ro");
    if mount_tmpfs(&ro, "ro,size=1m") {
        let (code, err) = render_to(&ro.join("view.png"));
        unmount(&ro);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(&ro.join("view.png").display().to_string()) && err.contains("Read-only"), "{err}");
    } else {
        eprintln!("skipped: mounting a tmpfs is not permitted here");
    }
    let full = d.join("full");
    if mount_tmpfs(&full, "size=16k") {
        // A 16-image contact sheet is far larger than 16 kB: the write fails for want of space.
        let res = bin().args(["render", "--count", "16", "--quiet", "--out"]).arg(full.join("sheet.png")).output();
        let left = temporaries(&full);
        let exists = full.join("sheet.png").exists();
        unmount(&full);
        let (code, err) = code_and_err(&res.unwrap());
        assert_eq!(code, 1, "{err}");
        assert!(err.contains(&full.join("sheet.png").display().to_string()) && err.contains("space"), "{err}");
        assert!(left.is_empty(), "temporaries left behind: {left:?}");
        assert!(!exists, "a partial output was left behind");
    } else {
        eprintln!("skipped: mounting a tmpfs is not permitted here");
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_second_run_into_a_locked_folder_exits_2_naming_the_holder() {
    let d = dir("lock");
    let out = d.join("run");
    let mut first = bin()
        .args(["learn", "--episodes", "500", "--quiet", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let lock = out.join(".preshape.lock");
    let pid = first.id().to_string();
    for _ in 0..500 {
        if std::fs::read_to_string(&lock).is_ok_and(|t| t.trim() == pid) {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let second = bin().args(["learn", "--episodes", "2", "--quiet", "--out"]).arg(&out).output().unwrap();
    let still_running = first.try_wait().unwrap().is_none();
    let _ = first.kill();
    let _ = first.wait();
    assert!(still_running, "the first run ended before the second started");
    let (code, err) = code_and_err(&second);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("PID {pid}")) && err.contains(&out.display().to_string()), "{err}");
    // Once the holder is gone the folder is free again (the lock dies with the process).
    let res = bin().args(["learn", "--episodes", "1", "--quiet", "--out"]).arg(&out).output().unwrap();
    assert_eq!(res.status.code(), Some(0), "{}", String::from_utf8_lossy(&res.stderr));
    let _ = std::fs::remove_dir_all(&d);
}
