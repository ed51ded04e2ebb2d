//! Writing results: atomic whole files, the per-episode JSON-lines log, and the
//! lock that keeps two runs out of one output folder.
//!
//! Whole files go to a fresh temporary name beside the target (created
//! exclusively, removed again on any failure) and are renamed into place, so an
//! interrupted run never leaves a half-written file. Nothing but a regular file
//! is ever replaced: a symlink, FIFO, device node or directory at an output
//! path is refused. The episode log is appended and flushed line by line.
//! Every error names the path it concerns.

use std::fs::{self, File, OpenOptions};
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// The name of the lock file in an output folder.
pub const LOCK_FILE: &str = ".preshape.lock";

/// The files `haptic`, `learn` and `compare` write into their output folder.
pub const RUN_FILES: [&str; 11] = [
    "episodes.jsonl",
    "learner.json",
    "summary.json",
    "histograms.csv",
    "histograms.png",
    "learning_curve.csv",
    "learning_curve.png",
    "features.png",
    "reach_model.json",
    "reach_report.json",
    "reach_maps.png",
];

/// Why an output could not be written; always names the path.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Something other than a regular file is in the way.
    #[error("{}: is {kind}, not a regular file; refusing to replace it", path.display())]
    NotRegular {
        /// The output path.
        path: PathBuf,
        /// What is there ("a symlink", "a FIFO", …).
        kind: &'static str,
    },
    /// The output folder exists but is not a directory.
    #[error("{}: is not a directory", path.display())]
    NotADirectory {
        /// The folder.
        path: PathBuf,
    },
    /// Another run holds the folder's lock.
    #[error("{}: the output folder is in use by another preshape run (PID {pid})", path.display())]
    Locked {
        /// The folder.
        path: PathBuf,
        /// The holder's process id as written in the lock file ("unknown" if unreadable).
        pid: String,
    },
    /// An operating-system error.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path concerned.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The content could not be encoded.
    #[error("{}: cannot encode: {reason}", path.display())]
    Encode {
        /// The output path.
        path: PathBuf,
        /// The encoder's reason.
        reason: String,
    },
}

impl OutputError {
    /// An I/O error at `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io { path: path.to_path_buf(), source }
    }

    /// Whether the error lies in the output location the user chose (exit code 2:
    /// not a regular file, not a directory, locked, not writable) rather than in
    /// the run (exit code 1: disk full, I/O failure).
    pub fn is_bad_input(&self) -> bool {
        use std::io::ErrorKind as K;
        match self {
            Self::NotRegular { .. } | Self::NotADirectory { .. } | Self::Locked { .. } => true,
            Self::Io { source, .. } => matches!(
                source.kind(),
                K::PermissionDenied | K::ReadOnlyFilesystem | K::NotADirectory | K::IsADirectory | K::InvalidFilename
            ),
            Self::Encode { .. } => false,
        }
    }
}

fn describe(ft: fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_symlink() {
        "a symlink"
    } else if ft.is_dir() {
        "a directory"
    } else if ft.is_fifo() {
        "a FIFO"
    } else if ft.is_char_device() {
        "a character device"
    } else if ft.is_block_device() {
        "a block device"
    } else if ft.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Succeeds when nothing is at `path` or a regular file is (never following a symlink).
pub fn check_replaceable(path: &Path) -> Result<(), OutputError> {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(()),
        Ok(m) => Err(OutputError::NotRegular { path: path.to_path_buf(), kind: describe(m.file_type()) }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(OutputError::io(path, e)),
    }
}

/// Creates the folder `dir` (and its parents) if needed; it must end up a directory.
pub fn ensure_dir(dir: &Path) -> Result<(), OutputError> {
    if dir.as_os_str().is_empty() {
        return Ok(());
    }
    match fs::metadata(dir) {
        Ok(m) if m.is_dir() => return Ok(()),
        Ok(_) => return Err(OutputError::NotADirectory { path: dir.to_path_buf() }),
        Err(_) => {}
    }
    fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))
}

/// Creates the parent folder of the file `path` if needed.
pub fn ensure_parent(path: &Path) -> Result<(), OutputError> {
    match path.parent() {
        Some(d) => ensure_dir(d),
        None => Ok(()),
    }
}

/// Writes `bytes` to `path` atomically (exclusive temporary file, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    check_replaceable(path)?;
    let tmp = temp_name(path);
    let result = (|| {
        let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        OutputError::io(path, e)
    })
}

/// Serialises `value` as pretty JSON into `path`, atomically.
pub fn write_json_atomic(path: &Path, value: &impl Serialize) -> Result<(), OutputError> {
    let mut text = serde_json::to_vec_pretty(value)
        .map_err(|e| OutputError::Encode { path: path.to_path_buf(), reason: e.to_string() })?;
    text.push(b'\n');
    write_atomic(path, &text)
}

/// Serialises `value` as compact JSON (no indentation) into `path`, atomically; returns the
/// bytes written. Floats keep their exact value (`serde_json`'s `float_roundtrip`).
pub fn write_json_compact_atomic(path: &Path, value: &impl Serialize) -> Result<u64, OutputError> {
    let mut text = serde_json::to_vec(value)
        .map_err(|e| OutputError::Encode { path: path.to_path_buf(), reason: e.to_string() })?;
    text.push(b'\n');
    write_atomic(path, &text)?;
    Ok(text.len() as u64)
}

/// Saves a PNG atomically.
pub fn write_png_atomic<P, C>(path: &Path, img: &image::ImageBuffer<P, C>) -> Result<(), OutputError>
where
    P: image::PixelWithColorType,
    [P::Subpixel]: image::EncodableLayout,
    C: std::ops::Deref<Target = [P::Subpixel]>,
{
    let mut bytes = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| OutputError::Encode { path: path.to_path_buf(), reason: e.to_string() })?;
    write_atomic(path, &bytes)
}

fn temp_name(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{}.{n}.tmp", std::process::id()))
}

/// An exclusive advisory lock on an output folder, held until dropped (or the
/// process ends). The lock file holds the holder's PID.
#[derive(Debug)]
pub struct OutLock {
    _file: File,
}

impl OutLock {
    /// Takes the lock of `dir` ([`OutLock::acquire`]) and checks, before any
    /// work, that each of `files` in it is absent or a regular file.
    pub fn acquire_for(dir: &Path, files: &[&str]) -> Result<Self, OutputError> {
        let lock = Self::acquire(dir)?;
        for f in files {
            check_replaceable(&dir.join(f))?;
        }
        Ok(lock)
    }

    /// Creates `dir` if needed and takes its lock, or fails naming the holder's PID.
    pub fn acquire(dir: &Path) -> Result<Self, OutputError> {
        ensure_dir(dir)?;
        let path = dir.join(LOCK_FILE);
        check_replaceable(&path)?;
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| OutputError::io(&path, e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                let mut pid = String::new();
                let _ = file.read_to_string(&mut pid);
                let pid = pid.trim();
                let pid = if pid.is_empty() { "unknown".to_string() } else { pid.to_string() };
                return Err(OutputError::Locked { path: dir.to_path_buf(), pid });
            }
            Err(fs::TryLockError::Error(e)) => return Err(OutputError::io(&path, e)),
        }
        let write_pid = |f: &mut File| -> std::io::Result<()> {
            f.set_len(0)?;
            f.seek(SeekFrom::Start(0))?;
            writeln!(f, "{}", std::process::id())?;
            f.flush()
        };
        write_pid(&mut file).map_err(|e| OutputError::io(&path, e))?;
        remove_stale_temporaries(dir);
        Ok(Self { _file: file })
    }
}

/// Removes the temporaries a killed run left in `dir` (regular files named
/// `.NAME.PID.N.tmp`); only called while holding the folder's lock, so no
/// other run is writing them.
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') && name.ends_with(".tmp") && e.file_type().is_ok_and(|t| t.is_file()) {
            let _ = fs::remove_file(e.path());
        }
    }
}

/// An append-only JSON-lines file, flushed after every record.
pub struct JsonlWriter {
    file: File,
    path: PathBuf,
    bytes: u64,
    lines: u64,
    hash: LogHash,
}

impl JsonlWriter {
    /// Creates (truncating) the log at `path`.
    pub fn create(path: &Path) -> Result<Self, OutputError> {
        check_replaceable(path)?;
        let file = File::create(path).map_err(|e| OutputError::io(path, e))?;
        Ok(Self { file, path: path.to_path_buf(), bytes: 0, lines: 0, hash: LogHash::new() })
    }

    /// Opens the log at `path` for appending after its first `prefix.bytes` bytes
    /// (anything after them, such as a torn line or episodes the checkpoint does
    /// not cover, is cut off in place).
    pub fn resume(path: &Path, prefix: &LogPrefix) -> Result<Self, OutputError> {
        check_replaceable(path)?;
        let io = |e| OutputError::io(path, e);
        let file = OpenOptions::new().write(true).open(path).map_err(io)?;
        file.set_len(prefix.bytes).map_err(io)?;
        let file = OpenOptions::new().append(true).open(path).map_err(io)?;
        Ok(Self { file, path: path.to_path_buf(), bytes: prefix.bytes, lines: prefix.lines, hash: prefix.hash })
    }

    /// Appends one record as a line and flushes it to the OS.
    pub fn append(&mut self, record: &impl Serialize) -> Result<(), OutputError> {
        let mut line = serde_json::to_vec(record)
            .map_err(|e| OutputError::Encode { path: self.path.clone(), reason: e.to_string() })?;
        line.push(b'\n');
        self.file.write_all(&line).map_err(|e| OutputError::io(&self.path, e))?;
        self.file.flush().map_err(|e| OutputError::io(&self.path, e))?;
        self.bytes += line.len() as u64;
        self.lines += 1;
        self.hash.update(&line);
        Ok(())
    }

    /// What the log holds so far.
    pub fn prefix(&self) -> LogPrefix {
        LogPrefix { lines: self.lines, bytes: self.bytes, hash: self.hash }
    }
}

/// A 64-bit FNV-1a hash, streamed (stable across platforms and releases).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogHash(u64);

impl LogHash {
    /// The hash of nothing.
    pub fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    /// Adds `bytes`.
    pub fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    /// The hash as 16 hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

impl Default for LogHash {
    fn default() -> Self {
        Self::new()
    }
}

/// The FNV-1a hash of `bytes`, as 16 hex digits.
pub fn fingerprint(bytes: &[u8]) -> String {
    let mut h = LogHash::new();
    h.update(bytes);
    h.hex()
}

/// The first `lines` complete lines of a log: their byte length and hash.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogPrefix {
    /// Complete lines.
    pub lines: u64,
    /// Their length in bytes.
    pub bytes: u64,
    /// Their hash.
    pub hash: LogHash,
}

/// Reads up to `max_lines` complete lines of the JSON-lines file at `path`,
/// parsed, with the prefix they occupy; stops early at a torn or unparsable line.
pub fn read_jsonl_prefix<T: DeserializeOwned>(path: &Path, max_lines: u64) -> Result<(Vec<T>, LogPrefix), OutputError> {
    let io = |e| OutputError::io(path, e);
    let mut reader = BufReader::new(File::open(path).map_err(io)?);
    let mut records = Vec::new();
    let mut prefix = LogPrefix { lines: 0, bytes: 0, hash: LogHash::new() };
    let mut line = Vec::new();
    while prefix.lines < max_lines {
        line.clear();
        let n = reader.read_until(b'\n', &mut line).map_err(io)?;
        if n == 0 || line.last() != Some(&b'\n') {
            break;
        }
        match serde_json::from_slice(&line) {
            Ok(r) => records.push(r),
            Err(_) => break,
        }
        prefix.lines += 1;
        prefix.bytes += n as u64;
        prefix.hash.update(&line);
    }
    Ok((records, prefix))
}

#[cfg(test)]
#[path = "output_tests.rs"]
mod tests;
