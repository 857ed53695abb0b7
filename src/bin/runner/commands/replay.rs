//! `runner replay LOG.mcap`: re-simulates the sequences of a cell's log from their logged start
//! states on the model attached to the log, and checks every frame bit for bit (the logic is
//! `minidog::experiment::log::recipe`).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use minidog::experiment::log::recipe::{self, LoggedCell, Verdict};

use super::AnyError;

#[derive(Args)]
#[command(after_help = "\
A log written by the runner (results/<name>/logs/<cell>.mcap) carries the compiled model \
(model.mjb), the variant's MJCF, experiment.json, and for every sequence what it executed and \
its exact start state. Every frame holds qpos, qvel, act, the servo targets and setpoints and \
the sha256 of the complete state; every 10th frame (0, 10, 20, …) also holds the complete state \
(integration state, servo state, tick count, motion history). Replay loads the model from the log \
alone, restores each start state, executes the sequence again through the same code and \
compares each frame's state (integration state, servo targets and setpoints, tick count, motion \
history) with the logged one, bit for bit; then logs the sequence again in memory and compares \
every message of every channel (/sequence, /log, /scene, /tf, /robot, /state, /physics), and \
checks that the log holds every sequence, with its number of frames, that its contents record lists.

Exit status: 0 every replayed sequence identical and the log complete, 1 a difference (the \
first differing frame or message, or the missing sequences, are printed), 2 a file that cannot \
be read or is not a replayable log (a damaged chunk, a truncated file, an older log format).")]
pub struct ReplayArgs {
    /// The MCAP log of one cell, e.g. results/smoke/logs/V1_original_flat.mcap.
    #[arg(value_name = "LOG.mcap")]
    log: PathBuf,
    /// Replay only the sequence with this id (see the list printed without it; the log's
    /// /sequence channel has the ids and labels).
    #[arg(long, value_name = "N")]
    sequence: Option<u64>,
    /// Print one JSON object instead of text: {log, sequences: [{id, label, frames, verdict,
    /// frame, what}], identical}.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &ReplayArgs) -> Result<ExitCode, AnyError> {
    let path = args.log.display();
    let bytes = minidog::files::read_bytes(&args.log, minidog::files::LOG_LIMIT)
        .map_err(|e| format!("{path}: {e}"))?;
    let cell = LoggedCell::parse(&bytes).map_err(|e| format!("{path}: {e}"))?;
    let model = cell.model().map_err(|e| format!("{path}: {e}"))?;
    let chosen: Vec<_> = match args.sequence {
        Some(id) => {
            let found: Vec<_> = cell.sequences.iter().filter(|s| s.id == id).collect();
            if found.is_empty() {
                let ids: Vec<String> = cell.sequences.iter().map(|s| s.id.to_string()).collect();
                return Err(format!(
                    "{path}: no sequence {id}; the log has {}",
                    if ids.is_empty() {
                        "none".into()
                    } else {
                        ids.join(", ")
                    }
                )
                .into());
            }
            found
        }
        None => cell.sequences.iter().collect(),
    };
    let mut rows = Vec::new();
    let mut identical = true;
    let start = Instant::now();
    for s in &chosen {
        let verdict = recipe::verify(&model, s).map_err(|e| format!("{path}: {e}"))?;
        let (name, frame, what) = match &verdict {
            Verdict::Identical { .. } => ("identical", None, None),
            Verdict::Differs { frame, what } => ("differs", Some(*frame), Some(what.clone())),
            Verdict::Length { logged, replayed } => (
                "length",
                None,
                Some(format!("{logged} frames logged, {replayed} replayed")),
            ),
            Verdict::Message { what, .. } => ("message", None, Some(what.clone())),
        };
        identical &= name == "identical";
        if !args.json {
            match &verdict {
                Verdict::Identical { frames } => {
                    outln!("sequence {}: {frames} frames identical ({})", s.id, s.label)
                }
                Verdict::Differs { frame, what } => outln!(
                    "sequence {}: frame {frame} differs: {what} ({})",
                    s.id,
                    s.label
                ),
                Verdict::Length { logged, replayed } => outln!(
                    "sequence {}: {logged} frames logged, {replayed} replayed ({})",
                    s.id,
                    s.label
                ),
                Verdict::Message { index, what } => outln!(
                    "sequence {}: every state identical, but its message {index} differs: \
                     {what} ({})",
                    s.id,
                    s.label
                ),
            }
        }
        rows.push(serde_json::json!({
            "id": s.id,
            "label": s.label,
            "frames": s.frames.len(),
            "verdict": name,
            "frame": frame,
            "what": what,
        }));
    }
    // Whatever was chosen, the log must hold what its contents record lists.
    let incomplete = cell.against_contents();
    identical &= incomplete.is_empty();
    if args.json {
        let out = serde_json::json!({
            "log": args.log.display().to_string(),
            "sequences": rows,
            "incomplete": incomplete,
            "identical": identical,
        });
        outln!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        for problem in &incomplete {
            outln!("{problem}");
        }
        let frames: usize = chosen.iter().map(|s| s.frames.len()).sum();
        outln!(
            "{}: {} of {} sequences replayed ({frames} frames, {:.1} s): {}",
            path,
            chosen.len(),
            cell.sequences.len(),
            start.elapsed().as_secs_f64(),
            if identical {
                "every frame identical, bit for bit"
            } else {
                "DIFFERENT"
            }
        );
        let missing = cell.missing_attachments();
        if !missing.is_empty() {
            outln!(
                "note: the log lacks the attachment(s) {}",
                missing.join(", ")
            );
        }
    }
    Ok(if identical {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
