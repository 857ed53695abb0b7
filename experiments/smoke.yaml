# A tiny grid for a quick end-to-end run: 2 vocabularies x 1 head x 2 grounds = 4 cells.
# Depth 2: the shallowest search with stand-ups, so its logs show the robot fall and get up.
#   runner experiments/smoke.yaml
name: smoke
seed: 7
jobs: 2

grid:
  vocabularies: [V1, V4]
  heads: [original]
  grounds: [flat, up22]

search:
  depth: 2
  hold_s: 0.75

vocabularies: vocabularies.yaml

learning:
  enabled: true
  seeds: 1
  episodes: 5

logging: solutions
