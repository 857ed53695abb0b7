# The full grid's flat searches under other seeds, for BDI's rank stability over knockdown seeds
# (issue [Table2]; docs/report.md, "BDI over knockdown seeds"). The seed decides the canonical
# initial states (one knockdown per head and class); everything else equals full_grid.yaml.
#   runner experiments/knockdown_seeds.yaml --seed 2     (results/knockdown_seeds_seed2/)
#   ... seeds 3, 4, 5, then
#   runner report results/full_grid --seed-runs results/knockdown_seeds_seed{2,3,4,5}
# About 4 minutes per seed on 2 cores (18 flat cells, no learning, no slopes).
name: knockdown_seeds
seed: 1
jobs: 2

grid:
  vocabularies: [V1, V2, V3, V4, V5, V6]
  heads: [original, vertical, round]
  grounds: [flat]

search:
  depth: 3
  hold_s: 0.75
  # BDI needs the solutions only: no half-timestep replays (they do not change BDI).
  sensitivity: false

gait: gait.yaml
vocabularies: vocabularies.yaml

learning:
  enabled: false

logging: none
