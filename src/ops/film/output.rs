//! Writing a film, atomically either way (an interrupted or failed film leaves no file under
//! its name, and no temporary one): a GIF with the pure-Rust encoder, an MP4 through ffmpeg,
//! which writes a temporary name beside it that is renamed when ffmpeg succeeds.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::process::{Command, Stdio};

use crate::experiment::results::atomic_write_via;
use crate::mujoco::render::Image;

/// Writes `path` through `write`, which writes the whole film, with the results' atomic
/// write ([`atomic_write_via`]: a temporary file beside it, synced, renamed; removed on any
/// failure), after making its folder.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> Result<(), String>,
) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    atomic_write_via(path, |tmp| {
        let mut out = BufWriter::new(File::create(tmp).map_err(|e| e.to_string())?);
        write(&mut out)?;
        out.flush().map_err(|e| e.to_string())
    })
    .map_err(|e| e.to_string())
}

/// Whether `ffmpeg` runs (MP4 films need it).
pub fn ffmpeg_present() -> bool {
    Command::new("ffmpeg")
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Encodes `frames` as an MP4 at `path` through ffmpeg (H.264, yuv420p), atomically: ffmpeg
/// writes a temporary name beside `path` ([`atomic_write_via`]), renamed only on success.
pub fn write_mp4(path: &Path, frames: &[Image], fps: f64) -> Result<(), String> {
    let first = frames.first().ok_or("no frames to write".to_owned())?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    atomic_write_via(path, |tmp| encode_mp4(tmp, first, frames, fps)).map_err(|e| e.to_string())
}

/// Runs ffmpeg on `frames`, writing `out` (MP4 whatever its name).
fn encode_mp4(out: &Path, first: &Image, frames: &[Image], fps: f64) -> Result<(), String> {
    let mut child = Command::new("ffmpeg")
        .args([
            "-loglevel",
            "error",
            "-y",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-s",
        ])
        .arg(format!("{}x{}", first.width, first.height))
        .args(["-r", &fps.to_string(), "-i", "-"])
        .args([
            "-pix_fmt",
            "yuv420p",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-f",
            "mp4",
        ])
        .arg(out)
        .stdin(Stdio::piped())
        .spawn()
        .map_err(|e| format!("ffmpeg: {e}"))?;
    let mut stdin = child.stdin.take().expect("piped");
    // A write error (ffmpeg gone) is reported after its exit status, which says more.
    let fed = frames.iter().try_for_each(|f| stdin.write_all(&f.rgb));
    drop(stdin);
    let status = child.wait().map_err(|e| format!("ffmpeg: {e}"))?;
    if !status.success() {
        return Err(format!("ffmpeg failed ({status})"));
    }
    fed.map_err(|e| format!("ffmpeg: {e}"))
}
