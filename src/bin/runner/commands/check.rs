//! `runner check`: validate an experiment file and its models, count and estimate; runs nothing.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use minidog::experiment::Experiment;
use minidog::experiment::grid;
use minidog::experiment::shard::Shard;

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
    let r = grid::check(&exp, computer.as_ref(), jobs, &out, shard)?;
    let g = &exp.grid;
    if args.json {
        let value = serde_json::json!({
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
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("{}: valid", args.experiment.display());
    println!(
        "  experiment   {}, seed {}, config hash {}",
        exp.name,
        exp.seed,
        &r.config_hash[..12]
    );
    println!(
        "  cells        {} = {} vocabularies x {} heads x {} grounds",
        r.cells,
        g.vocabularies.len(),
        g.heads.len(),
        g.grounds.len()
    );
    if !shard.is_whole() {
        let keys: Vec<String> = r.selected.iter().map(|c| c.key()).collect();
        println!(
            "  shard        {shard}: {} cells: {}",
            keys.len(),
            if keys.is_empty() {
                "none (fewer groups than shards)".to_owned()
            } else {
                keys.join(", ")
            }
        );
    }
    println!("  models       {} compiled", r.models);
    if r.steps > 0 {
        let phases: Vec<String> = r
            .phases
            .iter()
            .filter(|(_, n)| **n > 0)
            .map(|(p, n)| format!("{p} {:.2} M", *n as f64 / 1e6))
            .collect();
        println!(
            "  steps        about {:.1} M mj_step calls to simulate ({})",
            r.steps as f64 / 1e6,
            phases.join(", ")
        );
        println!(
            "  time         about {} with {} jobs (at {:.0} steps/s on {} threads, measured here \
             on knockdown trials)",
            grid::human_duration(r.wall_seconds),
            r.jobs,
            r.steps_per_s,
            r.jobs
        );
    } else if r.sim_seconds > 0.0 {
        println!(
            "  simulations  {} ({:.0} s simulated, as estimated by the cell computer)",
            r.simulations, r.sim_seconds
        );
        println!(
            "  time         about {} with {} jobs (simulation runs {:.0}x real time per thread here)",
            grid::human_duration(r.wall_seconds),
            r.jobs,
            r.speed
        );
    } else {
        println!("  simulations  not estimated by this build's cell computer");
    }
    println!(
        "  results      {} ({} of {} cells complete for this configuration)",
        out.display(),
        r.done,
        r.cells
    );
    Ok(ExitCode::SUCCESS)
}
