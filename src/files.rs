//! Reading the files a user names (experiment, gait and vocabularies files, MJCF folders,
//! exports, logs): regular files only, and no more than a stated size, so that a FIFO, a
//! device such as /dev/zero or /dev/urandom, or a directory is refused at once instead of
//! hanging the runner or reading until memory runs out (docs/reliability.md).
//!
//! The file is opened without blocking (a FIFO's open would otherwise wait for a writer) and
//! its type is read from the open file, so nothing can swap it between the check and the read.
//! No layer below: any module may use it.

use std::fmt;
use std::io::Read;
use std::path::Path;

/// The most a YAML, MJCF or JSON input is read up to.
pub const TEXT_LIMIT: u64 = 64 << 20;
/// The most an MCAP log is read up to (a log of the paper's full grid is a few MB per cell).
pub const LOG_LIMIT: u64 = 4 << 30;

/// Why a file was not read. Displayed without its path: callers name it.
#[derive(Debug)]
pub enum ReadError {
    /// Not a regular file: what it is ("a FIFO", "a character device", …).
    NotRegular(&'static str),
    TooLarge {
        limit: u64,
    },
    /// Text that is not UTF-8: where the first bad byte is.
    NotUtf8 {
        offset: usize,
        line: usize,
        column: usize,
    },
    Io(std::io::Error),
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::NotRegular(what) => write!(
                f,
                "not a regular file ({what}); the runner reads inputs only from regular files"
            ),
            ReadError::TooLarge { limit } => write!(
                f,
                "larger than {} MiB, the most the runner reads of such a file; is it the file \
                 you meant?",
                limit >> 20
            ),
            ReadError::NotUtf8 {
                offset,
                line,
                column,
            } => write!(
                f,
                "{line}:{column}: not UTF-8 text (the first invalid byte is at offset \
                 {offset}); save the file as UTF-8"
            ),
            ReadError::Io(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for ReadError {}

impl From<std::io::Error> for ReadError {
    fn from(e: std::io::Error) -> Self {
        ReadError::Io(e)
    }
}

/// What a non-regular file is, in words.
fn kind(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a plain file"
    }
}

/// The bytes of the regular file `path`, at most `limit` of them.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    use std::os::unix::fs::OpenOptionsExt;
    /// O_NONBLOCK on Linux: opening a FIFO returns at once instead of waiting for a writer;
    /// it changes nothing for a regular file.
    const O_NONBLOCK: i32 = 0o4000;
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(O_NONBLOCK)
        .open(path)?;
    let meta = file.metadata()?;
    if !meta.file_type().is_file() {
        return Err(ReadError::NotRegular(kind(meta.file_type())));
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge { limit });
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // The length can grow while reading: read one byte past the limit to tell.
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    Ok(bytes)
}

/// The text of the regular file `path` (UTF-8), at most `limit` bytes.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    String::from_utf8(read_bytes(path, limit)?).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..offset];
        let line = before.iter().filter(|b| **b == b'\n').count() + 1;
        let start = before
            .iter()
            .rposition(|b| *b == b'\n')
            .map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&before[start..]).chars().count() + 1;
        ReadError::NotUtf8 {
            offset,
            line,
            column,
        }
    })
}

/// Makes a folder's entries (a rename) durable. Best effort: not every filesystem can.
pub fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_files_are_read_and_others_refused() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("a.yaml");
        std::fs::write(&f, "name: x\n").unwrap();
        assert_eq!(read_text(&f, TEXT_LIMIT).unwrap(), "name: x\n");
        let e = read_bytes(dir.path(), TEXT_LIMIT).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        let e = read_bytes(Path::new("/dev/zero"), TEXT_LIMIT).unwrap_err();
        assert!(e.to_string().contains("a character device"), "{e}");
        let fifo = dir.path().join("fifo");
        assert!(
            std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .unwrap()
                .success()
        );
        let e = read_bytes(&fifo, TEXT_LIMIT).unwrap_err();
        assert!(e.to_string().contains("a FIFO"), "{e}");
        std::fs::write(&f, vec![b'x'; 11]).unwrap();
        assert!(matches!(
            read_bytes(&f, 10),
            Err(ReadError::TooLarge { limit: 10 })
        ));
        std::fs::write(&f, b"ab\ncd\xffe").unwrap();
        let e = read_text(&f, TEXT_LIMIT).unwrap_err();
        assert!(e.to_string().starts_with("2:3: not UTF-8"), "{e}");
        assert!(e.to_string().contains("offset 5"), "{e}");
    }
}
