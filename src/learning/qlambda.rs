//! Watkins' Q(λ) with a linear function approximator over the RBF features (paper, Section 4;
//! the exact update order is in docs/learning.md, "One step").
//!
//! Q(s, a) = w_a · φ(s). Traces are per action and feature. Replacing traces follow the
//! Reinforcement Learning Toolbox the paper used: on a visit e_a,i ← max(e_a,i, φ_i(s)), which is
//! the classic "set to 1" for binary features; the traces of other actions on those features are
//! left alone unless `clear_other_actions` (Singh & Sutton's variant) is set. After each update
//! the traces decay by γλ, or are cut to zero when the next action is exploratory (Watkins);
//! traces that fall below `trace_threshold` are dropped, as in the Toolbox.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::rbf::{RbfNetwork, SparseFeatures};

/// Learning parameters; the defaults are the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct QLambdaParams {
    pub epsilon: f64,
    pub alpha: f64,
    pub gamma: f64,
    pub lambda: f64,
    /// Traces below this are set to zero (the Toolbox's "ETraceTreshold", 0.001).
    pub trace_threshold: f64,
    /// On a visit, also zero the traces of the other actions on the visited features.
    pub clear_other_actions: bool,
}

impl Default for QLambdaParams {
    fn default() -> Self {
        QLambdaParams {
            epsilon: 0.3,
            alpha: 0.4,
            gamma: 0.95,
            lambda: 0.9,
            trace_threshold: 0.001,
            clear_other_actions: false,
        }
    }
}

/// What one action did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    pub reward: f64,
    /// The episode is over: no bootstrap from the next state.
    pub terminal: bool,
    /// The episode reached its goal (only meaningful with `terminal`).
    pub success: bool,
}

/// An episodic task with discrete actions and a continuous state the RBF network encodes. The
/// caller puts it at its start state; it must end every episode in finitely many steps.
pub trait Environment {
    type Error;
    fn num_actions(&self) -> usize;
    /// Writes the current state (one value per RBF dimension) into `out`.
    fn observe(&self, out: &mut Vec<f64>);
    fn step(&mut self, action: usize) -> Result<Transition, Self::Error>;
}

/// Whether an episode learns and explores, or follows the greedy policy unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Learn,
    Greedy,
}

/// One episode's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct EpisodeStats {
    pub steps: usize,
    /// Undiscounted sum of rewards.
    pub reward: f64,
    pub success: bool,
    /// The actions taken, in order.
    pub actions: Vec<usize>,
    /// Steps whose action was exploratory (not greedy).
    pub explored: usize,
}

/// Index of the largest value; ties go to the lowest index.
pub fn argmax(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate().skip(1) {
        if v > values[best] {
            best = i;
        }
    }
    best
}

/// The learner: weights and traces, `actions × features`, row per action.
#[derive(Debug, Clone)]
pub struct QLambda {
    pub params: QLambdaParams,
    rbf: RbfNetwork,
    actions: usize,
    weights: Vec<f64>,
    traces: Vec<f64>,
    /// (action, feature) slots with a nonzero trace, so decay and updates touch only those.
    live: Vec<usize>,
}

impl QLambda {
    /// Weights start at zero.
    pub fn new(rbf: RbfNetwork, actions: usize, params: QLambdaParams) -> QLambda {
        assert!(actions > 0, "Q(λ) needs at least one action");
        let n = actions * rbf.len();
        QLambda {
            params,
            rbf,
            actions,
            weights: vec![0.0; n],
            traces: vec![0.0; n],
            live: Vec::new(),
        }
    }

    pub fn rbf(&self) -> &RbfNetwork {
        &self.rbf
    }
    pub fn num_actions(&self) -> usize {
        self.actions
    }
    /// Weights, row `a` = `w_a`.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    pub fn weights_mut(&mut self) -> &mut [f64] {
        &mut self.weights
    }
    pub fn traces(&self) -> &[f64] {
        &self.traces
    }
    fn row(&self, action: usize) -> &[f64] {
        let n = self.rbf.len();
        &self.weights[action * n..(action + 1) * n]
    }

    pub fn q(&self, phi: &SparseFeatures, action: usize) -> f64 {
        phi.dot(self.row(action))
    }

    pub fn q_values(&self, phi: &SparseFeatures, out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..self.actions).map(|a| self.q(phi, a)));
    }

    /// ε-greedy: one uniform draw decides exploring (< ε), a second picks the action uniformly
    /// among all actions. With ε = 0 the generator is not touched.
    pub fn choose(&self, q: &[f64], epsilon: f64, rng: &mut ChaCha8Rng) -> usize {
        if epsilon > 0.0 && rng.random::<f64>() < epsilon {
            rng.random_range(0..q.len())
        } else {
            argmax(q)
        }
    }

    pub fn reset_traces(&mut self) {
        for &i in &self.live {
            self.traces[i] = 0.0;
        }
        self.live.clear();
    }

    /// Replacing traces for a visit of (s, a): e_a,i ← max(e_a,i, φ_i(s)).
    pub fn visit(&mut self, phi: &SparseFeatures, action: usize) {
        let n = self.rbf.len();
        for (i, v) in phi.iter() {
            if self.params.clear_other_actions {
                for b in (0..self.actions).filter(|&b| b != action) {
                    self.traces[b * n + i] = 0.0;
                }
            }
            let slot = action * n + i;
            if self.traces[slot] == 0.0 {
                self.live.push(slot);
            }
            self.traces[slot] = self.traces[slot].max(v);
        }
        if self.params.clear_other_actions {
            let traces = &self.traces;
            self.live.retain(|&s| traces[s] != 0.0);
        }
    }

    /// w ← w + α δ e.
    pub fn apply(&mut self, delta: f64) {
        let step = self.params.alpha * delta;
        for &i in &self.live {
            self.weights[i] += step * self.traces[i];
        }
    }

    /// e ← γλ e, dropping traces below the threshold.
    pub fn decay(&mut self) {
        let factor = self.params.gamma * self.params.lambda;
        let threshold = self.params.trace_threshold;
        let traces = &mut self.traces;
        self.live.retain(|&i| {
            traces[i] *= factor;
            if traces[i].abs() < threshold || traces[i] == 0.0 {
                traces[i] = 0.0;
                false
            } else {
                true
            }
        });
        // Keep slot order canonical so the sums in `apply` do not depend on visit history
        // beyond the trace values themselves (they are independent slots, but sorted is cheap).
        self.live.sort_unstable();
    }

    /// One episode from the environment's current state. In `Learn` mode, per step (S&B's
    /// Watkins Q(λ)): take a; observe r, s'; choose a' ε-greedily from Q(s', ·); visit (s, a);
    /// δ = r + γ max Q(s', ·) − Q(s, a) (no γ term at a terminal s'); w += α δ e; then e ← γλ e
    /// if a' is greedy (Q(s', a') equals the maximum), else e ← 0.
    pub fn run_episode<E: Environment>(
        &mut self,
        env: &mut E,
        mode: Mode,
        rng: &mut ChaCha8Rng,
    ) -> Result<EpisodeStats, E::Error> {
        assert_eq!(env.num_actions(), self.actions, "action count mismatch");
        let epsilon = match mode {
            Mode::Learn => self.params.epsilon,
            Mode::Greedy => 0.0,
        };
        self.reset_traces();
        let mut state = Vec::new();
        let mut phi = SparseFeatures::default();
        let mut phi_next = SparseFeatures::default();
        let mut q = Vec::new();
        env.observe(&mut state);
        self.rbf.features(&state, &mut phi);
        self.q_values(&phi, &mut q);
        let mut action = self.choose(&q, epsilon, rng);
        let mut stats = EpisodeStats {
            steps: 0,
            reward: 0.0,
            success: false,
            actions: Vec::new(),
            explored: usize::from(q[action] < q[argmax(&q)]),
        };
        loop {
            let q_sa = q[action];
            let t = env.step(action)?;
            stats.steps += 1;
            stats.reward += t.reward;
            stats.actions.push(action);
            if t.terminal {
                stats.success = t.success;
                if mode == Mode::Learn {
                    self.visit(&phi, action);
                    self.apply(t.reward - q_sa);
                }
                break;
            }
            env.observe(&mut state);
            self.rbf.features(&state, &mut phi_next);
            self.q_values(&phi_next, &mut q);
            let next = self.choose(&q, epsilon, rng);
            let max_next = q[argmax(&q)];
            let greedy = q[next] == max_next;
            stats.explored += usize::from(!greedy);
            if mode == Mode::Learn {
                self.visit(&phi, action);
                self.apply(t.reward + self.params.gamma * max_next - q_sa);
                if greedy {
                    self.decay();
                } else {
                    self.reset_traces();
                }
                // The update changed w: the Q(s', ·) used next step must be current.
                self.q_values(&phi_next, &mut q);
            }
            std::mem::swap(&mut phi, &mut phi_next);
            action = next;
        }
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::super::rbf::Dimension;
    use super::*;
    use rand::SeedableRng;

    /// A 1-D network with one partition: a single feature, always 1 — a table of one state.
    fn one_state(actions: usize, params: QLambdaParams) -> QLambda {
        let rbf = RbfNetwork::new(vec![Dimension {
            min: 0.0,
            max: 1.0,
            partitions: 1,
            periodic: false,
        }])
        .unwrap();
        QLambda::new(rbf, actions, params)
    }

    /// Tabular: `states` partitions, state k observed as the centre of partition k, so φ is
    /// nearly one-hot (neighbours get e^{-2}-ish shares).
    fn features_of(net: &RbfNetwork, x: f64) -> SparseFeatures {
        let mut f = SparseFeatures::default();
        net.features(&[x], &mut f);
        f
    }

    #[test]
    fn argmax_breaks_ties_to_the_lowest_index() {
        assert_eq!(argmax(&[1.0, 3.0, 3.0, 2.0]), 1);
        assert_eq!(argmax(&[0.0, 0.0]), 0);
        assert_eq!(argmax(&[-1.0, -0.5]), 1);
    }

    #[test]
    fn replacing_traces_take_the_max_and_decay() {
        let params = QLambdaParams {
            trace_threshold: 0.0,
            ..QLambdaParams::default()
        };
        let net = RbfNetwork::new(vec![Dimension {
            min: 0.0,
            max: 1.0,
            partitions: 4,
            periodic: false,
        }])
        .unwrap();
        let mut q = QLambda::new(net.clone(), 2, params);
        let a = features_of(&net, 0.375); // partition 1's centre: features 0, 1, 2
        let b = features_of(&net, 0.45); // features 0..=2 as well, shifted towards 2
        q.visit(&a, 0);
        for (i, v) in a.iter() {
            assert_eq!(q.traces()[i], v);
        }
        q.decay();
        let gl = 0.95 * 0.9;
        q.visit(&b, 0);
        for i in 0..3 {
            let old = a.iter().find(|p| p.0 == i).map_or(0.0, |p| p.1) * gl;
            let new = b.iter().find(|p| p.0 == i).map_or(0.0, |p| p.1);
            assert_eq!(q.traces()[i], old.max(new), "feature {i}");
        }
        // Both branches of the max happen: feature 0 keeps its decayed trace, feature 2 is
        // replaced by the new visit.
        assert!(a.values[0] * gl > b.values[0] && a.values[2] * gl < b.values[2]);
        // The other action's traces are untouched (Toolbox semantics)…
        q.visit(&a, 1);
        q.visit(&b, 0);
        assert!(q.traces()[4 + 1] > 0.0);
        // …unless asked to clear them.
        let mut c = QLambda::new(
            net.clone(),
            2,
            QLambdaParams {
                clear_other_actions: true,
                ..params
            },
        );
        c.visit(&a, 1);
        c.visit(&b, 0);
        assert!(c.traces()[4..8].iter().all(|&t| t == 0.0));
        assert!(c.traces()[0..3].iter().all(|&t| t > 0.0));
    }

    #[test]
    fn traces_below_threshold_are_dropped() {
        let mut q = one_state(1, QLambdaParams::default());
        let phi = features_of(q.rbf(), 0.5);
        q.visit(&phi, 0);
        let gl: f64 = 0.95 * 0.9;
        // 0.855^k < 0.001 first at k = 44.
        let k = (0.001f64.ln() / gl.ln()).ceil() as usize;
        for _ in 0..k - 1 {
            q.decay();
        }
        assert!(q.traces()[0] > 0.0);
        q.decay();
        assert_eq!(q.traces()[0], 0.0);
    }

    /// Two states in a row, scripted: from s0 action 0 leads to s1 (reward 1), from s1 any
    /// action ends the episode with reward 10.
    struct Scripted {
        at: usize,
    }
    impl Environment for Scripted {
        type Error = ();
        fn num_actions(&self) -> usize {
            2
        }
        fn observe(&self, out: &mut Vec<f64>) {
            out.clear();
            out.push(0.25 + 0.5 * self.at as f64);
        }
        fn step(&mut self, _action: usize) -> Result<Transition, ()> {
            self.at += 1;
            Ok(Transition {
                reward: if self.at == 1 { 1.0 } else { 10.0 },
                terminal: self.at == 2,
                success: self.at == 2,
            })
        }
    }

    fn two_states(params: QLambdaParams) -> QLambda {
        // Two partitions, radius 0: exactly one-hot features, a table.
        let rbf = RbfNetwork::with_shape(
            vec![Dimension {
                min: 0.0,
                max: 1.0,
                partitions: 2,
                periodic: false,
            }],
            0.5,
            0,
        )
        .unwrap();
        QLambda::new(rbf, 2, params)
    }

    #[test]
    fn greedy_episode_updates_by_hand() {
        let params = QLambdaParams {
            epsilon: 0.0,
            ..QLambdaParams::default()
        };
        let mut q = two_states(params);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let stats = q
            .run_episode(&mut Scripted { at: 0 }, Mode::Learn, &mut rng)
            .unwrap();
        assert_eq!(stats.actions, vec![0, 0]);
        // Step 1: δ = 1 + γ·0 − 0 = 1, e(s0,0) = 1 → w(0,s0) = α = 0.4; trace decays to γλ.
        // Step 2 (terminal): δ = 10 − 0 = 10; e(s0,0) = γλ, e(s1,0) = 1 →
        // w(0,s0) = 0.4 + 0.4·10·0.855 = 3.82, w(0,s1) = 4.
        let w = q.weights();
        assert!((w[0] - 3.82).abs() < 1e-12, "{w:?}");
        assert!((w[1] - 4.0).abs() < 1e-12, "{w:?}");
        assert_eq!(&w[2..], &[0.0, 0.0]);
        // A second episode bootstraps: step 1 δ = 1 + 0.95·4 − 3.82 = 0.98.
        q.run_episode(&mut Scripted { at: 0 }, Mode::Learn, &mut rng)
            .unwrap();
        let w0 = 3.82 + 0.4 * 0.98;
        // Step 2: δ = 10 − 4 = 6; w(0,s0) += 0.4·6·0.855, w(0,s1) += 0.4·6.
        let w = q.weights();
        assert!((w[0] - (w0 + 0.4 * 6.0 * 0.855)).abs() < 1e-12, "{w:?}");
        assert!((w[1] - 6.4).abs() < 1e-12, "{w:?}");
    }

    #[test]
    fn exploratory_action_cuts_the_traces() {
        // ε = 1 and action 0 greedy in s1: a1 = 1 is exploratory and must cut the trace of
        // (s0, a0), a1 = 0 must carry it. Each run is checked against the draw it made.
        let params = QLambdaParams {
            epsilon: 1.0,
            ..QLambdaParams::default()
        };
        let mut cut = [false; 2];
        for seed in 0..16 {
            let mut q = two_states(params);
            q.weights_mut()[1] = 2.0; // w(0, s1): action 0 is greedy in s1
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let stats = q
                .run_episode(&mut Scripted { at: 0 }, Mode::Learn, &mut rng)
                .unwrap();
            let a0 = stats.actions[0];
            let a1 = stats.actions[1];
            let w = q.weights();
            // Step 1: δ = 1 + 0.95·2 − 0 = 2.9 on (s0, a0).
            let w_s0 = 0.4 * 2.9;
            // Step 2: δ = 10 − Q(s1, a1); reaches (s0, a0) only if a1 was greedy.
            let q_s1 = if a1 == 0 { 2.0 } else { 0.0 };
            let delta = 10.0 - q_s1;
            let carried = if a1 == 0 { 0.4 * delta * 0.855 } else { 0.0 };
            assert!(
                (w[a0 * 2] - (w_s0 + carried)).abs() < 1e-12,
                "seed {seed}: {w:?}"
            );
            assert!((w[a1 * 2 + 1] - (q_s1 + 0.4 * delta)).abs() < 1e-12);
            // In s0 both actions tie for the max, so only a1 = 1 is exploratory.
            assert_eq!(stats.explored, usize::from(a1 == 1));
            cut[a1] = true;
        }
        assert_eq!(cut, [true, true], "both branches exercised");
    }

    #[test]
    fn greedy_mode_changes_nothing_and_draws_nothing() {
        let mut q = two_states(QLambdaParams::default());
        q.weights_mut()[3] = 1.0; // w(1, s1)
        let before = q.weights().to_vec();
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut untouched = rng.clone();
        let stats = q
            .run_episode(&mut Scripted { at: 0 }, Mode::Greedy, &mut rng)
            .unwrap();
        assert_eq!(stats.actions, vec![0, 1]);
        assert_eq!(q.weights(), before.as_slice());
        assert_eq!(rng.random::<u64>(), untouched.random::<u64>());
    }
}
