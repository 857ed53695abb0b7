# Generated from ../physics_design.yaml by `runner physics generate`; do not edit.
# The physics multiverse's variant joint_4 (docs/physics.md): ../full_grid.yaml with
#   physics.friction = 0.8244086594153326
#   physics.servo_kp = 25.226892457611434
#   physics.servo_kv = 0.23784142300054423
#   physics.servo_torque = 1.0905077326652577
#   servo.speed_rad_s = 8.18683953650617
#   physics.armature = 0.002378414230005442
#   physics.joint_damping = 0.08408964152537146
#   physics.leg_spring = 356.76213450081633
#   physics.head_mass = 0.12337686603263526
#   physics.contact_timeconst = 0.010090756983044574
# Run it with: runner <this file> --out results/physics/joint_4
name: physics_joint_4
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
  friction: 0.8244086594153326
  servo_kp: 25.226892457611434
  servo_kv: 0.23784142300054423
  servo_torque: 1.0905077326652577
  armature: 0.002378414230005442
  joint_damping: 0.08408964152537146
  leg_spring: 356.76213450081633
  head_mass: 0.12337686603263526
  contact_timeconst: 0.010090756983044574
servo:
  speed_rad_s: 8.18683953650617
