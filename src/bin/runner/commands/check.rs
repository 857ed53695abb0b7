//! `runner check`: validate an experiment file and its models, count and estimate; runs nothing.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use minidog::experiment::Experiment;
use minidog::experiment::plan::shard::{MAX_SHARDS, Shard, Stage};
use minidog::experiment::schedule::{self, CheckReport};

use super::run::parse_stage;
use super::{AnyError, cell_computer, default_out};

#[derive(Args)]
pub struct CheckArgs {
    /// The experiment file (YAML), e.g. experiments/full_grid.yaml.
    experiment: PathBuf,
    /// Worker threads the estimate assumes (default: the file's `jobs`, else 2).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=512))]
    jobs: Option<u64>,
    /// Results folder to look for complete cells (default: results/<experiment name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Count and estimate only shard I of N, and list its cells.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Count and estimate only this stage of a two-stage run (1: cells with no prerequisite,
    /// 2: the others), partitioned by shared work with --shard (docs/cluster.md).
    #[arg(long, value_name = "1|2", value_parser = parse_stage)]
    stage: Option<Stage>,
    /// Also estimate the wall time on a cluster of N cores, one one-core shard each: the
    /// two-stage run's costliest shard of stage 1 plus that of stage 2, at the step rate of
    /// one core measured here (and, for comparison, whole groups). Repeat it or give a comma
    /// list: --cores 16,64,256.
    #[arg(long, value_name = "N", value_delimiter = ',',
          value_parser = clap::value_parser!(u64).range(1..=MAX_SHARDS as u64))]
    cores: Vec<u64>,
    /// Print one JSON object (cells, simulated_steps, estimated_wall_s, per-phase steps, the
    /// measured step rate, ...) instead of the text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &CheckArgs) -> Result<ExitCode, AnyError> {
    let exp = Experiment::load(&args.experiment)?;
    let computer = cell_computer(&exp, None)?;
    let jobs = args.jobs.map_or(exp.jobs, |j| j as usize);
    let out = default_out(&exp, &args.out);
    let shard = args.shard.unwrap_or_else(Shard::whole);
    let cores: Vec<usize> = args.cores.iter().map(|&n| n as usize).collect();
    let r = schedule::check(
        &exp,
        computer.as_ref(),
        jobs,
        &out,
        shard,
        args.stage,
        &cores,
    )?;
    if args.json {
        let value = check_json(&exp, &r, shard, args.stage);
        outln!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(ExitCode::SUCCESS);
    }
    outln!("{}: valid", args.experiment.display());
    print_grid(&exp, &r);
    print_selection(&r, shard, args.stage);
    outln!("  models       {} compiled", r.models);
    print_estimate(&r);
    print_cluster(&r);
    outln!(
        "  results      {} ({} of {} cells complete for this configuration)",
        out.display(),
        r.done,
        r.cells
    );
    Ok(ExitCode::SUCCESS)
}

/// `--json`: the check's figures as one object.
fn check_json(
    exp: &Experiment,
    r: &CheckReport,
    shard: Shard,
    stage: Option<Stage>,
) -> serde_json::Value {
    serde_json::json!({
        "experiment": exp.name,
        "config_hash": r.config_hash,
        "cells": r.selected.len(),
        "grid_cells": r.cells,
        "models": r.models,
        "jobs": r.jobs,
        "simulated_steps": r.steps,
        "phases": r.phases,
        "steps_per_s": r.steps_per_s,
        "estimated_wall_s": r.wall_seconds,
        "complete": r.done,
        "shard": shard.to_string(),
        "stage": stage.map(|s| s.number()),
        "core_steps_per_s": r.core_steps_per_s,
        "cluster": r.cluster.iter().map(|(e, wall)| serde_json::json!({
            "cores": e.cores,
            "estimated_wall_s": wall,
            "stage_steps": e.stage_steps,
            "two_stage_steps": e.two_stage_steps(),
            "two_stage_total_steps": e.stage_total_steps,
            "whole_group_steps": e.group_steps,
            "whole_group_total_steps": e.group_total_steps,
        })).collect::<Vec<_>>(),
    })
}

/// The experiment's name, seed and hash, and the grid's size.
fn print_grid(exp: &Experiment, r: &CheckReport) {
    let g = &exp.grid;
    outln!(
        "  experiment   {}, seed {}, config hash {}",
        exp.name,
        exp.seed,
        &r.config_hash[..12]
    );
    outln!(
        "  cells        {} = {} vocabularies x {} heads x {} grounds",
        r.cells,
        g.vocabularies.len(),
        g.heads.len(),
        g.grounds.len()
    );
}

/// The cells of the shard or stage asked for (nothing for the whole grid).
fn print_selection(r: &CheckReport, shard: Shard, stage: Option<Stage>) {
    if shard.is_whole() && stage.is_none() {
        return;
    }
    let keys: Vec<String> = r.selected.iter().map(|c| c.key()).collect();
    let what = match (shard.is_whole(), stage) {
        (false, None) => format!("shard        {shard}"),
        (false, Some(s)) => format!("shard        {shard} of stage {s}"),
        (true, Some(s)) => format!("stage        {s}"),
        (true, None) => unreachable!(),
    };
    outln!(
        "  {what}: {} cells: {}",
        keys.len(),
        if keys.is_empty() {
            if stage.is_some() {
                "none (fewer cells in the stage than shards)".to_owned()
            } else {
                "none (fewer groups than shards)".to_owned()
            }
        } else {
            keys.join(", ")
        }
    );
}

/// The work to simulate and the time it takes here: from the step model where the cell
/// computer has one, else from its simulated seconds.
fn print_estimate(r: &CheckReport) {
    if r.steps > 0 {
        let phases: Vec<String> = r
            .phases
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(p, n)| format!("{p} {}", millions(*n, 2)))
            .collect();
        outln!(
            "  steps        about {} mj_step calls to simulate ({})",
            millions(r.steps, 1),
            phases.join(", ")
        );
        outln!(
            "  time         about {} with {} jobs (at {:.0} steps/s on {} threads, measured here \
             on knockdown trials)",
            schedule::human_duration(r.wall_seconds),
            r.jobs,
            r.steps_per_s,
            r.jobs
        );
    } else if r.sim_seconds > 0.0 {
        outln!(
            "  simulations  {} ({:.0} s simulated, as estimated by the cell computer)",
            r.simulations,
            r.sim_seconds
        );
        outln!(
            "  time         about {} with {} jobs (simulation runs {:.0}x real time per thread here)",
            schedule::human_duration(r.wall_seconds),
            r.jobs,
            r.speed
        );
    } else {
        outln!("  simulations  not estimated by this build's cell computer");
    }
}

/// One line per `--cores` count: the two-stage run's and whole groups' wall time.
fn print_cluster(r: &CheckReport) {
    let per_core = r.core_steps_per_s;
    for (e, wall) in &r.cluster {
        let m = |n: u64| n as f64 / 1e6;
        if per_core > 0.0 {
            outln!(
                "  cluster      {} cores: about {} in two stages (costliest shard {:.1} M mj_step \
                 calls in stage 1 + {:.1} M in stage 2, at {:.0} steps/s per core; {:.1} M \
                 simulated in all); whole groups: about {} (costliest shard {:.1} M; {:.1} M in all)",
                e.cores,
                schedule::human_duration(*wall),
                m(e.stage_steps[0]),
                m(e.stage_steps[1]),
                per_core,
                m(e.stage_total_steps),
                schedule::human_duration(e.group_steps as f64 / per_core),
                m(e.group_steps),
                m(e.group_total_steps),
            );
        } else {
            outln!(
                "  cluster      {} cores: about {} in two stages ({:.0} s + {:.0} s simulated on \
                 the costliest shards)",
                e.cores,
                schedule::human_duration(*wall),
                e.stage_sim_seconds[0],
                e.stage_sim_seconds[1],
            );
        }
    }
}

/// A step count in millions with `decimals`, or as a power of ten once that would be a long
/// row of digits (a run the long-run guard refuses).
fn millions(steps: u64, decimals: usize) -> String {
    let m = steps as f64 / 1e6;
    if m < 1e5 {
        format!("{m:.decimals$} M")
    } else {
        format!("{:.1e}", steps as f64)
    }
}
