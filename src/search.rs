//! Full search for stand-up sequences (paper, Section 4): every sequence of primitives up to
//! length L, from one initial state, as a depth-first walk of the prefix tree that restores state
//! snapshots instead of replaying prefixes, and stops extending a sequence once it is a solution.
//!
//! The walk is generic over the action type and how it executes, so the same code serves the
//! vocabulary search and its tests; the vocabulary search passes the one primitive-execution
//! path of `primitives`. Sibling actions that command the same targets (Don't-Care primitives
//! that coincide with another from some state) are simulated once; the tree is otherwise
//! walked exactly as defined. [`tree_search_parallel`] runs the first level's subtrees as rayon
//! tasks, each walked by the same code on its own robot, and merges them into the sequential
//! walk's outcome.

use rayon::prelude::*;

use crate::mujoco;
use crate::primitives::task::StandUpTask;
use crate::primitives::transitions::{Path, TargetBits, TransitionStore};
use crate::robot::gait::GaitParams;
use crate::robot::stand::{Achievement, StandCriteria};
use crate::robot::{MotorTargets, Robot};

/// What one search from one initial state found.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchOutcome {
    /// Solutions as action-index sequences, in search order (depth first, actions in order).
    pub solutions: Vec<Vec<usize>>,
    /// Sequences tried (every tree node: prefixes count, extensions of solutions do not; a
    /// mirrored subtree counts as tried).
    pub tried: u64,
    /// mj_step calls the walk spends with no [`TransitionStore`] (the search as defined).
    pub steps: u64,
    /// mj_step calls actually simulated: `steps` less what the store's records stood in for.
    pub simulated_steps: u64,
    /// With `SearchSpec::record_end_states`: each executed sequence and the bits of qpos right
    /// after its last primitive (before judging), in execution order. For equivalence tests.
    pub end_states: Vec<(Vec<usize>, Vec<u64>)>,
}

/// Settings shared by tree search and naive replay: the task, and how far and how to search it.
pub struct SearchSpec<'a, A, E, C> {
    pub task: StandUpTask<'a, A, E, C>,
    pub depth: usize,
    pub record_end_states: bool,
    /// Decision steps shared with other searches, replays and learners of the same settings
    /// (keyed by the task's `commands`, which must be the targets its `execute` commands);
    /// `None`: a store of this search's own.
    pub store: Option<&'a TransitionStore>,
}

/// A sequence is a solution when, after its last primitive, the robot is standing and then runs.
fn is_solution(
    robot: &mut Robot,
    criteria: &StandCriteria,
    gait: &GaitParams,
) -> mujoco::Result<bool> {
    Ok(criteria.judge(robot, gait)? == Achievement::Running)
}

/// Runs `f` with the spec's store, or a store of its own.
fn with_store<T>(store: Option<&TransitionStore>, f: impl FnOnce(&TransitionStore) -> T) -> T {
    match store {
        Some(store) => f(store),
        None => f(&TransitionStore::default()),
    }
}

/// Depth-first search over the prefix tree. `robot` must be at the initial state; it is left in
/// an unspecified state. Depth 0 tries nothing.
pub fn tree_search<A, E, C>(
    robot: &mut Robot,
    spec: &SearchSpec<'_, A, E, C>,
) -> mujoco::Result<SearchOutcome>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
    C: Fn(&Robot, &A) -> MotorTargets,
{
    with_store(spec.store, |store| {
        let mut walker = Walker::new(store, robot, spec);
        if spec.depth > 0 {
            walker.walk(robot)?;
        }
        Ok(walker.finish())
    })
}

/// [`tree_search`] with the first level's subtrees as parallel rayon tasks, each on its own robot
/// from `make_robot` (a fresh robot at the initial state). The outcome is bitwise the one
/// `tree_search(&mut make_robot()?, spec)` gives: the same solutions in the same order, the
/// same `tried` and `end_states`, and `steps` the sum of every robot's mj_step calls (the
/// sequential walk's count). First-level actions that command the same targets are simulated
/// once and mirrored, as in the sequential walk. The tasks may run on any rayon pool, also from
/// inside another parallel iterator; an error is the first in action order, whatever finished
/// first.
pub fn tree_search_parallel<A, E, C, R>(
    make_robot: R,
    spec: &SearchSpec<'_, A, E, C>,
) -> mujoco::Result<SearchOutcome>
where
    A: Sync,
    E: Fn(&mut Robot, &A) -> mujoco::Result<()> + Sync,
    C: Fn(&Robot, &A) -> MotorTargets + Sync,
    R: Fn() -> mujoco::Result<Robot> + Sync,
{
    let mut out = SearchOutcome::empty();
    if spec.depth == 0 {
        return Ok(out);
    }
    // Commands depend on the state alone: one robot at the initial state tells the twins apart.
    let commands = commands_at(&make_robot()?, spec);
    let twins: Vec<Option<usize>> = (0..commands.len())
        .map(|index| (0..index).find(|&other| commands[other] == commands[index]))
        .collect();
    let distinct: Vec<usize> = (0..commands.len())
        .filter(|&index| twins[index].is_none())
        .collect();
    let subtrees: Vec<mujoco::Result<SearchOutcome>> = with_store(spec.store, |store| {
        distinct
            .into_par_iter()
            .with_max_len(1)
            .map(|index| {
                let mut robot = make_robot()?;
                let mut walker = Walker::new(store, &robot, spec);
                walker.explore(&mut robot, index, commands[index])?;
                Ok(walker.finish())
            })
            .collect()
    });
    // Merge in action order; the first error in that order wins.
    let mut subtrees = subtrees.into_iter();
    let mut simulated: Vec<Subtree> = Vec::new();
    for (index, twin) in twins.into_iter().enumerate() {
        if let Some(twin) = twin {
            let twin = simulated
                .iter()
                .find(|s| s.index == twin)
                .expect("simulated");
            mirror(twin, index, 0, &mut out);
            continue;
        }
        let subtree = subtrees.next().expect("one outcome per distinct action")?;
        simulated.push(Subtree {
            commands: commands[index],
            index,
            solutions: out.solutions.len()..out.solutions.len() + subtree.solutions.len(),
            end_states: out.end_states.len()..out.end_states.len() + subtree.end_states.len(),
            tried: subtree.tried,
        });
        out.solutions.extend(subtree.solutions);
        out.end_states.extend(subtree.end_states);
        out.tried += subtree.tried;
        out.steps += subtree.steps;
        out.simulated_steps += subtree.simulated_steps;
    }
    Ok(out)
}

impl SearchOutcome {
    fn empty() -> SearchOutcome {
        SearchOutcome {
            solutions: Vec::new(),
            tried: 0,
            steps: 0,
            simulated_steps: 0,
            end_states: Vec::new(),
        }
    }
}

/// The bits of the targets each action commands from the robot's state.
fn commands_at<A, E, C>(robot: &Robot, spec: &SearchSpec<'_, A, E, C>) -> Vec<TargetBits>
where
    C: Fn(&Robot, &A) -> MotorTargets,
{
    (0..spec.task.actions.len())
        .map(|index| spec.task.targets(robot, index))
        .collect()
}

/// What one simulated child's subtree added to the outcome, to mirror it for an equivalent
/// sibling.
struct Subtree {
    commands: [u64; 6],
    index: usize,
    solutions: std::ops::Range<usize>,
    end_states: std::ops::Range<usize>,
    tried: u64,
}

/// One depth-first walk's state: the current prefix, its place in the store and what it found.
/// The sequential search walks the whole tree with one; each parallel task explores one
/// first-level subtree with its own.
struct Walker<'s, 'a, A, E, C> {
    spec: &'s SearchSpec<'a, A, E, C>,
    prefix: Vec<usize>,
    /// The prefix's commanded targets through the store, and the states along it.
    path: Path<'s>,
    out: SearchOutcome,
}

impl<'s, 'a, A, E, C> Walker<'s, 'a, A, E, C>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
    C: Fn(&Robot, &A) -> MotorTargets,
{
    /// A walk from the robot's current state.
    fn new(store: &'s TransitionStore, robot: &Robot, spec: &'s SearchSpec<'a, A, E, C>) -> Self {
        Walker {
            spec,
            prefix: Vec::with_capacity(spec.depth),
            path: Path::new(store, robot),
            out: SearchOutcome::empty(),
        }
    }

    /// The outcome, with the mj_step calls simulated along the walk.
    fn finish(mut self) -> SearchOutcome {
        self.out.simulated_steps = self.path.simulated;
        self.out
    }

    /// Tries every child of the current prefix.
    fn walk(&mut self, robot: &mut Robot) -> mujoco::Result<()> {
        let level = self.prefix.len();
        self.path.sync(robot)?;
        let commands = commands_at(robot, self.spec);
        let mut simulated: Vec<Subtree> = Vec::new();
        for (index, &commands) in commands.iter().enumerate() {
            if let Some(twin) = simulated.iter().find(|s| s.commands == commands) {
                mirror(twin, index, level, &mut self.out);
                continue;
            }
            self.path.truncate(level);
            let out = &self.out;
            let (solutions, end_states, tried) =
                (out.solutions.len(), out.end_states.len(), out.tried);
            self.explore(robot, index, commands)?;
            let out = &self.out;
            simulated.push(Subtree {
                commands,
                index,
                solutions: solutions..out.solutions.len(),
                end_states: end_states..out.end_states.len(),
                tried: out.tried - tried,
            });
        }
        Ok(())
    }

    /// Tries the child `index` of the current prefix, which commands `targets`: one decision
    /// step (the store's record, or simulated on `robot`), counts and records the sequence,
    /// and walks its subtree unless it is a solution or at full depth.
    fn explore(
        &mut self,
        robot: &mut Robot,
        index: usize,
        targets: TargetBits,
    ) -> mujoco::Result<()> {
        let spec = self.spec;
        let level = self.prefix.len();
        let record = spec
            .task
            .step_along(&mut self.path, robot, index, targets)?;
        self.out.steps += record.steps();
        let achieved = record.outcome.clone()?;
        self.out.tried += 1;
        self.prefix.push(index);
        if spec.record_end_states {
            self.path.sync(robot)?;
            self.out
                .end_states
                .push((self.prefix.clone(), qpos_bits(robot)));
        }
        if achieved == Achievement::Running {
            self.out.solutions.push(self.prefix.clone());
        } else if level + 1 < spec.depth {
            self.walk(robot)?;
        }
        self.prefix.pop();
        Ok(())
    }
}

/// Adds the outcome of `twin`'s subtree again, with action `index` in place of the twin's at
/// `level`: the same physics, another name.
fn mirror(twin: &Subtree, index: usize, level: usize, out: &mut SearchOutcome) {
    let rename = |sequence: &Vec<usize>| {
        let mut renamed = sequence.clone();
        debug_assert_eq!(renamed[level], twin.index);
        renamed[level] = index;
        renamed
    };
    let solutions: Vec<Vec<usize>> = out.solutions[twin.solutions.clone()]
        .iter()
        .map(rename)
        .collect();
    out.solutions.extend(solutions);
    let end_states: Vec<(Vec<usize>, Vec<u64>)> = out.end_states[twin.end_states.clone()]
        .iter()
        .map(|(sequence, bits)| (rename(sequence), bits.clone()))
        .collect();
    out.end_states.extend(end_states);
    out.tried += twin.tried;
}

/// How much the naive reference replays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Naive {
    /// Every sequence up to `depth`, as the search is defined (the benchmark's baseline).
    Every,
    /// Every sequence except extensions of a solution already found: the tree search's own
    /// pruning granted to the baseline too (the stricter comparison).
    SkipSolved,
}

/// The reference: replays sequences up to `depth` from the initial state, each from the start,
/// and keeps those that are solutions and have no solution as a proper prefix.
pub fn naive_search<A, E, C>(
    robot: &mut Robot,
    spec: &SearchSpec<'_, A, E, C>,
    mode: Naive,
) -> mujoco::Result<SearchOutcome>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
{
    let start_steps = robot.steps();
    let initial = robot.snapshot();
    let task = &spec.task;
    let n = task.actions.len();
    let mut out = SearchOutcome::empty();
    let mut solved: Vec<Vec<usize>> = Vec::new();
    for length in 1..=spec.depth {
        for code in 0..n.pow(length as u32) {
            // Depth-first order: the most significant digit is the first action.
            let sequence: Vec<usize> = (0..length)
                .rev()
                .map(|k| (code / n.pow(k as u32)) % n)
                .collect();
            let extends_solution = solved.iter().any(|s| sequence.starts_with(s));
            if extends_solution && mode == Naive::SkipSolved {
                continue;
            }
            robot.restore(&initial)?;
            for &a in &sequence {
                task.execute(robot, a)?;
            }
            out.tried += 1;
            if spec.record_end_states {
                out.end_states.push((sequence.clone(), qpos_bits(robot)));
            }
            if is_solution(robot, &task.criteria, task.gait)? && !extends_solution {
                solved.push(sequence);
            }
        }
    }
    // Report in depth-first order, as the tree search does.
    solved.sort();
    out.solutions = solved;
    out.steps = robot.steps() - start_steps;
    out.simulated_steps = out.steps;
    Ok(out)
}

fn qpos_bits(robot: &Robot) -> Vec<u64> {
    robot.data().qpos().iter().map(|v| v.to_bits()).collect()
}
