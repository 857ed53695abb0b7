//! `runner render`: MiniDog6M on film, with MuJoCo's own renderer, headless (EGL, Mesa's
//! software rasteriser): a sequence of a log, or a stand-up of a results folder's cell
//! (re-simulated from its initial state through the same path as the search). GIF with a
//! pure-Rust encoder; MP4 through ffmpeg when it is installed.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Arc;

use clap::Args;
use minidog::cell;
use minidog::experiment::log::recipe::{LoggedCell, Recipe, RecipeStep, SequenceHeader};
use minidog::experiment::results::Stored;
use minidog::experiment::{CellId, Experiment, ModelCache};
use minidog::ops::film::{Film, Shot};
use minidog::paper::PaperCells;
use minidog::render::{Image, Renderer};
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
    let (model, shots) = match (&args.log, &args.cell) {
        (Some(log), None) => from_log(log, args.sequence)?,
        (None, Some(key)) => from_cell(args, key)?,
        _ => {
            return Err(
                "give a LOG.mcap or --cell KEY --class C; see `runner render --help`".into(),
            );
        }
    };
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
            minidog::render::write_gif(&frames, args.fps, out).map_err(|e| e.to_string())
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

type Shots = (Arc<minidog::robot::RobotModel>, Vec<SequenceHeader>);

fn from_log(path: &Path, sequence: Option<u64>) -> Result<Shots, AnyError> {
    let shown = path.display();
    let bytes = minidog::files::read_bytes(path, minidog::files::LOG_LIMIT)
        .map_err(|e| format!("{shown}: {e}"))?;
    let cell = LoggedCell::parse(&bytes).map_err(|e| format!("{shown}: {e}"))?;
    let model = cell.model().map_err(|e| format!("{shown}: {e}"))?;
    let chosen = match sequence {
        Some(id) => cell.sequences.iter().find(|s| s.id == id),
        None => cell
            .sequences
            .iter()
            .find(|s| s.id == 0)
            .or(cell.sequences.first()),
    };
    let chosen = chosen.ok_or_else(|| {
        let ids: Vec<String> = cell.sequences.iter().map(|s| s.id.to_string()).collect();
        format!(
            "{shown}: no sequence {}; the log has {}",
            sequence.map_or_else(|| "at all".to_owned(), |s| s.to_string()),
            if ids.is_empty() {
                "none".into()
            } else {
                ids.join(", ")
            }
        )
    })?;
    Ok((model, vec![chosen.header.clone()]))
}

fn from_cell(args: &RenderArgs, key: &str) -> Result<Shots, AnyError> {
    if args.class.is_empty() {
        return Err("--cell needs --class C (Head, Left, Right, Back or all)".into());
    }
    let record_path = args.results.join("cells").join(format!("{key}.json"));
    let shown = record_path.display();
    let bytes = minidog::files::read_bytes(&record_path, minidog::files::TEXT_LIMIT)
        .map_err(|e| format!("{shown}: {e}"))?;
    let record: serde_json::Value =
        serde_json::from_slice(&bytes).map_err(|e| format!("{shown}: {e}"))?;
    let exp = Experiment::load(&args.experiment)?;
    let id: CellId = serde_json::from_value(record["cell"].clone())
        .map_err(|e| format!("{shown}: the record's cell: {e}"))?;
    let computer = PaperCells::new(&exp)?;
    let models = ModelCache::for_experiment(&exp);
    let hash = minidog::experiment::config_hash(&exp, &models, &computer);
    if record["config_hash"].as_str() != Some(hash.as_str()) {
        return Err(format!(
            "{shown} was computed with another configuration than {} (config hash {} vs {}): \
             pass the experiment file of these results with --experiment",
            args.experiment.display(),
            record["config_hash"],
            hash
        )
        .into());
    }
    // Only a record whose digest matches its content: an edited one is refused.
    if let Some(why) = Stored::judge(&bytes, &hash, &id).refusal(&args.results) {
        return Err(format!("{shown}: {why}").into());
    }
    if !id.ground.is_flat() {
        return Err(format!("{key}: filming from a cell needs a flat cell (its solutions)").into());
    }
    let solutions_of = |class: Posture| -> Vec<Vec<String>> {
        let position = &record["result"]["initial_positions"][class.to_string()];
        serde_json::from_value(position["solutions"].clone()).unwrap_or_default()
    };
    let classes: Vec<Posture> = if args.class.contains(&Classes::All) {
        Posture::FALLEN
            .into_iter()
            .filter(|&c| !solutions_of(c).is_empty())
            .collect()
    } else {
        args.class
            .iter()
            .filter_map(|c| match c {
                Classes::One(p) => Some(*p),
                Classes::All => None,
            })
            .collect()
    };
    if classes.is_empty() {
        return Err(format!("{key}: no class has a solution").into());
    }
    let vocabulary = computer.vocabulary_named(&id.vocabulary).ok_or_else(|| {
        format!(
            "{key}: vocabulary {} is not in the experiment",
            id.vocabulary
        )
    })?;
    let model = models.get(id.head, id.ground)?;
    let settings = computer.settings();
    let prepared = cell::initial_states_and_bank(&model, &exp.gait, settings, exp.seed, false)?;
    let mut shots = Vec::new();
    for class in classes {
        let solutions = solutions_of(class);
        if solutions.is_empty() {
            return Err(format!("{key}: no solution stands up from {class}").into());
        }
        let k = match args.solution {
            Some(k) if k < solutions.len() => k,
            Some(k) => {
                return Err(format!(
                    "{key}: {class} has {} solutions; --solution {k}",
                    solutions.len()
                )
                .into());
            }
            None => (0..solutions.len())
                .min_by_key(|&i| (solutions[i].len(), i))
                .expect("not empty"),
        };
        let state = prepared
            .states
            .get(&class)
            .ok_or_else(|| format!("{key}: no initial state of class {class}"))?;
        let steps = solutions[k]
            .iter()
            .map(|name| {
                let index = vocabulary
                    .primitives()
                    .iter()
                    .position(|p| &p.name == name)
                    .ok_or_else(|| format!("{key}: no primitive {name} in {}", id.vocabulary))?;
                Ok(RecipeStep {
                    name: name.clone(),
                    index,
                    motors: vocabulary.primitives()[index].motors,
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        if args.with_knockdown {
            let seed = cell::initial_seed(exp.seed, id.head, id.ground);
            let robot = minidog::robot::Robot::new(model.clone(), settings.servo)?;
            shots.push(SequenceHeader::new(
                Recipe::knockdown_of(state, seed, exp.gait, settings.knockdown),
                settings.servo,
                &robot.snapshot(),
            ));
        }
        shots.push(SequenceHeader::new(
            Recipe::Primitives {
                hold_s: settings.hold_s,
                steps,
            },
            settings.servo,
            &state.state,
        ));
        eprintln!(
            "{key}: from {class} (knockdown trial {}): {}",
            state.trial,
            solutions[k].join(" → ")
        );
    }
    Ok((model, shots))
}

/// Writes through `write` into a temporary file beside `path`, then renames it.
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> Result<(), String>,
) -> Result<(), AnyError> {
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
        return Err(format!("{shown}: {e}").into());
    }
    // A failed rename (the target is a directory, say) leaves no .partial behind either.
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("{shown}: {e}")
    })?;
    Ok(())
}

fn ffmpeg_present() -> bool {
    Command::new("ffmpeg")
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn write_mp4(path: &Path, frames: &[Image], fps: f64) -> Result<(), AnyError> {
    let first = frames.first().ok_or("no frames to write")?;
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
        return Err(format!("ffmpeg failed ({status}) writing {}", path.display()).into());
    }
    Ok(())
}
