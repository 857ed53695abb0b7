//! A fake cell computer for tests of the runner (scheduler, store, resume, determinism, logs).
//! Test-only: the binary uses it when `RUNNER_FAKE_CELLS` is set (see [`FakeCells::from_spec`]).
//!
//! Each cell draws numbers from its seed, sleeps (checking for Ctrl-C), adds its prerequisite's
//! number to its own, and can be told to fail, diverge, panic or log a short gait run of the
//! real robot.

use std::sync::Mutex;
use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::experiment::log::FrameScalars;
use crate::experiment::{
    CellComputer, CellContext, CellError, CellEstimate, CellId, CellOutput, Experiment, LogKind,
    cell_seed,
};
use crate::robot::Robot;

#[derive(Debug, Default)]
pub struct FakeCells {
    /// Base time a cell takes; scaled by 1, 2 or 3 by a hash of the cell, so completion order
    /// differs from start order.
    pub sleep: Duration,
    /// Cell keys that fail, diverge or panic.
    pub fail: Vec<String>,
    pub diverge: Vec<String>,
    pub panic: Vec<String>,
    /// Control ticks of gait logged per cell (two sequences); 0 logs nothing.
    pub log_ticks: u64,
    /// Slope cells need their flat cell (the default policy).
    pub no_dependencies: bool,
    /// Use 4 − scale instead of the scale: another completion order.
    pub reverse: bool,
    /// A pause at the start of each cell that ignores Ctrl-C (a phase that cannot be
    /// abandoned), to test the runner's grace period.
    pub stubborn: Duration,
    /// Keys in the order cells started.
    pub started: Mutex<Vec<String>>,
}

impl FakeCells {
    /// Parses `key=value` pairs separated by commas: `sleep_ms=20`, `fail=K1+K2`,
    /// `diverge=K`, `panic=K`, `log_ticks=30`, `deps=0`, `reverse=1`, `stubborn_ms=5000` (K: cell keys such as
    /// `V1_original_flat`). An empty spec (or `1`) is the default.
    pub fn from_spec(spec: &str) -> Result<FakeCells, String> {
        let mut fake = FakeCells::default();
        for part in spec
            .split(',')
            .map(str::trim)
            .filter(|p| !p.is_empty() && *p != "1")
        {
            let (k, v) = part
                .split_once('=')
                .ok_or_else(|| format!("fake cells: '{part}' is not key=value"))?;
            let keys = || v.split('+').map(str::to_owned).collect::<Vec<_>>();
            let num = || {
                v.parse::<u64>()
                    .map_err(|_| format!("fake cells: {k}={v} is not a whole number"))
            };
            match k {
                "sleep_ms" => fake.sleep = Duration::from_millis(num()?),
                "fail" => fake.fail = keys(),
                "diverge" => fake.diverge = keys(),
                "panic" => fake.panic = keys(),
                "log_ticks" => fake.log_ticks = num()?,
                "deps" => fake.no_dependencies = num()? == 0,
                "reverse" => fake.reverse = num()? != 0,
                "stubborn_ms" => fake.stubborn = Duration::from_millis(num()?),
                other => {
                    return Err(format!(
                        "fake cells: unknown key '{other}'; valid: sleep_ms, fail, diverge, \
                         panic, log_ticks, deps, reverse, stubborn_ms"
                    ));
                }
            }
        }
        Ok(fake)
    }

    fn duration(&self, cell: &CellId) -> Duration {
        let scale = (cell_seed(0, cell) % 3 + 1) as u32;
        self.sleep * if self.reverse { 4 - scale } else { scale }
    }
}

impl CellComputer for FakeCells {
    fn compute(&self, cell: &CellId, ctx: &mut CellContext<'_>) -> Result<CellOutput, CellError> {
        let key = cell.key();
        self.started.lock().unwrap().push(key.clone());
        let mut rng = ChaCha8Rng::seed_from_u64(ctx.seed());
        let a: f64 = rng.random();
        let n: u64 = rng.random_range(0..1000);
        if !self.stubborn.is_zero() {
            // The log's `.partial` file tells a test the cell has started before it sleeps.
            drop(ctx.log(LogKind::Solution)?);
            std::thread::sleep(self.stubborn);
        }
        const SLICES: u32 = 10;
        for k in 0..SLICES {
            ctx.check_cancelled()?;
            ctx.phase(format!("fake step {}/{SLICES}", k + 1));
            std::thread::sleep(self.duration(cell) / SLICES);
        }
        if self.fail.contains(&key) {
            return Err(CellError::failed("injected failure"));
        }
        if self.panic.contains(&key) {
            panic!("injected panic in {key}");
        }
        let from_flat = ctx
            .prerequisite()
            .map(|p| p.result["a"].as_f64().unwrap_or(f64::NAN) + a);
        let mut frames = 0;
        if self.log_ticks > 0 {
            let model = ctx.model()?;
            let exp = ctx.experiment().clone();
            if let Some(mut log) = ctx.log(LogKind::Solution)? {
                let mut robot = Robot::new(model, exp.servo)?;
                let start = robot.snapshot();
                for (id, label) in [(0, "gait"), (1, "gait again")] {
                    robot.restore(&start)?;
                    // Not a replayable recipe: the fake's gait loop is its own.
                    log.begin_sequence(id, label, serde_json::json!({}))?;
                    for t in 0..self.log_ticks {
                        ctx.check_cancelled()?;
                        robot.set_targets(exp.gait.targets(robot.time()));
                        robot.tick()?;
                        log.frame(
                            &robot,
                            &FrameScalars {
                                primitive: Some((t % 3) as usize),
                                episode: None,
                                reward: t as f64,
                                push: None,
                            },
                        )?;
                        frames += 1;
                    }
                    log.end_sequence();
                }
            }
        }
        let result = serde_json::json!({
            "a": a,
            "n": n,
            "from_flat": from_flat,
            "frames": frames,
            "nested": { "twice_a": 2.0 * a, "list": [1, 2, 3] },
        });
        if self.diverge.contains(&key) {
            return CellOutput::diverged("injected divergence", result);
        }
        CellOutput::ok(result)
    }

    fn fingerprint(&self) -> String {
        "fake-v1".into()
    }

    fn prerequisite(&self, cell: &CellId) -> Option<CellId> {
        (!self.no_dependencies && !cell.ground.is_flat()).then(|| cell.flat())
    }

    fn estimate(&self, cell: &CellId, _exp: &Experiment) -> CellEstimate {
        CellEstimate {
            simulations: 1,
            sim_seconds: self.duration(cell).as_secs_f64().max(1e-3),
            ..CellEstimate::default()
        }
    }
}
