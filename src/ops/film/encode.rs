//! Pure-Rust encoders for the frames of [`crate::mujoco::render`]'s headless renderer: GIF
//! animations and PNG stills.
//!
//! A GIF gets one palette for the whole animation (NeuQuant, trained on a sample of its frames),
//! so colours do not flicker from frame to frame; after the first frame each frame holds only the
//! rectangle that changed, its unchanged pixels transparent, which the LZW coder squeezes to
//! almost nothing.

use std::io::Write;

use crate::mujoco::render::Image;

/// NeuQuant's sampling factor: 1 learns from every sampled pixel (best, slowest), 30 from one in
/// 30. 10 is its authors' compromise.
const NEUQUANT_SAMPLE_FACTOR: i32 = 10;

/// Frames NeuQuant learns the palette from, spread evenly over the animation.
const PALETTE_FRAMES: usize = 12;

/// Palette entries for colours; the last of the 256 is the transparent "unchanged" index.
const COLOURS: usize = 255;
const TRANSPARENT: u8 = 255;

/// GIF players show delays under 2 centiseconds as 10: 50 frames a second is the most a GIF can
/// ask for.
pub const GIF_MAX_FPS: f64 = 50.0;

/// Errors from encoding images.
#[derive(Debug, thiserror::Error)]
pub enum EncodeError {
    #[error("an animation needs at least one frame")]
    NoFrames,
    #[error("frame {index} is {width}×{height}, the first is {first_width}×{first_height}")]
    SizeMismatch {
        index: usize,
        width: u32,
        height: u32,
        first_width: u32,
        first_height: u32,
    },
    #[error("a {width}×{height} image has {len} bytes of RGB, not 3·width·height")]
    BadImage { width: u32, height: u32, len: usize },
    #[error("GIF images are at most 65535 pixels a side, not {width}×{height}")]
    TooLarge { width: u32, height: u32 },
    #[error("{0} frames a second: a GIF plays between 0 (exclusive) and {GIF_MAX_FPS}")]
    FrameRate(f64),
    #[error("GIF encoding failed: {0}")]
    Gif(#[from] gif::EncodingError),
    #[error("PNG encoding failed: {0}")]
    Png(#[from] png::EncodingError),
}

fn check_image(image: &Image) -> Result<(), EncodeError> {
    let expected = 3 * image.width as usize * image.height as usize;
    if image.rgb.len() != expected || image.width == 0 || image.height == 0 {
        return Err(EncodeError::BadImage {
            width: image.width,
            height: image.height,
            len: image.rgb.len(),
        });
    }
    Ok(())
}

/// Writes `frames` as a looping GIF animation played at `frames_per_second` (at most
/// [`GIF_MAX_FPS`]; delays are whole centiseconds, rounded so that the animation's length is
/// right however they round).
pub fn write_gif(
    frames: &[Image],
    frames_per_second: f64,
    out: &mut impl Write,
) -> Result<(), EncodeError> {
    let first = frames.first().ok_or(EncodeError::NoFrames)?;
    for (index, frame) in frames.iter().enumerate() {
        check_image(frame)?;
        if (frame.width, frame.height) != (first.width, first.height) {
            return Err(EncodeError::SizeMismatch {
                index,
                width: frame.width,
                height: frame.height,
                first_width: first.width,
                first_height: first.height,
            });
        }
    }
    let (Ok(width), Ok(height)) = (u16::try_from(first.width), u16::try_from(first.height)) else {
        return Err(EncodeError::TooLarge {
            width: first.width,
            height: first.height,
        });
    };
    if !(frames_per_second > 0.0 && frames_per_second <= GIF_MAX_FPS) {
        return Err(EncodeError::FrameRate(frames_per_second));
    }

    let quantizer = palette(frames);
    let mut colour_map = quantizer.color_map_rgb();
    colour_map.resize(3 * (COLOURS + 1), 0);
    let mut encoder = gif::Encoder::new(&mut *out, width, height, &colour_map)?;
    encoder.set_repeat(gif::Repeat::Infinite)?;

    let w = width as usize;
    let mut shown: Vec<u8> = Vec::new();
    for (i, frame) in frames.iter().enumerate() {
        let indices = index_image(&quantizer, frame);
        let delay = (centiseconds(i + 1, frames_per_second) - centiseconds(i, frames_per_second))
            .max(2) as u16;
        let mut gif_frame = if i == 0 {
            gif::Frame {
                width,
                height,
                buffer: indices.as_slice().into(),
                ..gif::Frame::default()
            }
        } else {
            changed_rectangle(&shown, &indices, w)
        };
        gif_frame.delay = delay;
        gif_frame.dispose = gif::DisposalMethod::Keep;
        encoder.write_frame(&gif_frame)?;
        shown = indices;
    }
    encoder.into_inner()?;
    Ok(())
}

/// Centiseconds from the start to frame `i`, rounded.
fn centiseconds(i: usize, frames_per_second: f64) -> u64 {
    (100.0 * i as f64 / frames_per_second).round() as u64
}

/// NeuQuant trained on up to [`PALETTE_FRAMES`] frames spread over the animation.
fn palette(frames: &[Image]) -> color_quant::NeuQuant {
    let step = frames.len().div_ceil(PALETTE_FRAMES).max(1);
    let rgba: Vec<u8> = frames
        .iter()
        .step_by(step)
        .flat_map(|f| f.pixels())
        .flat_map(|[r, g, b]| [r, g, b, 255])
        .collect();
    color_quant::NeuQuant::new(NEUQUANT_SAMPLE_FACTOR, COLOURS, &rgba)
}

fn index_image(quantizer: &color_quant::NeuQuant, image: &Image) -> Vec<u8> {
    let mut last: Option<([u8; 3], u8)> = None;
    image
        .pixels()
        .map(|rgb| match last {
            // Runs of one colour (background, floor) are common.
            Some((colour, index)) if colour == rgb => index,
            _ => {
                let index = quantizer.index_of(&[rgb[0], rgb[1], rgb[2], 255]) as u8;
                last = Some((rgb, index));
                index
            }
        })
        .collect()
}

/// The smallest rectangle holding every pixel that differs from `shown`, pixels that do not
/// differ made transparent; a single transparent pixel when nothing changed.
fn changed_rectangle(shown: &[u8], next: &[u8], width: usize) -> gif::Frame<'static> {
    let height = next.len() / width;
    let (mut left, mut right, mut top, mut bottom) = (width, 0, height, 0);
    for y in 0..height {
        let row = y * width..(y + 1) * width;
        let (a, b) = (&shown[row.clone()], &next[row]);
        if let Some(x0) = (0..width).find(|&x| a[x] != b[x]) {
            let x1 = (0..width).rfind(|&x| a[x] != b[x]).unwrap_or(x0);
            left = left.min(x0);
            right = right.max(x1 + 1);
            top = top.min(y);
            bottom = y + 1;
        }
    }
    if left >= right {
        return gif::Frame {
            width: 1,
            height: 1,
            transparent: Some(TRANSPARENT),
            buffer: vec![TRANSPARENT].into(),
            ..gif::Frame::default()
        };
    }
    let mut buffer = Vec::with_capacity((right - left) * (bottom - top));
    for y in top..bottom {
        for x in left..right {
            let i = y * width + x;
            buffer.push(if shown[i] == next[i] {
                TRANSPARENT
            } else {
                next[i]
            });
        }
    }
    gif::Frame {
        left: left as u16,
        top: top as u16,
        width: (right - left) as u16,
        height: (bottom - top) as u16,
        transparent: Some(TRANSPARENT),
        buffer: buffer.into(),
        ..gif::Frame::default()
    }
}

/// Writes `image` as an 8-bit RGB PNG.
pub fn write_png(image: &Image, out: &mut impl Write) -> Result<(), EncodeError> {
    check_image(image)?;
    let mut encoder = png::Encoder::new(out, image.width, image.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(&image.rgb)?;
    writer.finish()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 64×48 gradient with a square at `x`.
    fn picture(x: u32) -> Image {
        let (width, height) = (64, 48);
        let mut rgb = Vec::new();
        for py in 0..height {
            for px in 0..width {
                let inside = (x..x + 10).contains(&px) && (20..30).contains(&py);
                rgb.extend(if inside {
                    [200, 30, 30]
                } else {
                    [(px * 4) as u8, (py * 5) as u8, 120]
                });
            }
        }
        Image { width, height, rgb }
    }

    #[test]
    fn gif_round_trips_size_frames_and_timing() {
        let frames: Vec<Image> = (0..7).map(|i| picture(4 * i)).collect();
        let mut bytes = Vec::new();
        write_gif(&frames, 30.0, &mut bytes).unwrap();
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes.as_slice()).unwrap();
        assert_eq!((decoder.width(), decoder.height()), (64, 48));
        let mut delays = Vec::new();
        let mut canvas = vec![0u8; 64 * 48 * 4];
        let mut last = Vec::new();
        while let Some(frame) = decoder.read_next_frame().unwrap() {
            delays.push(frame.delay);
            for y in 0..frame.height as usize {
                for x in 0..frame.width as usize {
                    let src = 4 * (y * frame.width as usize + x);
                    if frame.buffer[src + 3] == 0 {
                        continue;
                    }
                    let dst = 4 * ((frame.top as usize + y) * 64 + frame.left as usize + x);
                    canvas[dst..dst + 4].copy_from_slice(&frame.buffer[src..src + 4]);
                }
            }
            last = canvas.clone();
        }
        assert_eq!(delays.len(), 7);
        // 30 fps: 3, 4, 3, 3, 4, 3, 3 centiseconds, 23 in all (7 / 30 s).
        assert_eq!(delays.iter().map(|&d| d as u32).sum::<u32>(), 23);
        // The composed last frame shows the square where the last picture has it.
        let at = |x: usize, y: usize| &last[4 * (y * 64 + x)..4 * (y * 64 + x) + 3];
        let red = at(24 + 5, 25);
        assert!(red[0] > 150 && red[1] < 80, "{red:?}");
        let background = at(5, 5);
        assert!(background[0] < 60 && background[2] > 90, "{background:?}");
    }

    #[test]
    fn gif_rejects_bad_input() {
        let mut sink = Vec::new();
        assert!(matches!(
            write_gif(&[], 10.0, &mut sink),
            Err(EncodeError::NoFrames)
        ));
        let frames = [picture(0), picture(1)];
        for fps in [0.0, -1.0, 60.0, f64::NAN] {
            assert!(matches!(
                write_gif(&frames, fps, &mut sink),
                Err(EncodeError::FrameRate(_))
            ));
        }
        let small = Image {
            width: 2,
            height: 2,
            rgb: vec![0; 12],
        };
        assert!(matches!(
            write_gif(&[picture(0), small], 10.0, &mut sink),
            Err(EncodeError::SizeMismatch { index: 1, .. })
        ));
        let broken = Image {
            width: 2,
            height: 2,
            rgb: vec![0; 11],
        };
        assert!(matches!(
            write_png(&broken, &mut sink),
            Err(EncodeError::BadImage { .. })
        ));
    }

    #[test]
    fn png_has_the_signature_and_size() {
        let mut bytes = Vec::new();
        write_png(&picture(3), &mut bytes).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        let decoder = png::Decoder::new(bytes.as_slice());
        let reader = decoder.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (64, 48));
    }
}
