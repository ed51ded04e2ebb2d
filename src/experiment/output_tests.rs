//! Unit tests of `experiment::output` (a file of their own to keep `output.rs` short).

use super::*;

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("preshape-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn jsonl_round_trip_drops_a_torn_last_line() {
    let dir = temp_dir("jsonl");
    let path = dir.join("e.jsonl");
    let mut w = JsonlWriter::create(&path).unwrap();
    for i in 0..3u32 {
        w.append(&i).unwrap();
    }
    let written = w.prefix();
    drop(w);
    let mut f = OpenOptions::new().append(true).open(&path).unwrap();
    f.write_all(b"{\"torn").unwrap();
    let (recs, prefix) = read_jsonl_prefix::<u32>(&path, u64::MAX).unwrap();
    assert_eq!(recs, vec![0, 1, 2]);
    assert_eq!(prefix, written);
    let mut w = JsonlWriter::resume(&path, &prefix).unwrap();
    w.append(&3u32).unwrap();
    let (recs, _) = read_jsonl_prefix::<u32>(&path, u64::MAX).unwrap();
    assert_eq!(recs, vec![0, 1, 2, 3]);
    let (recs, p2) = read_jsonl_prefix::<u32>(&path, 2).unwrap();
    assert_eq!((recs, p2.lines, p2.bytes), (vec![0, 1], 2, 4));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn atomic_write_leaves_no_temporary() {
    let dir = temp_dir("atomic");
    let path = dir.join("s.json");
    write_json_atomic(&path, &vec![1, 2]).unwrap();
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
    assert_eq!(fs::read_to_string(&path).unwrap().trim(), "[\n  1,\n  2\n]");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn symlinks_and_directories_are_not_replaced() {
    let dir = temp_dir("notreg");
    let target = dir.join("target.txt");
    fs::write(&target, "keep").unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let e = write_atomic(&link, b"x").unwrap_err();
    assert!(matches!(e, OutputError::NotRegular { kind: "a symlink", .. }), "{e}");
    assert!(e.is_bad_input());
    assert_eq!(fs::read_to_string(&target).unwrap(), "keep");
    let sub = dir.join("sub");
    fs::create_dir(&sub).unwrap();
    assert!(matches!(write_atomic(&sub, b"x").unwrap_err(), OutputError::NotRegular { .. }));
    // Only the two files and the folder: no temporary left behind.
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 3);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_second_lock_names_the_holder() {
    let dir = temp_dir("lock");
    fs::write(dir.join(".summary.json.1.0.tmp"), "torn").unwrap();
    let held = OutLock::acquire(&dir).unwrap();
    assert!(!dir.join(".summary.json.1.0.tmp").exists(), "a killed run's temporary is cleaned up");
    let e = OutLock::acquire(&dir).unwrap_err();
    assert!(e.to_string().contains(&format!("PID {}", std::process::id())), "{e}");
    drop(held);
    OutLock::acquire(&dir).unwrap();
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fnv_hash_is_the_reference_value() {
    // FNV-1a 64 of "a" (reference value from the FNV specification).
    assert_eq!(fingerprint(b"a"), "af63dc4c8601ec8c");
}
