# Generated from ../physics_design.yaml by `runner physics generate`; do not edit.
# The physics multiverse's variant joint_2 (docs/physics.md): ../full_grid.yaml with
#   physics.friction = 0.6670345794095542
#   physics.servo_kp = 8.919053362520408
#   physics.servo_kv = 0.16817928305074292
#   physics.servo_torque = 1.8340080864093424
#   servo.speed_rad_s = 7.205333563323266
#   physics.armature = 0.001189207115002721
#   physics.joint_damping = 0.04204482076268573
#   physics.leg_spring = 713.5242690016327
#   physics.head_mass = 0.10374716437208077
#   physics.contact_timeconst = 0.007135242690016326
# Run it with: runner <this file> --out results/physics/joint_2
name: physics_joint_2
seed: 1
jobs: 2

grid:
  vocabularies: [V1, V2, V3, V4, V5, V6]
  heads: [original, vertical, round]
  # Slope cells replay the flat cell's solutions (robustness), so flat must be listed.
  grounds: [flat, up22, down22, left22, right22, up30, down30, left30, right30]

# Full search: every sequence of up to `depth` primitives, each held `hold_s` seconds.
search:
  depth: 3
  hold_s: 0.75

gait: ../gait.yaml
vocabularies: ../vocabularies.yaml

# Q(lambda) with the paper's settings (Section 5).
learning:
  enabled: true
  epsilon: 0.3
  alpha: 0.4
  gamma: 0.95
  lambda: 0.9
  seeds: 10
  episodes: 150
  grounds: [flat]

# MCAP logs of the solutions: none | solutions | all (all is large).
logging: none

# Optional field-by-field overrides of the built-in parameters, e.g.
# knockdown: { force_n: [5, 25] }
# servo: { speed_rad_s: 6.98 }
# criteria: { run_s: 2.0 }
# Another MJCF folder and physics overrides (all heads, or one), e.g.
# mjcf: ../mjcf
# physics: { timestep: 0.002, heads: { round: { timestep: 0.001 } } }
physics:
  friction: 0.6670345794095542
  servo_kp: 8.919053362520408
  servo_kv: 0.16817928305074292
  servo_torque: 1.8340080864093424
  armature: 0.001189207115002721
  joint_damping: 0.04204482076268573
  leg_spring: 713.5242690016327
  head_mass: 0.10374716437208077
  contact_timeconst: 0.007135242690016326
servo:
  speed_rad_s: 7.205333563323266
