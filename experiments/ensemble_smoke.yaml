# A tiny ensemble for the two-stage Slurm test (scripts/slurm/local_slurm_test.sh runs
# scripts/slurm/ensemble.sbatch over it with K=4, INCLUDE_PAPER=0) and the shard-overhead
# measurement of docs/cluster.md: the first 4 vocabularies of seed 1 of grammar
# ensemble-grammar/1 (no paper ones) x 1 head x 3 grounds (flat and two slopes) = 12 cells,
# depth 1, one learning seed of 5 episodes, no logs.
#   runner experiments/ensemble_smoke.yaml
# The vocabularies below are, byte for byte, what
#   runner ensemble sample --count 4 --seed 1
# writes (the file ensemble.sbatch samples), inline so that this file stands alone.
name: ensemble_smoke
seed: 1
jobs: 2

grid:
  vocabularies: all
  heads: [original]
  grounds: [flat, up22, left30]

search:
  depth: 1
  hold_s: 0.75

gait: gait.yaml

learning:
  enabled: true
  seeds: 1
  episodes: 5
  grounds: [flat]

logging: none

vocabularies:
  # E0001: 6 primitives, Co 0.583 (7/12), Flx 0.000 (0), stratum F0
  - name: "E0001"
    primitives:
      - { name: "ppm00p", motors: "++-00+" }
      - { name: "pp0m0m", motors: "++0-0-" }
      - { name: "00pp0m", motors: "00++0-" }
      - { name: "00pp0p", motors: "00++0+" }
      - { name: "000000", motors: "000000" }
      - { name: "mmmmm0", motors: "-----0" }

  # E0002: 6 primitives, Co 0.509 (55/108), Flx 0.111 (1/9), stratum F1
  - name: "E0002"
    primitives:
      - { name: "00xxm0", motors: "00xx-0" }
      - { name: "ppmpmm", motors: "++-+--" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "pppmmp", motors: "+++--+" }
      - { name: "mmmmx0", motors: "----x0" }

  # E0003: 6 primitives, Co 0.574 (31/54), Flx 0.139 (5/36), stratum F2
  - name: "E0003"
    primitives:
      - { name: "pppppx", motors: "+++++x" }
      - { name: "x0000m", motors: "x0000-" }
      - { name: "0x000p", motors: "0x000+" }
      - { name: "mmpp0x", motors: "--++0x" }
      - { name: "pp00px", motors: "++00+x" }
      - { name: "000000", motors: "000000" }

  # E0004: 6 primitives, Co 0.472 (17/36), Flx 0.306 (11/36), stratum F3
  - name: "E0004"
    primitives:
      - { name: "mmxxxm", motors: "--xxx-" }
      - { name: "00mmpx", motors: "00--+x" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmxxxp", motors: "--xxx+" }
      - { name: "mmpp00", motors: "--++00" }
