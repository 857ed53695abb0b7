# A tiny grid for a quick end-to-end run: 2 vocabularies x 1 head x 2 grounds = 4 cells.
#   runner experiments/smoke.yaml
name: smoke
seed: 7
jobs: 2

grid:
  vocabularies: [V1, V4]
  heads: [original]
  grounds: [flat, up22]

search:
  depth: 1
  hold_s: 0.75

vocabularies: vocabularies.yaml

learning:
  enabled: true
  seeds: 1
  episodes: 5

logging: solutions
