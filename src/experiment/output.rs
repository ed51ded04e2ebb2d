//! Writing results: atomic whole files, and the per-episode JSON-lines log.
//!
//! Whole files go to a temporary name beside the target and are renamed into
//! place, so an interrupted run never leaves a half-written file. The episode
//! log is appended and flushed line by line; on resume a torn last line (from
//! a kill mid-write) is dropped.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// Writes `bytes` to `path` atomically (temporary file + rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_name(path);
    {
        let mut f = File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    fs::rename(&tmp, path)
}

/// Serialises `value` as pretty JSON into `path`, atomically.
pub fn write_json_atomic(path: &Path, value: &impl Serialize) -> std::io::Result<()> {
    let mut text = serde_json::to_vec_pretty(value).map_err(std::io::Error::other)?;
    text.push(b'\n');
    write_atomic(path, &text)
}

/// Saves a PNG atomically.
pub fn write_png_atomic<P, C>(path: &Path, img: &image::ImageBuffer<P, C>) -> std::io::Result<()>
where
    P: image::PixelWithColorType,
    [P::Subpixel]: image::EncodableLayout,
    C: std::ops::Deref<Target = [P::Subpixel]>,
{
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).map_err(std::io::Error::other)?;
    write_atomic(path, &bytes)
}

fn temp_name(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// An append-only JSON-lines file, flushed after every record.
pub struct JsonlWriter {
    file: File,
}

impl JsonlWriter {
    /// Creates (truncating) the log at `path`.
    pub fn create(path: &Path) -> std::io::Result<Self> {
        Ok(Self { file: File::create(path)? })
    }

    /// Opens the log at `path` for appending after `keep_bytes` valid bytes
    /// (anything after them, such as a torn line, is cut off).
    pub fn resume(path: &Path, keep_bytes: u64) -> std::io::Result<Self> {
        let file = OpenOptions::new().write(true).open(path)?;
        file.set_len(keep_bytes)?;
        let mut file = OpenOptions::new().append(true).open(path)?;
        file.flush()?;
        Ok(Self { file })
    }

    /// Appends one record as a line and flushes it to the OS.
    pub fn append(&mut self, record: &impl Serialize) -> std::io::Result<()> {
        let mut line = serde_json::to_vec(record).map_err(std::io::Error::other)?;
        line.push(b'\n');
        self.file.write_all(&line)?;
        self.file.flush()
    }
}

/// Reads the complete records of a JSON-lines file and the byte length they
/// occupy; a final line that is incomplete or unparsable is ignored.
pub fn read_jsonl<T: DeserializeOwned>(path: &Path) -> std::io::Result<(Vec<T>, u64)> {
    let mut reader = BufReader::new(File::open(path)?);
    let (mut records, mut valid) = (Vec::new(), 0u64);
    let mut line = String::new();
    loop {
        line.clear();
        let n = reader.read_line(&mut line)?;
        if n == 0 || !line.ends_with('\n') {
            break;
        }
        match serde_json::from_str(line.trim_end()) {
            Ok(r) => records.push(r),
            Err(_) => break,
        }
        valid += n as u64;
    }
    Ok((records, valid))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jsonl_round_trip_drops_a_torn_last_line() {
        let dir = std::env::temp_dir().join(format!("preshape-jsonl-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("e.jsonl");
        let mut w = JsonlWriter::create(&path).unwrap();
        for i in 0..3u32 {
            w.append(&i).unwrap();
        }
        drop(w);
        let mut f = OpenOptions::new().append(true).open(&path).unwrap();
        f.write_all(b"{\"torn").unwrap();
        let (recs, valid) = read_jsonl::<u32>(&path).unwrap();
        assert_eq!(recs, vec![0, 1, 2]);
        let mut w = JsonlWriter::resume(&path, valid).unwrap();
        w.append(&3u32).unwrap();
        let (recs, _) = read_jsonl::<u32>(&path).unwrap();
        assert_eq!(recs, vec![0, 1, 2, 3]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn atomic_write_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("preshape-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.json");
        write_json_atomic(&path, &vec![1, 2]).unwrap();
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        assert_eq!(fs::read_to_string(&path).unwrap().trim(), "[\n  1,\n  2\n]");
        fs::remove_dir_all(&dir).unwrap();
    }
}
