# The largest grid the CI reproduction test affords on 2 cores next to the build and the other
# tests (about 2 minutes): all six vocabularies at the paper's depth with the original head, on
# flat ground and one slope, with a smaller learning budget (2 seeds x 60 episodes instead of
# 10 x 150). Three heads took about 6 minutes more, which the 25-minute CI budget does not
# leave. Its Table 2 is NOT the paper's grid (results/full_grid is); tests/table2_ci.rs checks
# that it reproduces results/ci_grid/ exactly and that Co and Flx equal the paper's columns.
#   runner experiments/ci_grid.yaml
name: ci_grid
seed: 1
jobs: 2

grid:
  vocabularies: [V1, V2, V3, V4, V5, V6]
  heads: [original]
  grounds: [flat, up22]

search:
  depth: 3
  hold_s: 0.75

gait: gait.yaml
vocabularies: vocabularies.yaml

learning:
  enabled: true
  epsilon: 0.3
  alpha: 0.4
  gamma: 0.95
  lambda: 0.9
  seeds: 2
  episodes: 60
  grounds: [flat]

logging: none
