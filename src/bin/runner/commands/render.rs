//! `runner render`: MiniDog6M on film, with MuJoCo's own renderer, headless (EGL, Mesa's
//! software rasteriser): a sequence of a log, or a stand-up of a results folder's cell
//! (re-simulated from its initial state through the same path as the search). GIF with a
//! pure-Rust encoder; MP4 through ffmpeg when it is installed.

use std::path::PathBuf;

use clap::Args;
use minidog::mujoco::render::Renderer;
use minidog::ops::film::encode::write_gif;
use minidog::ops::film::output::{ffmpeg_present, write_atomically, write_mp4};
use minidog::ops::film::shots::{self, CellShots, Shots};
use minidog::ops::film::{Film, Shot};
use minidog::robot::Posture;

use super::AnyError;

#[derive(Args)]
#[command(after_help = "\
Examples:
  runner render results/smoke/logs/V1_original_flat.mcap --sequence 0 --out standup.gif
  runner render --cell V5_original_flat --class Left --out left.gif
  runner render --cell V5_round_flat --class Back --with-knockdown --out back.mp4

From a log, the sequence is executed again from its logged start state on the log's model \
(as `runner replay` does) and filmed. From a cell, the cell's record in --results gives the \
solutions of --class; the class's initial state is recomputed from --experiment (whose \
configuration must be the one the results were computed with) and the shortest solution (or \
--solution K) is filmed, optionally after its knockdown.

Rendering needs EGL and Mesa (no display, no GPU): on Debian/Ubuntu `apt-get install libegl1 \
libegl-mesa0 libgl1-mesa-dri`. MP4 needs ffmpeg on PATH. Exit status 2 on any error.")]
pub struct RenderArgs {
    /// An MCAP log of the runner (results/<name>/logs/<cell>.mcap).
    #[arg(value_name = "LOG.mcap", conflicts_with = "cell")]
    log: Option<PathBuf>,
    /// With a log: the sequence to film (default: sequence 0, the first stand-up, else the
    /// log's first sequence).
    #[arg(long, value_name = "N", requires = "log")]
    sequence: Option<u64>,
    /// A cell of a results folder, e.g. V5_original_flat.
    #[arg(long, value_name = "KEY")]
    cell: Option<String>,
    /// With --cell: the fallen class to stand up from (Head, Left, Right, Back); repeat it to
    /// film several one after another, or give `all` for every class with a solution.
    #[arg(long, requires = "cell", value_parser = class_or_all)]
    class: Vec<Classes>,
    /// With --cell: the results folder holding the cell's record.
    #[arg(long, default_value = "results/full_grid")]
    results: PathBuf,
    /// With --cell: the experiment file the results were computed with.
    #[arg(long, default_value = "experiments/full_grid.yaml")]
    experiment: PathBuf,
    /// With --cell: which of the class's solutions (index in the record's list; default: the
    /// shortest, the first of those).
    #[arg(long, value_name = "K")]
    solution: Option<usize>,
    /// With --cell: film the knockdown that produced the initial state first.
    #[arg(long)]
    with_knockdown: bool,
    /// The film: FILE.gif (pure Rust) or FILE.mp4 (ffmpeg).
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Image width, pixels.
    #[arg(long, default_value_t = 320, value_parser = clap::value_parser!(u32).range(16..=4096))]
    width: u32,
    /// Image height, pixels.
    #[arg(long, default_value_t = 240, value_parser = clap::value_parser!(u32).range(16..=4096))]
    height: u32,
    /// Frames per second of the film (of simulated time: the film plays in real time).
    #[arg(long, default_value_t = 20.0, value_parser = frame_rate)]
    fps: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Classes {
    One(Posture),
    All,
}

fn class_or_all(text: &str) -> Result<Classes, String> {
    if text == "all" {
        return Ok(Classes::All);
    }
    text.parse::<Posture>()
        .map(Classes::One)
        .map_err(|e| format!("{e}, or `all`"))
}

fn frame_rate(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && (1.0..=50.0).contains(&v) => Ok(v),
        _ => Err(format!("'{text}' is not a frame rate from 1 to 50")),
    }
}

enum Format {
    Gif,
    Mp4,
}

pub fn run(args: &RenderArgs) -> Result<(), AnyError> {
    let format = match args.out.extension().and_then(|e| e.to_str()) {
        Some("gif") => Format::Gif,
        Some("mp4") => Format::Mp4,
        _ => {
            return Err(format!(
                "{}: the film must be a .gif or .mp4 file",
                args.out.display()
            )
            .into());
        }
    };
    if matches!(format, Format::Mp4) && !ffmpeg_present() {
        return Err(
            "MP4 needs ffmpeg on PATH (Debian/Ubuntu: apt-get install ffmpeg); a .gif \
                    needs nothing else"
                .into(),
        );
    }
    let Shots {
        model,
        sequences: shots,
        notes,
    } = match (&args.log, &args.cell) {
        (Some(log), None) => shots::from_log(log, args.sequence)?,
        (None, Some(key)) => shots::from_cell(&cell_shots(args, key)?)?,
        _ => {
            return Err(
                "give a LOG.mcap or --cell KEY --class C; see `runner render --help`".into(),
            );
        }
    };
    for note in &notes {
        eprintln!("{note}");
    }
    let started = std::time::Instant::now();
    let mut renderer = Renderer::new(&model.model, args.width, args.height)?;
    let shot = Shot {
        frames_per_second: args.fps,
        ..Shot::default()
    };
    let mut film = Film::new(&mut renderer, shot);
    // Each sequence's end is held a moment: a stand-up's outcome, a knockdown's resting pose.
    for header in &shots {
        film.sequence(&model, header)?;
        film.hold_end();
    }
    let frames = std::mem::take(&mut film.frames);
    let render_s = started.elapsed().as_secs_f64();
    match format {
        Format::Gif => write_atomically(&args.out, |out| {
            write_gif(&frames, args.fps, out).map_err(|e| e.to_string())
        })?,
        Format::Mp4 => write_mp4(&args.out, &frames, args.fps)?,
    }
    let bytes = std::fs::metadata(&args.out).map(|m| m.len()).unwrap_or(0);
    outln!(
        "{}: {} frames of {}×{} at {} frames/s ({:.1} s of film), {:.0} kB; rendered at {:.1} \
         frames/s",
        args.out.display(),
        frames.len(),
        args.width,
        args.height,
        args.fps,
        frames.len() as f64 / args.fps,
        bytes as f64 / 1000.0,
        frames.len() as f64 / render_s.max(1e-9)
    );
    Ok(())
}

/// What `--cell KEY` with its options asks to film.
fn cell_shots<'a>(args: &'a RenderArgs, key: &'a str) -> Result<CellShots<'a>, AnyError> {
    if args.class.is_empty() {
        return Err("--cell needs --class C (Head, Left, Right, Back or all)".into());
    }
    let classes = (!args.class.contains(&Classes::All)).then(|| {
        args.class
            .iter()
            .filter_map(|c| match c {
                Classes::One(p) => Some(*p),
                Classes::All => None,
            })
            .collect()
    });
    Ok(CellShots {
        results: &args.results,
        experiment: &args.experiment,
        key,
        classes,
        solution: args.solution,
        with_knockdown: args.with_knockdown,
    })
}
