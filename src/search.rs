//! Full search for stand-up sequences (paper, Section 4): every sequence of primitives up to
//! length L, from one initial state, as a depth-first walk of the prefix tree that restores state
//! snapshots instead of replaying prefixes, and stops extending a sequence once it is a solution.
//!
//! The walk is generic over the action type and how it executes, so the same code serves the
//! vocabulary search and its tests; the vocabulary search passes the one primitive-execution
//! path of `primitives`. Sibling actions that command the same targets (Don't-Care primitives
//! that coincide with another from some state) are simulated once; the tree is otherwise
//! walked exactly as defined.

use crate::mujoco;
use crate::robot::gait::GaitParams;
use crate::robot::sim::RobotSnapshot;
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
    /// mj_step calls spent.
    pub steps: u64,
    /// With `SearchSpec::record_end_states`: each executed sequence and the bits of qpos right
    /// after its last primitive (before judging), in execution order. For equivalence tests.
    pub end_states: Vec<(Vec<usize>, Vec<u64>)>,
}

/// Settings shared by tree search and naive replay.
pub struct SearchSpec<'a, A, E, C> {
    pub actions: &'a [A],
    /// Executes one action: commands its targets, then holds them.
    pub execute: E,
    /// The targets `execute` would command from the robot's current state. Two actions that
    /// command the same targets from the same state are the same action there (execution
    /// depends on nothing else), so the tree search simulates the first and mirrors its
    /// subtree for the second: Don't-Care primitives often coincide this way.
    pub commands: C,
    pub depth: usize,
    pub criteria: StandCriteria,
    pub gait: &'a GaitParams,
    pub record_end_states: bool,
}

/// A sequence is a solution when, after its last primitive, the robot is standing and then runs.
fn is_solution(
    robot: &mut Robot,
    criteria: &StandCriteria,
    gait: &GaitParams,
) -> mujoco::Result<bool> {
    Ok(criteria.judge(robot, gait)? == Achievement::Running)
}

/// Depth-first search over the prefix tree. `robot` must be at the initial state; it is left in
/// an unspecified state.
pub fn tree_search<A, E, C>(
    robot: &mut Robot,
    spec: &SearchSpec<'_, A, E, C>,
) -> mujoco::Result<SearchOutcome>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
    C: Fn(&Robot, &A) -> MotorTargets,
{
    let start_steps = robot.steps();
    let mut out = SearchOutcome {
        solutions: Vec::new(),
        tried: 0,
        steps: 0,
        end_states: Vec::new(),
    };
    // One snapshot buffer per depth: the state at the prefix whose children are being tried.
    let mut at_prefix: Vec<RobotSnapshot> = (0..=spec.depth).map(|_| robot.snapshot()).collect();
    let mut after_action = robot.snapshot();
    let mut prefix: Vec<usize> = Vec::with_capacity(spec.depth);
    walk(
        robot,
        spec,
        &mut prefix,
        &mut at_prefix,
        &mut after_action,
        &mut out,
    )?;
    out.steps = robot.steps() - start_steps;
    Ok(out)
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

fn walk<A, E, C>(
    robot: &mut Robot,
    spec: &SearchSpec<'_, A, E, C>,
    prefix: &mut Vec<usize>,
    at_prefix: &mut [RobotSnapshot],
    after_action: &mut RobotSnapshot,
    out: &mut SearchOutcome,
) -> mujoco::Result<()>
where
    E: Fn(&mut Robot, &A) -> mujoco::Result<()>,
    C: Fn(&Robot, &A) -> MotorTargets,
{
    let level = prefix.len();
    robot.snapshot_into(&mut at_prefix[level]);
    let commands: Vec<[u64; 6]> = spec
        .actions
        .iter()
        .map(|a| (spec.commands)(robot, a).map(f64::to_bits))
        .collect();
    let mut simulated: Vec<Subtree> = Vec::new();
    for (index, action) in spec.actions.iter().enumerate() {
        if let Some(twin) = simulated.iter().find(|s| s.commands == commands[index]) {
            mirror(twin, index, level, out);
            continue;
        }
        if !simulated.is_empty() {
            robot.restore(&at_prefix[level])?;
        }
        let (solutions, end_states, tried) = (out.solutions.len(), out.end_states.len(), out.tried);
        (spec.execute)(robot, action)?;
        out.tried += 1;
        prefix.push(index);
        if spec.record_end_states {
            out.end_states.push((prefix.clone(), qpos_bits(robot)));
        }
        let extend = level + 1 < spec.depth;
        if extend {
            robot.snapshot_into(after_action);
        }
        if is_solution(robot, &spec.criteria, spec.gait)? {
            out.solutions.push(prefix.clone());
        } else if extend {
            robot.restore(after_action)?;
            walk(robot, spec, prefix, at_prefix, after_action, out)?;
        }
        prefix.pop();
        simulated.push(Subtree {
            commands: commands[index],
            index,
            solutions: solutions..out.solutions.len(),
            end_states: end_states..out.end_states.len(),
            tried: out.tried - tried,
        });
    }
    Ok(())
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
    let n = spec.actions.len();
    let mut out = SearchOutcome {
        solutions: Vec::new(),
        tried: 0,
        steps: 0,
        end_states: Vec::new(),
    };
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
                (spec.execute)(robot, &spec.actions[a])?;
            }
            out.tried += 1;
            if spec.record_end_states {
                out.end_states.push((sequence.clone(), qpos_bits(robot)));
            }
            if is_solution(robot, &spec.criteria, spec.gait)? && !extends_solution {
                solved.push(sequence);
            }
        }
    }
    // Report in depth-first order, as the tree search does.
    solved.sort();
    out.solutions = solved;
    out.steps = robot.steps() - start_steps;
    Ok(out)
}

fn qpos_bits(robot: &Robot) -> Vec<u64> {
    robot.data().qpos().iter().map(|v| v.to_bits()).collect()
}
