# The pre-registered ensemble of [Ensemble I] and [Ensemble II] (docs/ensemble.md): the first
# 300 vocabularies of seed 1 of grammar ensemble-grammar/1, after V1-V6, x 3 heads x 9 grounds
# = 306 x 27 = 8262 ordinary cells of the runner (resume, shards, merge, check all apply).
#   runner experiments/ensemble.yaml [--jobs N] [--out DIR]
#   runner check experiments/ensemble.yaml      (validates, estimates; runs nothing)
# The vocabularies file is generated, byte for byte, by
#   runner ensemble sample --count 300 --seed 1 --include-paper --out experiments/ensemble_vocabularies.yaml
# Growing the ensemble appends vocabularies (the first K of a seed are the same for every K).
#
# Settings: those of full_grid.yaml (docs/ensemble.md §3), except
#   - logging: none (no effect on results);
#   - learning seeds: fixed by the seeds pilot before any ensemble cell was computed.
#     `runner ensemble pilot results/full_grid` (2026-12-16): Spearman's rho between the
#     rankings of V1-V6 by the learning key over seeds 0-4 and over seeds 0-9 is 0.886
#     (original), 0.771 (vertical), 0.943 (round); the rule asks rho >= 0.9 for every head, so
#     the pilot fails and the ensemble learns with 10 seeds, as the paper grid does.
name: ensemble
seed: 1
jobs: 2

grid:
  vocabularies: all
  heads: [original, vertical, round]
  grounds: [flat, up22, down22, left22, right22, up30, down30, left30, right30]

search:
  depth: 3
  hold_s: 0.75

gait: gait.yaml
vocabularies: ensemble_vocabularies.yaml

learning:
  enabled: true
  epsilon: 0.3
  alpha: 0.4
  gamma: 0.95
  lambda: 0.9
  seeds: 10
  episodes: 150
  grounds: [flat]

logging: none
