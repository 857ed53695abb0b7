# The physics multiverse's design, pre-registered in docs/physics.md: the paper's full grid with
# the robot's unpublished parameters moved one at a time to a low and a high level, plus joint
# draws over all of them. Not an experiment: it generates them, byte for byte,
#   runner physics generate experiments/physics_design.yaml --out experiments/physics
# and each generated file is an ordinary experiment:
#   runner experiments/physics/<variant>.yaml --out results/physics/<variant>
base: full_grid.yaml
# Logs change no result; 162 cells of solution logs would be about 1.6 GB a variant.
logging: none
# Centred Latin hypercube on a log scale; each parameter's order of the quarters is shuffled
# (Fisher–Yates) from ChaCha8 seeded joint_seed, parameter by parameter in this file's order.
joint_draws: 4
joint_seed: 31
parameters:
  - { name: friction, key: physics.friction, baseline: 1.0, low: 0.6, high: 1.4 }
  - { name: servo_kp, key: physics.servo_kp, baseline: 15, low: 7.5, high: 30 }
  - { name: servo_kv, key: physics.servo_kv, baseline: 0.2, low: 0.1, high: 0.4 }
  - { name: servo_torque, key: physics.servo_torque, baseline: 1.5, low: 1.0, high: 2.0 }
  # 60° in 0.15 s (the baseline), 0.20 s and 0.12 s.
  - { name: servo_speed, key: servo.speed_rad_s, baseline: 6.981317007977318, low: 5.235987755982988, high: 8.726646259971647 }
  - { name: armature, key: physics.armature, baseline: 0.002, low: 0.001, high: 0.004 }
  - { name: joint_damping, key: physics.joint_damping, baseline: 0.05, low: 0.025, high: 0.1 }
  - { name: leg_spring, key: physics.leg_spring, baseline: 600, low: 300, high: 1200 }
  - { name: head_mass, key: physics.head_mass, baseline: 0.12, low: 0.08, high: 0.16 }
  # As amended on 2026-12-24 (docs/physics.md): the model's mixed contact time constant.
  - { name: contact_timeconst, key: physics.contact_timeconst, baseline: 0.012, low: 0.006, high: 0.024 }
