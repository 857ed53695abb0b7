//! Progress on stderr (never stdout): on a terminal an overall bar and one line per worker;
//! otherwise a line per finished cell, with its wall time (`[3/12] V5_original_flat: ok (12.3 s)`),
//! and a status line every [`PLAIN_INTERVAL`].

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Period of the status lines when stderr is not a terminal.
pub(crate) const PLAIN_INTERVAL: Duration = Duration::from_secs(30);

enum Mode {
    Quiet,
    Plain,
    Bars {
        multi: MultiProgress,
        overall: ProgressBar,
        workers: Vec<ProgressBar>,
    },
}

struct State {
    done: usize,
    total: usize,
    failed: usize,
    /// Estimated cost of the cells finished in this run and of all cells to run in it.
    done_cost: f64,
    todo_cost: f64,
    /// Per worker: cell key and phase.
    workers: Vec<Option<(String, String)>>,
    /// Per worker: when its current cell started (for the finished line's wall time).
    started: Vec<Option<Instant>>,
    last_line: Instant,
}

pub(crate) struct Progress {
    mode: Mode,
    start: Instant,
    state: Mutex<State>,
}

/// A worker's view, for [`super::CellContext::phase`].
pub(crate) struct WorkerHandle<'a> {
    pub(crate) progress: &'a Progress,
    pub(crate) worker: usize,
}

impl WorkerHandle<'_> {
    pub(crate) fn phase(&self, phase: String) {
        self.progress.phase(self.worker, phase);
    }
}

/// "1h02m", "3m05s", "12s".
pub(crate) fn human(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

impl Progress {
    /// `done` cells are already complete; `todo_cost` is the summed estimate of the rest.
    pub(crate) fn new(
        quiet: bool,
        jobs: usize,
        total: usize,
        done: usize,
        todo_cost: f64,
    ) -> Progress {
        let mode = if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            let multi = MultiProgress::with_draw_target(ProgressDrawTarget::stderr());
            let overall = multi.add(ProgressBar::new(total as u64));
            overall.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:36.cyan/blue}] {pos}/{len} cells  {msg}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            overall.set_position(done as u64);
            overall.enable_steady_tick(Duration::from_millis(500));
            let style =
                ProgressStyle::with_template("  {prefix:.dim} {wide_msg}").expect("valid template");
            let workers = (0..jobs)
                .map(|w| {
                    let bar = multi.add(ProgressBar::new_spinner());
                    bar.set_style(style.clone());
                    bar.set_prefix(format!("worker {}", w + 1));
                    bar.set_message("idle");
                    bar
                })
                .collect();
            Mode::Bars {
                multi,
                overall,
                workers,
            }
        } else {
            Mode::Plain
        };
        let progress = Progress {
            mode,
            start: Instant::now(),
            state: Mutex::new(State {
                done,
                total,
                failed: 0,
                done_cost: 0.0,
                todo_cost,
                workers: vec![None; jobs],
                started: vec![None; jobs],
                last_line: Instant::now(),
            }),
        };
        progress.refresh();
        progress
    }

    fn eta(&self, s: &State) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        if s.done_cost <= 0.0 || elapsed <= 0.0 {
            return "ETA ?".into();
        }
        let left = (s.todo_cost - s.done_cost).max(0.0) * elapsed / s.done_cost;
        format!("ETA {}", human(Duration::from_secs_f64(left)))
    }

    fn status_line(&self, s: &State) -> String {
        let workers: Vec<String> = s
            .workers
            .iter()
            .enumerate()
            .map(|(w, c)| match c {
                Some((key, phase)) if phase.is_empty() => format!("w{} {key}", w + 1),
                Some((key, phase)) => format!("w{} {key} [{phase}]", w + 1),
                None => format!("w{} idle", w + 1),
            })
            .collect();
        format!(
            "progress: {}/{} cells, {} failed, {} elapsed, {}; {}",
            s.done,
            s.total,
            s.failed,
            human(self.start.elapsed()),
            self.eta(s),
            workers.join("; ")
        )
    }

    fn refresh(&self) {
        if let Mode::Bars { overall, .. } = &self.mode {
            let s = self.state.lock().unwrap();
            overall.set_position(s.done as u64);
            overall.set_message(format!("{}, {} failed", self.eta(&s), s.failed));
        }
    }

    /// A line above the bars (or plain); nothing when quiet.
    pub(crate) fn println(&self, line: &str) {
        match &self.mode {
            Mode::Quiet => {}
            Mode::Plain => eprintln!("{line}"),
            Mode::Bars { multi, .. } => {
                let _ = multi.println(line);
            }
        }
    }

    pub(crate) fn start_cell(&self, worker: usize, key: &str) {
        let mut s = self.state.lock().unwrap();
        s.workers[worker] = Some((key.to_owned(), String::new()));
        s.started[worker] = Some(Instant::now());
        drop(s);
        if let Mode::Bars { workers, .. } = &self.mode {
            workers[worker].set_message(key.to_owned());
        }
    }

    pub(crate) fn phase(&self, worker: usize, phase: String) {
        let mut s = self.state.lock().unwrap();
        let Some((key, current)) = s.workers[worker].as_mut() else {
            return;
        };
        if let Mode::Bars { workers, .. } = &self.mode {
            workers[worker].set_message(format!("{key}: {phase}"));
        }
        *current = phase;
    }

    /// A cell finished (`reason` for failures and divergences). The line gives the cell's wall
    /// time since [`Progress::start_cell`]: `[3/12] V5_original_flat: ok (12.3 s)`, or
    /// `[4/12] V5_round_flat: failed (0.8 s): reason`.
    pub(crate) fn finish_cell(
        &self,
        worker: usize,
        key: &str,
        status: &str,
        reason: Option<&str>,
        cost: f64,
    ) {
        let line = {
            let mut s = self.state.lock().unwrap();
            s.workers[worker] = None;
            let wall = match s.started[worker].take() {
                Some(t) => format!(" ({:.1} s)", t.elapsed().as_secs_f64()),
                None => String::new(),
            };
            s.done += 1;
            s.done_cost += cost;
            if status != "ok" {
                s.failed += 1;
            }
            s.last_line = Instant::now();
            match reason {
                Some(r) => format!("[{}/{}] {key}: {status}{wall}: {r}", s.done, s.total),
                None => format!("[{}/{}] {key}: {status}{wall}", s.done, s.total),
            }
        };
        if let Mode::Bars { workers, .. } = &self.mode {
            workers[worker].set_message("idle");
        }
        match &self.mode {
            Mode::Plain => eprintln!("{line}"),
            Mode::Bars { .. } if status != "ok" => self.println(&line),
            _ => {}
        }
        self.refresh();
    }

    /// A worker back to idle without finishing a cell (after preparing shared work ahead).
    pub(crate) fn idle(&self, worker: usize) {
        let mut s = self.state.lock().unwrap();
        s.workers[worker] = None;
        s.started[worker] = None;
        drop(s);
        if let Mode::Bars { workers, .. } = &self.mode {
            workers[worker].set_message("idle");
        }
    }

    /// A cell stopped by Ctrl-C.
    pub(crate) fn abandon_cell(&self, worker: usize) {
        let mut s = self.state.lock().unwrap();
        s.workers[worker] = None;
        s.started[worker] = None;
        drop(s);
        if let Mode::Bars { workers, .. } = &self.mode {
            workers[worker].set_message("stopped");
        }
    }

    /// Called regularly; prints a status line when nothing was printed for a while.
    pub(crate) fn tick(&self) {
        if !matches!(self.mode, Mode::Plain) {
            return;
        }
        let mut s = self.state.lock().unwrap();
        if s.last_line.elapsed() >= PLAIN_INTERVAL {
            s.last_line = Instant::now();
            eprintln!("{}", self.status_line(&s));
        }
    }

    pub(crate) fn close(&self) {
        if let Mode::Bars {
            overall, workers, ..
        } = &self.mode
        {
            for w in workers {
                w.finish_and_clear();
            }
            overall.finish_and_clear();
        }
    }
}
