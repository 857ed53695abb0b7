//! Q(λ) + RBF on toy MDPs with known optimal policies, through the same `Environment` trait the
//! robot task implements.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::qlambda::{Environment, Mode, QLambda, QLambdaParams, Transition};
use super::rbf::{Dimension, RbfNetwork};

/// A `size × size` grid, goal in the corner (0, 0); actions: −x, +x, −y, +y (walls stop you).
/// The paper's rewards: 150 at the goal, −1 when the step limit runs out, 0 otherwise.
struct Grid {
    size: i32,
    at: (i32, i32),
    steps: usize,
    limit: usize,
}

impl Environment for Grid {
    type Error = std::convert::Infallible;
    fn num_actions(&self) -> usize {
        4
    }
    fn observe(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend([self.at.0 as f64, self.at.1 as f64]);
    }
    fn step(&mut self, action: usize) -> Result<Transition, Self::Error> {
        let (dx, dy) = [(-1, 0), (1, 0), (0, -1), (0, 1)][action];
        let clamp = |v: i32| v.clamp(0, self.size - 1);
        self.at = (clamp(self.at.0 + dx), clamp(self.at.1 + dy));
        self.steps += 1;
        Ok(if self.at == (0, 0) {
            Transition {
                reward: 150.0,
                terminal: true,
                success: true,
            }
        } else if self.steps >= self.limit {
            Transition {
                reward: -1.0,
                terminal: true,
                success: false,
            }
        } else {
            Transition {
                reward: 0.0,
                terminal: false,
                success: false,
            }
        })
    }
}

fn grid_net(size: i32) -> RbfNetwork {
    let d = Dimension::centred_on(0.0, (size - 1) as f64, size as usize, false);
    RbfNetwork::new(vec![d, d]).unwrap()
}

/// Trains on random starts; returns the per-episode successes.
fn train_grid(q: &mut QLambda, size: i32, episodes: usize, seed: u64) -> Vec<bool> {
    let mut explore = ChaCha8Rng::seed_from_u64(seed);
    let mut starts = ChaCha8Rng::seed_from_u64(seed);
    starts.set_stream(1);
    (0..episodes)
        .map(|_| {
            let mut env = Grid {
                size,
                at: (starts.random_range(0..size), starts.random_range(0..size)),
                steps: 0,
                limit: 30,
            };
            if env.at == (0, 0) {
                env.at = (size - 1, size - 1);
            }
            q.run_episode(&mut env, Mode::Learn, &mut explore)
                .unwrap()
                .success
        })
        .collect()
}

#[test]
fn grid_world_learns_shortest_paths() {
    // With the paper's constant α = 0.4 the weights keep fluctuating; on this 4 × 4 grid 2000
    // episodes give the exact optimal policy for 40 of 40 seeds tried (1000: 37 of 40).
    let size = 4;
    let mut q = QLambda::new(grid_net(size), 4, QLambdaParams::default());
    let successes = train_grid(&mut q, size, 2000, 7);
    let late = successes[1900..].iter().filter(|&&s| s).count();
    assert!(late > 90, "only {late}/100 late episodes succeeded");
    // The greedy policy from every cell walks a shortest path (Manhattan distance).
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for x in 0..size {
        for y in 0..size {
            if (x, y) == (0, 0) {
                continue;
            }
            let mut env = Grid {
                size,
                at: (x, y),
                steps: 0,
                limit: 30,
            };
            let stats = q.run_episode(&mut env, Mode::Greedy, &mut rng).unwrap();
            assert!(stats.success, "from ({x}, {y}): {:?}", stats.actions);
            assert_eq!(
                stats.steps,
                (x + y) as usize,
                "from ({x}, {y}): {:?}",
                stats.actions
            );
        }
    }
}

/// A ring of cells, goal at cell 0; actions: step −1 or +1 (mod n). Discounting makes the
/// shorter way round optimal, and only a periodic RBF dimension sees cell n−1 beside cell 0.
struct Ring {
    cells: i64,
    at: i64,
    steps: usize,
}

impl Environment for Ring {
    type Error = std::convert::Infallible;
    fn num_actions(&self) -> usize {
        2
    }
    fn observe(&self, out: &mut Vec<f64>) {
        out.clear();
        out.push(self.at as f64);
    }
    fn step(&mut self, action: usize) -> Result<Transition, Self::Error> {
        self.at = (self.at + if action == 0 { -1 } else { 1 }).rem_euclid(self.cells);
        self.steps += 1;
        let done = self.at == 0;
        let out = self.steps >= 20;
        Ok(Transition {
            reward: if done {
                150.0
            } else if out {
                -1.0
            } else {
                0.0
            },
            terminal: done || out,
            success: done,
        })
    }
}

/// With the paper's parameters, 1000 episodes give the shortest way from every cell for 20 of
/// 20 seeds tried.
#[test]
fn ring_world_takes_the_short_way_round() {
    const EPISODES: usize = 1000;
    let cells = 10;
    let d = Dimension::centred_on(0.0, cells as f64, cells as usize, true);
    let net = RbfNetwork::new(vec![d]).unwrap();
    let mut q = QLambda::new(net, 2, QLambdaParams::default());
    let mut explore = ChaCha8Rng::seed_from_u64(3);
    let mut starts = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..EPISODES {
        let mut env = Ring {
            cells,
            at: starts.random_range(1..cells),
            steps: 0,
        };
        q.run_episode(&mut env, Mode::Learn, &mut explore).unwrap();
    }
    for start in 1..cells {
        if start == cells / 2 {
            continue; // both ways are equally short
        }
        let mut env = Ring {
            cells,
            at: start,
            steps: 0,
        };
        let stats = q.run_episode(&mut env, Mode::Greedy, &mut explore).unwrap();
        let shortest = start.min(cells - start) as usize;
        assert!(
            stats.success && stats.steps == shortest,
            "from {start}: {stats:?}"
        );
    }
}

#[test]
fn same_seed_same_curve_bitwise_in_parallel_too() {
    let run = |seed: u64| {
        let mut q = QLambda::new(grid_net(4), 4, QLambdaParams::default());
        let curve = train_grid(&mut q, 4, 60, seed);
        let bits: Vec<u64> = q.weights().iter().map(|w| w.to_bits()).collect();
        (curve, bits)
    };
    let sequential: Vec<_> = (0..4).map(run).collect();
    let parallel: Vec<_> = (0..4u64).into_par_iter().map(run).collect();
    assert_eq!(sequential, parallel);
    assert_eq!(sequential[1], run(1));
    // Different seeds learn differently (the test could tell runs apart).
    assert_ne!(sequential[0].1, sequential[1].1);
}

#[test]
fn params_parse_from_the_documented_yaml() {
    use super::{LearningParams, StartSampling, StateVar};
    use crate::robot::Motor;
    let yaml = "seeds: 3\nsampling: by_posture\nqlambda: { epsilon: 0.1 }\nstate:\n  \
                - { var: roll, partitions: 8 }\n  - { var: pitch, partitions: 5 }\n  \
                - { var: { target: twist }, partitions: 3 }\n";
    let p: LearningParams = serde_saphyr::from_str(yaml).unwrap();
    assert_eq!((p.seeds, p.episodes), (3, 150));
    assert_eq!(p.sampling, StartSampling::ByPosture);
    assert_eq!(p.state.len(), 3);
    assert_eq!(p.state[2].var, StateVar::Target(Motor::Twist));
    assert_eq!((p.qlambda.epsilon, p.qlambda.alpha), (0.1, 0.4));
    assert!(serde_saphyr::from_str::<LearningParams>("seedz: 3\n").is_err());
}
