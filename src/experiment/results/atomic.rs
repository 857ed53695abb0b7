//! Writing result files so that a kill at any moment leaves either the old file or the new
//! one: a temporary name in the same folder, fsync, rename, fsync of the folder. With the
//! reliability tests' fault hooks (`RUNNER_FAULT_WRITE_LIMIT`, `RUNNER_FAULT_WRITE_DELAY_MS`).

use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{StoreError, io_err};

pub use crate::files::sync_dir;

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Temporary files start with `.` and contain this, so leftovers are recognised and removed.
pub(super) const TEMP_MARK: &str = ".tmp-";

/// `<host>-<pid>`: unique among the processes that may share a folder on shared storage.
fn process_token() -> &'static str {
    static TOKEN: OnceLock<String> = OnceLock::new();
    TOKEN.get_or_init(|| {
        let host: String = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .unwrap_or_default()
            .chars()
            .filter(|c| c.is_ascii_alphanumeric() || *c == '-')
            .take(64)
            .collect();
        format!("{host}-{}", std::process::id())
    })
}

/// Test hooks for the reliability tests (docs/reliability.md), read once from the environment:
/// `RUNNER_FAULT_WRITE_LIMIT=N` lets this process write N bytes of result files in all and fails
/// the write that goes past it like a full disk (after writing what fits); and
/// `RUNNER_FAULT_WRITE_DELAY_MS=N` pauses N ms in the middle of every result file, so a test
/// can kill the runner while a file is half written.
struct Faults {
    write_limit: Option<u64>,
    write_delay: std::time::Duration,
}

fn faults() -> &'static Faults {
    static FAULTS: OnceLock<Faults> = OnceLock::new();
    FAULTS.get_or_init(|| {
        let var = |name: &str| std::env::var(name).ok().and_then(|v| v.trim().parse().ok());
        Faults {
            write_limit: var("RUNNER_FAULT_WRITE_LIMIT"),
            write_delay: std::time::Duration::from_millis(
                var("RUNNER_FAULT_WRITE_DELAY_MS").unwrap_or(0),
            ),
        }
    })
}

/// Bytes written through [`atomic_write`] so far (for `RUNNER_FAULT_WRITE_LIMIT`).
static WRITTEN: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `f`, honouring the test hooks.
fn write_contents(f: &mut File, bytes: &[u8]) -> std::io::Result<()> {
    let faults = faults();
    let allowed = match faults.write_limit {
        None => bytes.len(),
        Some(limit) => {
            let before = WRITTEN.fetch_add(bytes.len() as u64, Ordering::SeqCst);
            limit.saturating_sub(before).min(bytes.len() as u64) as usize
        }
    };
    let (first, rest) = bytes[..allowed].split_at(allowed / 2);
    f.write_all(first)?;
    if !faults.write_delay.is_zero() {
        f.flush()?;
        std::thread::sleep(faults.write_delay);
    }
    f.write_all(rest)?;
    if allowed < bytes.len() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::StorageFull,
            "No space left on device (RUNNER_FAULT_WRITE_LIMIT)",
        ));
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: temp file in the same folder, fsync, rename, fsync dir.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}{TEMP_MARK}{}-{n}", process_token()));
    let result = (|| {
        let mut f = File::create(&tmp)?;
        write_contents(&mut f, bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path)(e));
    }
    sync_dir(dir);
    Ok(())
}

/// Writes `path` atomically through `write`, which writes a whole file at the path it is given:
/// a temporary name in the same folder that keeps `path`'s extension (a writer may pick the
/// format by it), then fsync, rename, fsync dir. For writers that want a path (the plots' PNG
/// encoder); [`atomic_write`] for bytes. `RUNNER_FAULT_WRITE_DELAY_MS` pauses before the rename.
pub fn atomic_write_via(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), StoreError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}{TEMP_MARK}{}-{n}{ext}", process_token()));
    let result = write(&tmp).and_then(|()| {
        let f = File::open(&tmp).map_err(|e| e.to_string())?;
        f.sync_all().map_err(|e| e.to_string())?;
        drop(f);
        let delay = faults().write_delay;
        if !delay.is_zero() {
            std::thread::sleep(delay);
        }
        std::fs::rename(&tmp, path).map_err(|e| e.to_string())
    });
    if let Err(message) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(StoreError::Io {
            path: path.to_owned(),
            message,
        });
    }
    sync_dir(dir);
    Ok(())
}
