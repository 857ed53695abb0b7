//! Writing a film: GIF with the pure-Rust encoder, MP4 through ffmpeg; a temporary file renamed
//! into place, so an interrupted film leaves no half-written file under its name.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use crate::mujoco::render::Image;

/// Writes through `write` into a temporary file beside `path`, then renames it.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> Result<(), String>,
) -> Result<(), String> {
    let shown = path.display();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let tmp = path.with_file_name(name);
    let file = std::fs::File::create(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
    let mut out = std::io::BufWriter::new(file);
    let written = write(&mut out).and_then(|()| out.flush().map_err(|e| e.to_string()));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(format!("{shown}: {e}"));
    }
    // A failed rename (the target is a directory, say) leaves no .partial behind either.
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{shown}: {e}")
    })?;
    Ok(())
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

/// Encodes `frames` as an MP4 at `path` through ffmpeg (H.264, yuv420p).
pub fn write_mp4(path: &Path, frames: &[Image], fps: f64) -> Result<(), String> {
    let first = frames.first().ok_or("no frames to write".to_owned())?;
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
        ])
        .arg(path)
        .stdin(Stdio::piped())
        .spawn()
        .map_err(|e| format!("ffmpeg: {e}"))?;
    let mut stdin = child.stdin.take().expect("piped");
    for f in frames {
        stdin
            .write_all(&f.rgb)
            .map_err(|e| format!("ffmpeg: {e}"))?;
    }
    drop(stdin);
    let status = child.wait().map_err(|e| format!("ffmpeg: {e}"))?;
    if !status.success() {
        return Err(format!(
            "ffmpeg failed ({status}) writing {}",
            path.display()
        ));
    }
    Ok(())
}
