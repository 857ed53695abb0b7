//! Decision steps, simulated once and remembered for everything that executes primitives: the
//! search's nodes, the half-timestep and slope replays, the learners' training and greedy
//! episodes, of every vocabulary of a run (docs/performance.md, "Shared simulation").
//!
//! A *decision step* executes one primitive through the one execution path and judges the
//! result ([`decision_step`]). The physics is deterministic and snapshots restore bitwise, and a
//! step depends on nothing but the state it starts from and the targets it commands, so the
//! state after a sequence of steps is a function of (model, start state, the targets commanded
//! at each step). [`TransitionStore`] keys its records exactly so: a start (a snapshot of a
//! model, compared bit for bit) and the commanded targets since, Don't-Care already resolved
//! into the targets they keep. Which vocabulary issued a step does not enter: two vocabularies
//! that command the same targets from the same start share the physics, bitwise.
//!
//! Everything else the physics depends on is fixed per store: the servo model, the hold time,
//! the stand criteria and the gait of the judge. One store serves one experiment's settings.
//!
//! The store is bounded ([`TransitionStore::new`]'s byte budget). When an insertion takes it
//! over the budget it forgets the least recently used records down to three quarters of it.
//! What is remembered changes how much is simulated, never a result: a forgotten record is
//! simulated again and comes out bitwise the same.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::Mutex;

use crate::mujoco;
use crate::robot::gait::GaitParams;
use crate::robot::model::RobotModel;
use crate::robot::sim::RobotSnapshot;
use crate::robot::stand::{Achievement, StandCriteria};
use crate::robot::{Head, Posture, Robot};

/// The targets of one step as bits (Don't-Care resolved).
pub type TargetBits = [u64; 6];

/// What one decision step did.
#[derive(Debug, Clone)]
pub struct StepRecord {
    /// The state right after the primitive's hold, before any judging; `None` when the
    /// execution failed.
    pub after: Option<RobotSnapshot>,
    /// mj_step calls of the execution.
    pub execute_steps: u64,
    /// How it ended: the judgement, or the simulation's failure.
    pub outcome: Result<Achievement, mujoco::Error>,
    /// mj_step calls of the judgement (0 when the robot was not upright).
    pub judge_steps: u64,
    /// With an observing store and a `Fallen` outcome: what the observer read from the robot
    /// right after the step, as a learner continuing from here sees it.
    pub observation: Option<Vec<f64>>,
}

impl StepRecord {
    /// mj_step calls the step cost when it was simulated.
    pub fn steps(&self) -> u64 {
        self.execute_steps + self.judge_steps
    }

    fn bytes(&self, key_len: usize) -> usize {
        std::mem::size_of::<Slot>()
            + std::mem::size_of::<StepRecord>()
            + self.after.as_ref().map_or(0, RobotSnapshot::bytes)
            + self.observation.as_ref().map_or(0, |o| o.len() * 8)
            + key_len * std::mem::size_of::<TargetBits>()
    }
}

/// Reads what a learner observes of the robot.
pub type Observer = dyn Fn(&Robot) -> Vec<f64> + Send + Sync;

/// Executes one primitive with `execute` and judges it: the one decision-step path. Judging
/// (`criteria.judge`, which settles and runs the gait) only happens when the robot is upright;
/// when it judges `Fallen` the robot is restored to the state right after the execution, so the
/// robot is left there for a `Fallen` outcome (and unspecified otherwise). MuJoCo's failures
/// (divergence, `mju_error`) are outcomes; other errors are errors.
pub fn decision_step(
    robot: &mut Robot,
    execute: impl FnOnce(&mut Robot) -> mujoco::Result<()>,
    criteria: &StandCriteria,
    gait: &GaitParams,
    observer: Option<&Observer>,
) -> mujoco::Result<StepRecord> {
    let steps0 = robot.steps();
    if let Err(e) = simulation_failure(execute(robot))? {
        return Ok(StepRecord {
            after: None,
            execute_steps: robot.steps() - steps0,
            outcome: Err(e),
            judge_steps: 0,
            observation: None,
        });
    }
    let execute_steps = robot.steps() - steps0;
    let after = robot.snapshot();
    let outcome = if robot.posture() != Posture::Upright {
        Ok(Achievement::Fallen)
    } else {
        match simulation_failure(criteria.judge(robot, gait))? {
            Ok(Achievement::Fallen) => robot.restore(&after).map(|()| Achievement::Fallen),
            other => other,
        }
    };
    let judge_steps = robot.steps() - steps0 - execute_steps;
    let observation = match (&outcome, observer) {
        (Ok(Achievement::Fallen), Some(observe)) => Some(observe(robot)),
        _ => None,
    };
    Ok(StepRecord {
        after: Some(after),
        execute_steps,
        outcome,
        judge_steps,
        observation,
    })
}

/// MuJoCo's failures as an inner `Err`; other errors stay errors.
fn simulation_failure<T>(result: mujoco::Result<T>) -> mujoco::Result<Result<T, mujoco::Error>> {
    match result {
        Ok(v) => Ok(Ok(v)),
        Err(e @ (mujoco::Error::Diverged { .. } | mujoco::Error::Mujoco(_))) => Ok(Err(e)),
        Err(e) => Err(e),
    }
}

/// A start registered with a store: a model and a state, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StartId(u32);

/// The physics a start belongs to: the model's head, ground and timestep (everything else of
/// a model is fixed per experiment).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct ModelKey {
    head: Head,
    ground: String,
    timestep: u64,
}

impl ModelKey {
    fn of(model: &RobotModel) -> ModelKey {
        ModelKey {
            head: model.head,
            ground: model.ground.name(),
            timestep: model.model.timestep().to_bits(),
        }
    }
}

type Key = (StartId, Vec<TargetBits>);

struct Slot {
    record: Arc<StepRecord>,
    last_used: u64,
    bytes: usize,
}

#[derive(Default)]
struct Inner {
    starts: HashMap<(ModelKey, Vec<u64>), StartId>,
    map: HashMap<Key, Slot>,
    bytes: usize,
    clock: u64,
    stats: StoreStats,
}

/// What a store did, for benchmarks and timings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct StoreStats {
    /// Lookups answered by a record.
    pub hits: u64,
    /// Lookups that found nothing.
    pub misses: u64,
    /// mj_step calls the hits stood in for.
    pub saved_steps: u64,
    /// Records forgotten to stay within the budget.
    pub evicted: u64,
    /// Records held now, and their bytes.
    pub records: u64,
    pub bytes: u64,
    /// The most bytes held at any time (the budget, plus the record whose insertion went over
    /// it, at most).
    pub peak_bytes: u64,
}

/// Decision steps already simulated, keyed by (start, targets commanded since), shared by
/// every thread. See the module documentation.
pub struct TransitionStore {
    inner: Mutex<Inner>,
    budget: usize,
    observer: Option<(String, Box<Observer>)>,
}

impl TransitionStore {
    /// A store that forgets least recently used records beyond `budget` bytes.
    pub fn new(budget: usize) -> TransitionStore {
        TransitionStore {
            inner: Mutex::default(),
            budget,
            observer: None,
        }
    }

    /// Records the observation `observe` reads after every `Fallen` step, under a name that
    /// identifies what it reads (learners check it before trusting the observations).
    pub fn observing(mut self, name: String, observe: Box<Observer>) -> TransitionStore {
        self.observer = Some((name, observe));
        self
    }

    /// Bytes the store keeps at most.
    pub fn budget(&self) -> usize {
        self.budget
    }

    /// The observer's name, if the store observes.
    pub fn observer_name(&self) -> Option<&str> {
        self.observer.as_ref().map(|(n, _)| n.as_str())
    }

    /// The observer, for whoever simulates a step to insert here.
    pub fn observer(&self) -> Option<&Observer> {
        self.observer.as_ref().map(|(_, o)| o.as_ref())
    }

    /// The id of a start: the same for the same model and bitwise the same state, whoever
    /// registers it.
    pub fn start(&self, model: &RobotModel, state: &RobotSnapshot) -> StartId {
        let key = (ModelKey::of(model), state.bits());
        let mut inner = self.lock();
        let next = StartId(u32::try_from(inner.starts.len()).expect("fewer than 2^32 starts"));
        *inner.starts.entry(key).or_insert(next)
    }

    /// The record of the step that commands `history`'s last targets after the others from
    /// `start`, if remembered.
    pub fn get(&self, start: StartId, history: &[TargetBits]) -> Option<Arc<StepRecord>> {
        let mut inner = self.lock();
        inner.clock += 1;
        let now = inner.clock;
        // A borrowed key would need the map keyed by slices; the clone is small.
        let key = (start, history.to_vec());
        match inner.map.get_mut(&key) {
            Some(slot) => {
                slot.last_used = now;
                let record = slot.record.clone();
                inner.stats.hits += 1;
                inner.stats.saved_steps += record.steps();
                Some(record)
            }
            None => {
                inner.stats.misses += 1;
                None
            }
        }
    }

    /// Remembers a simulated step (a record already there, simulated by another thread
    /// meanwhile, is bitwise the same and stays).
    pub fn insert(
        &self,
        start: StartId,
        history: Vec<TargetBits>,
        record: StepRecord,
    ) -> Arc<StepRecord> {
        let bytes = record.bytes(history.len());
        let record = Arc::new(record);
        let mut inner = self.lock();
        inner.clock += 1;
        let now = inner.clock;
        let key = (start, history);
        if let Some(slot) = inner.map.get(&key) {
            return slot.record.clone();
        }
        inner.map.insert(
            key,
            Slot {
                record: record.clone(),
                last_used: now,
                bytes,
            },
        );
        inner.bytes += bytes;
        inner.stats.peak_bytes = inner.stats.peak_bytes.max(inner.bytes as u64);
        if inner.bytes > self.budget {
            Self::evict(&mut inner, self.budget / 4 * 3);
        }
        record
    }

    /// The remembered record, or the one `simulate` makes (then remembered); the flag tells
    /// whether it was simulated.
    pub fn get_or_simulate(
        &self,
        start: StartId,
        history: &[TargetBits],
        simulate: impl FnOnce() -> mujoco::Result<StepRecord>,
    ) -> mujoco::Result<(Arc<StepRecord>, bool)> {
        if let Some(record) = self.get(start, history) {
            return Ok((record, false));
        }
        let record = simulate()?;
        Ok((self.insert(start, history.to_vec(), record), true))
    }

    /// Forgets least recently used records until at most `target` bytes are held.
    fn evict(inner: &mut Inner, target: usize) {
        let mut ages: Vec<(u64, usize)> =
            inner.map.values().map(|s| (s.last_used, s.bytes)).collect();
        ages.sort_unstable();
        let mut excess = inner.bytes.saturating_sub(target);
        let mut cutoff = 0;
        for (last_used, bytes) in ages {
            if excess == 0 {
                break;
            }
            cutoff = last_used;
            excess = excess.saturating_sub(bytes);
        }
        let before = inner.map.len();
        inner.map.retain(|_, s| s.last_used > cutoff);
        inner.bytes = inner.map.values().map(|s| s.bytes).sum();
        inner.stats.evicted += (before - inner.map.len()) as u64;
    }

    pub fn stats(&self) -> StoreStats {
        let inner = self.lock();
        StoreStats {
            records: inner.map.len() as u64,
            bytes: inner.bytes as u64,
            ..inner.stats
        }
    }

    /// mj_step calls that hits have stood in for so far.
    pub fn saved_steps(&self) -> u64 {
        self.lock().stats.saved_steps
    }

    /// Records held.
    pub fn len(&self) -> usize {
        self.lock().map.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        self.inner.lock().expect("transition store lock")
    }
}

impl Default for TransitionStore {
    /// A store with [`TransitionStore::DEFAULT_BUDGET`].
    fn default() -> Self {
        TransitionStore::new(Self::DEFAULT_BUDGET)
    }
}

impl TransitionStore {
    /// Bytes a store keeps by default: 1.5 GiB, so that a run with its models, pools and
    /// documents stays well under 4 GiB (docs/performance.md).
    pub const DEFAULT_BUDGET: usize = 3 << 29;
}

/// A walk through the store from one start: the targets commanded so far, and where the
/// robot is. The search, the replays and the learner step through one of these, so each of
/// their steps is looked up first and simulated (through [`decision_step`]) only when new.
pub struct Path<'s> {
    store: &'s TransitionStore,
    start: StartId,
    history: Vec<TargetBits>,
    /// `states[d]`: the state after the first d steps (`states[0]` the start's); one shorter
    /// than `history + 1` after a failed step.
    states: Vec<RobotSnapshot>,
    /// The robot is at the last of `states` (else it is restored before simulating).
    robot_at_state: bool,
    /// mj_step calls simulated along this path, and those the store's records stood in for
    /// (reused, not simulated).
    pub simulated: u64,
    pub reused: u64,
}

impl<'s> Path<'s> {
    /// A path at the robot's current state, registered as a start of `store`.
    pub fn new(store: &'s TransitionStore, robot: &Robot) -> Path<'s> {
        let state = robot.snapshot();
        Path {
            store,
            start: store.start(robot.model(), &state),
            history: Vec::new(),
            states: vec![state],
            robot_at_state: true,
            simulated: 0,
            reused: 0,
        }
    }

    /// Back to the start (the robot is restored when a step must be simulated).
    pub fn reset(&mut self) {
        self.truncate(0);
    }

    /// Back to the state after the first `len` steps, which must all have succeeded.
    pub fn truncate(&mut self, len: usize) {
        assert!(
            len < self.states.len(),
            "truncate beyond the successful steps"
        );
        if len == self.history.len() {
            return;
        }
        self.history.truncate(len);
        self.states.truncate(len + 1);
        self.robot_at_state = false;
    }

    /// Steps taken since the start.
    pub fn len(&self) -> usize {
        self.history.len()
    }

    pub fn is_empty(&self) -> bool {
        self.history.is_empty()
    }

    /// The state after the current history; `None` after a failed step.
    pub fn state(&self) -> Option<&RobotSnapshot> {
        (self.states.len() == self.history.len() + 1).then(|| &self.states[self.history.len()])
    }

    /// Takes the step that commands `targets` with `execute` from the current state: the
    /// store's record, or simulated on `robot` and remembered. Afterwards the path is at the
    /// state after the execution (whatever the judge did next); call [`Path::sync`] before
    /// reading the robot.
    pub fn step(
        &mut self,
        robot: &mut Robot,
        targets: TargetBits,
        execute: impl FnOnce(&mut Robot) -> mujoco::Result<()>,
        criteria: &StandCriteria,
        gait: &GaitParams,
    ) -> mujoco::Result<Arc<StepRecord>> {
        let depth = self.history.len();
        assert!(
            self.states.len() == depth + 1,
            "a step after a failed one: reset or truncate first"
        );
        let state = &self.states[depth];
        let robot_at_state = self.robot_at_state;
        self.history.push(targets);
        let mut simulated = false;
        let store = self.store;
        let (record, _) = store.get_or_simulate(self.start, &self.history, || {
            simulated = true;
            if !robot_at_state {
                robot.restore(state)?;
            }
            decision_step(robot, execute, criteria, gait, store.observer())
        })?;
        if simulated {
            self.simulated += record.steps();
            // The robot is left at the state after the execution when judged Fallen.
            self.robot_at_state = matches!(record.outcome, Ok(Achievement::Fallen));
        } else {
            self.reused += record.steps();
            self.robot_at_state = false;
        }
        if let Some(after) = &record.after {
            self.states.push(after.clone());
        }
        Ok(record)
    }

    /// Puts the robot at the path's current state, if it is not there already.
    pub fn sync(&mut self, robot: &mut Robot) -> mujoco::Result<()> {
        let depth = self.history.len();
        if !self.robot_at_state && self.states.len() == depth + 1 {
            robot.restore(&self.states[depth])?;
            self.robot_at_state = true;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::primitives::{Primitive, commanded_targets, execute};
    use crate::robot::model::{MjcfSource, PhysicsOverrides};
    use crate::robot::servo::ServoParams;
    use crate::robot::{Ground, Head};

    fn model(head: Head) -> Arc<RobotModel> {
        let source = MjcfSource::builtin();
        Arc::new(
            RobotModel::load(&source, head, Ground::FLAT, PhysicsOverrides::default()).unwrap(),
        )
    }

    fn record(bytes_of_observation: usize) -> StepRecord {
        StepRecord {
            after: None,
            execute_steps: 1,
            outcome: Ok(Achievement::Fallen),
            judge_steps: 0,
            observation: Some(vec![0.0; bytes_of_observation / 8]),
        }
    }

    #[test]
    fn starts_are_the_same_model_and_state_bit_for_bit() {
        let original = model(Head::Original);
        let mut robot = Robot::new(original.clone(), ServoParams::default()).unwrap();
        let store = TransitionStore::new(1 << 20);
        let at_spawn = robot.snapshot();
        let id = store.start(&original, &at_spawn);
        assert_eq!(store.start(&original, &at_spawn.clone()), id);
        robot.tick().unwrap();
        assert_ne!(store.start(&original, &robot.snapshot()), id);
        let round = model(Head::Round);
        let other = Robot::new(round.clone(), ServoParams::default()).unwrap();
        assert_ne!(store.start(&round, &other.snapshot()), id);
    }

    #[test]
    fn least_recently_used_records_go_first() {
        let per_record = record(1024).bytes(1);
        // Room for ten records; the eleventh insertion forgets down to three quarters.
        let store = TransitionStore::new(per_record * 10);
        let start = StartId(0);
        let key = |i: u64| vec![[i; 6]];
        for i in 0..10 {
            store.insert(start, key(i), record(1024));
        }
        assert!(store.get(start, &key(0)).is_some(), "touch the oldest");
        store.insert(start, key(10), record(1024));
        let stats = store.stats();
        assert!(stats.evicted >= 3, "{stats:?}");
        assert!(stats.bytes as usize <= per_record * 10 / 4 * 3, "{stats:?}");
        assert!(stats.peak_bytes as usize == per_record * 11, "{stats:?}");
        assert!(store.get(start, &key(0)).is_some(), "recently used: kept");
        assert!(store.get(start, &key(10)).is_some(), "newest: kept");
        assert!(
            store.get(start, &key(1)).is_none(),
            "least recently used: forgotten"
        );
    }

    /// The same walks through a store that forgets nearly everything and one that forgets
    /// nothing give bitwise the same records, and the roomy one simulates each step once.
    #[test]
    fn what_a_store_forgets_changes_the_work_not_the_records() {
        let original = model(Head::Original);
        let gait = GaitParams::builtin();
        let criteria = StandCriteria::default();
        let primitives: Vec<Primitive> = ["000000", "++++xx", "0000x+"]
            .iter()
            .map(|m| m.parse().unwrap())
            .collect();
        let walks: Vec<Vec<usize>> =
            vec![vec![0, 1], vec![1, 2], vec![0, 1], vec![2, 2], vec![1, 2]];
        let walk_all = |store: &TransitionStore| -> (Vec<Vec<u64>>, u64) {
            let mut robot = Robot::new(original.clone(), ServoParams::default()).unwrap();
            let mut path = Path::new(store, &robot);
            let mut seen = Vec::new();
            for walk in &walks {
                path.reset();
                for &a in walk {
                    path.sync(&mut robot).unwrap();
                    let targets = commanded_targets(&robot, &primitives[a]).map(f64::to_bits);
                    let r = path
                        .step(
                            &mut robot,
                            targets,
                            |r| execute(r, &primitives[a], 0.3),
                            &criteria,
                            &gait,
                        )
                        .unwrap();
                    let mut bits = r.after.as_ref().unwrap().bits();
                    bits.push(r.steps());
                    seen.push(bits);
                }
            }
            (seen, path.simulated)
        };
        let roomy = TransitionStore::new(1 << 30);
        let tiny = TransitionStore::new(1);
        let (a, simulated_roomy) = walk_all(&roomy);
        let (b, simulated_tiny) = walk_all(&tiny);
        assert!(a == b, "records differ with what the store remembers");
        // Distinct steps: [0], [0,1], [1], [1,2], [2], [2,2].
        assert_eq!(roomy.len(), 6);
        assert!(
            simulated_tiny > simulated_roomy,
            "{simulated_tiny} vs {simulated_roomy}"
        );
        assert!(tiny.stats().evicted > 0);
    }
}
