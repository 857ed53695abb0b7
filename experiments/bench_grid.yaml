# The grid of `runner bench grid`: 2 vocabularies x 2 heads x 2 grounds = 8 cells, big enough
# for two workers to overlap, small enough to run twice (1 and 2 threads) in about a minute.
name: bench_grid
seed: 3
jobs: 2

grid:
  vocabularies: [V1, V5]
  heads: [original, round]
  grounds: [flat, up22]

search:
  depth: 2
  hold_s: 0.75

vocabularies: vocabularies.yaml

learning:
  enabled: true
  seeds: 2
  episodes: 20

logging: none
