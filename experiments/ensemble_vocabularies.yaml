# Vocabularies sampled from the pre-registered grammar ensemble-grammar/1
# (docs/ensemble.md, src/primitives/grammar.rs) by
#   runner ensemble sample --count 300 --seed 1 --include-paper
# The same count, seed and grammar version give this file byte for byte; do not edit it.
# Motors in the order front-left, front-right, hind-left, hind-right, bend, twist;
# - minimum, 0 mid, + maximum, x don't care. A sampled primitive's name spells its motors
# (m for -, p for +). Above each vocabulary: its Co and Flx (docs/indices.md) and its Flx
# stratum F0-F4 (docs/ensemble.md). The order of the primitives is the action numbering.
vocabularies:
  # V1: 7 primitives, Co 0.349 (22/63), Flx 0.333 (1/3), stratum F3
  - name: "V1"
    primitives:
      - { name: "stand",         motors: "000000" }
      - { name: "left_back",     motors: "+x+xx+" }
      - { name: "right_back",    motors: "x+x+x-" }
      - { name: "left_forward",  motors: "-x-xx+" }
      - { name: "right_forward", motors: "x-x-x-" }
      - { name: "roll_right",    motors: "+-+-x+" }
      - { name: "roll_left",     motors: "-+-+x-" }

  # V2: 6 primitives, Co 0.389 (7/18), Flx 0.333 (1/3), stratum F3
  - name: "V2"
    primitives:
      - { name: "stand",           motors: "000000" }
      - { name: "front_reach",     motors: "--xx-x" }
      - { name: "front_tuck",      motors: "++xx+x" }
      - { name: "hind_push",       motors: "xx++xx" }
      - { name: "back_roll_right", motors: "--++x+" }
      - { name: "back_roll_left",  motors: "--++x-" }

  # V3: 7 primitives, Co 0.619 (13/21), Flx 0.333 (1/3), stratum F3
  - name: "V3"
    primitives:
      - { name: "stand_legs",  motors: "0000xx" }
      - { name: "tuck",        motors: "++++xx" }
      - { name: "reach",       motors: "----xx" }
      - { name: "spread",      motors: "--++xx" }
      - { name: "spine_home",  motors: "xxxx00" }
      - { name: "twist_right", motors: "0000x+" }
      - { name: "twist_left",  motors: "0000x-" }

  # V4: 6 primitives, Co 0.565 (61/108), Flx 0.000 (0), stratum F0
  - name: "V4"
    primitives:
      - { name: "stand",           motors: "000000" }
      - { name: "head_off",        motors: "++++-0" }
      - { name: "roll_right",      motors: "+-+-0+" }
      - { name: "roll_left",       motors: "-+-+0-" }
      - { name: "back_roll_right", motors: "--++-+" }
      - { name: "back_roll_left",  motors: "--++--" }

  # V5: 6 primitives, Co 0.583 (7/12), Flx 0.056 (1/18), stratum F1
  - name: "V5"
    primitives:
      - { name: "stand",           motors: "000000" }
      - { name: "head_off",        motors: "++++-0" }
      - { name: "roll_right",      motors: "+-+-0+" }
      - { name: "roll_left",       motors: "-+-+0-" }
      - { name: "back_roll_right", motors: "--++x+" }
      - { name: "back_roll_left",  motors: "--++x-" }

  # V6: 7 primitives, Co 0.770 (97/126), Flx 0.119 (5/42), stratum F1
  - name: "V6"
    primitives:
      - { name: "stand",       motors: "000000" }
      - { name: "tuck",        motors: "++++0x" }
      - { name: "reach",       motors: "----0x" }
      - { name: "nose_up",     motors: "0000-x" }
      - { name: "twist_right", motors: "00000+" }
      - { name: "twist_left",  motors: "00000-" }
      - { name: "spread",      motors: "--++xx" }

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

  # E0005: 6 primitives, Co 0.269 (29/108), Flx 0.417 (5/12), stratum F4
  - name: "E0005"
    primitives:
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "mpxppm", motors: "-+x++-" }
      - { name: "ppxxpx", motors: "++xx+x" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "pmpxpp", motors: "+-+x++" }

  # E0006: 7 primitives, Co 0.627 (79/126), Flx 0.000 (0), stratum F0
  - name: "E0006"
    primitives:
      - { name: "00mmm0", motors: "00---0" }
      - { name: "000000", motors: "000000" }
      - { name: "ppmmpp", motors: "++--++" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "ppmmpm", motors: "++--+-" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "mm00m0", motors: "--00-0" }

  # E0007: 7 primitives, Co 0.540 (34/63), Flx 0.048 (1/21), stratum F1
  - name: "E0007"
    primitives:
      - { name: "00xxp0", motors: "00xx+0" }
      - { name: "pp0m0m", motors: "++0-0-" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "000000", motors: "000000" }
      - { name: "00mmm0", motors: "00---0" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "ppm00p", motors: "++-00+" }

  # E0008: 7 primitives, Co 0.333 (1/3), Flx 0.190 (4/21), stratum F2
  - name: "E0008"
    primitives:
      - { name: "mm0mmm", motors: "--0---" }
      - { name: "x0x0xp", motors: "x0x0x+" }
      - { name: "000000", motors: "000000" }
      - { name: "0x0xxm", motors: "0x0xx-" }
      - { name: "mmm0mp", motors: "---0-+" }
      - { name: "mxmp0p", motors: "-x-+0+" }
      - { name: "xmpm0m", motors: "x-+-0-" }

  # E0009: 7 primitives, Co 0.373 (47/126), Flx 0.333 (1/3), stratum F3
  - name: "E0009"
    primitives:
      - { name: "xxxxm0", motors: "xxxx-0" }
      - { name: "mmpppx", motors: "--+++x" }
      - { name: "mpmxxm", motors: "-+-xx-" }
      - { name: "pmxmxp", motors: "+-x-x+" }
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "0000mx", motors: "0000-x" }
      - { name: "00xx00", motors: "00xx00" }

  # E0010: 7 primitives, Co 0.333 (1/3), Flx 0.500 (1/2), stratum F4
  - name: "E0010"
    primitives:
      - { name: "px000m", motors: "+x000-" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "xp000p", motors: "x+000+" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "xxmmx0", motors: "xx--x0" }

  # E0011: 6 primitives, Co 0.361 (13/36), Flx 0.000 (0), stratum F0
  - name: "E0011"
    primitives:
      - { name: "p0pppp", motors: "+0++++" }
      - { name: "0ppppm", motors: "0++++-" }
      - { name: "000000", motors: "000000" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "pp0mmp", motors: "++0--+" }
      - { name: "ppm0mm", motors: "++-0--" }

  # E0012: 6 primitives, Co 0.491 (53/108), Flx 0.056 (1/18), stratum F1
  - name: "E0012"
    primitives:
      - { name: "m00000", motors: "-00000" }
      - { name: "mmppmm", motors: "--++--" }
      - { name: "0m0000", motors: "0-0000" }
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mmppmp", motors: "--++-+" }

  # E0013: 6 primitives, Co 0.417 (5/12), Flx 0.250 (1/4), stratum F2
  - name: "E0013"
    primitives:
      - { name: "xmpppm", motors: "x-+++-" }
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "ppppx0", motors: "++++x0" }
      - { name: "mxpppp", motors: "-x++++" }
      - { name: "00000x", motors: "00000x" }

  # E0014: 6 primitives, Co 0.352 (19/54), Flx 0.333 (1/3), stratum F3
  - name: "E0014"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "pp0xpm", motors: "++0x+-" }
      - { name: "mm00px", motors: "--00+x" }
      - { name: "ppx0pp", motors: "++x0++" }
      - { name: "xx00xx", motors: "xx00xx" }

  # E0015: 6 primitives, Co 0.278 (5/18), Flx 0.444 (4/9), stratum F4
  - name: "E0015"
    primitives:
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "ppxxpm", motors: "++xx+-" }
      - { name: "ppxxpp", motors: "++xx++" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mm00xx", motors: "--00xx" }
      - { name: "xxxxpx", motors: "xxxx+x" }

  # E0016: 7 primitives, Co 0.635 (40/63), Flx 0.000 (0), stratum F0
  - name: "E0016"
    primitives:
      - { name: "pppp00", motors: "++++00" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "pm00pp", motors: "+-00++" }
      - { name: "000000", motors: "000000" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "mp00pm", motors: "-+00+-" }
      - { name: "ppppp0", motors: "+++++0" }

  # E0017: 7 primitives, Co 0.532 (67/126), Flx 0.024 (1/42), stratum F1
  - name: "E0017"
    primitives:
      - { name: "m000mp", motors: "-000-+" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "mm0m00", motors: "--0-00" }
      - { name: "mmm000", motors: "---000" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "0m00mm", motors: "0-00--" }
      - { name: "0000x0", motors: "0000x0" }

  # E0018: 7 primitives, Co 0.429 (3/7), Flx 0.238 (5/21), stratum F2
  - name: "E0018"
    primitives:
      - { name: "pm0mxp", motors: "+-0-x+" }
      - { name: "p0p0m0", motors: "+0+0-0" }
      - { name: "0p0pm0", motors: "0+0+-0" }
      - { name: "mpm0xm", motors: "-+-0x-" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "ppxx00", motors: "++xx00" }

  # E0019: 7 primitives, Co 0.397 (25/63), Flx 0.357 (5/14), stratum F3
  - name: "E0019"
    primitives:
      - { name: "mmmmmx", motors: "-----x" }
      - { name: "ppx0xm", motors: "++x0x-" }
      - { name: "00ppmx", motors: "00++-x" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "pp0xxp", motors: "++0xx+" }
      - { name: "00mmx0", motors: "00--x0" }
      - { name: "xxxxx0", motors: "xxxxx0" }

  # E0020: 7 primitives, Co 0.317 (20/63), Flx 0.452 (19/42), stratum F4
  - name: "E0020"
    primitives:
      - { name: "mxmxxm", motors: "-x-xx-" }
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "pp00xx", motors: "++00xx" }
      - { name: "xmxmxp", motors: "x-x-x+" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mmxxpx", motors: "--xx+x" }
      - { name: "xxmmx0", motors: "xx--x0" }

  # E0021: 6 primitives, Co 0.426 (23/54), Flx 0.000 (0), stratum F0
  - name: "E0021"
    primitives:
      - { name: "00m0pm", motors: "00-0+-" }
      - { name: "0pppmm", motors: "0+++--" }
      - { name: "p0ppmp", motors: "+0++-+" }
      - { name: "000000", motors: "000000" }
      - { name: "000mpp", motors: "000-++" }
      - { name: "mmmm00", motors: "----00" }

  # E0022: 6 primitives, Co 0.537 (29/54), Flx 0.056 (1/18), stratum F1
  - name: "E0022"
    primitives:
      - { name: "0000m0", motors: "0000-0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mm00px", motors: "--00+x" }
      - { name: "0pmmpm", motors: "0+--+-" }
      - { name: "p0mmpp", motors: "+0--++" }
      - { name: "pp0000", motors: "++0000" }

  # E0023: 6 primitives, Co 0.370 (10/27), Flx 0.250 (1/4), stratum F2
  - name: "E0023"
    primitives:
      - { name: "px00pp", motors: "+x00++" }
      - { name: "00pppx", motors: "00+++x" }
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "xp00pm", motors: "x+00+-" }
      - { name: "xxmmm0", motors: "xx---0" }
      - { name: "00xx00", motors: "00xx00" }

  # E0024: 6 primitives, Co 0.343 (37/108), Flx 0.361 (13/36), stratum F3
  - name: "E0024"
    primitives:
      - { name: "mpmxxm", motors: "-+-xx-" }
      - { name: "mmppx0", motors: "--++x0" }
      - { name: "xxpppx", motors: "xx+++x" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "pmxmxp", motors: "+-x-x+" }

  # E0025: 6 primitives, Co 0.333 (1/3), Flx 0.444 (4/9), stratum F4
  - name: "E0025"
    primitives:
      - { name: "xxpppm", motors: "xx+++-" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "xxpppp", motors: "xx++++" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "xx0000", motors: "xx0000" }

  # E0026: 7 primitives, Co 0.556 (5/9), Flx 0.000 (0), stratum F0
  - name: "E0026"
    primitives:
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "pmp0mm", motors: "+-+0--" }
      - { name: "0000mm", motors: "0000--" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "0000mp", motors: "0000-+" }
      - { name: "000000", motors: "000000" }
      - { name: "mp0pmp", motors: "-+0+-+" }

  # E0027: 7 primitives, Co 0.444 (4/9), Flx 0.119 (5/42), stratum F1
  - name: "E0027"
    primitives:
      - { name: "m000pm", motors: "-000+-" }
      - { name: "0m00pp", motors: "0-00++" }
      - { name: "0x0mmx", motors: "0x0--x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "x0m0mx", motors: "x0-0-x" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "ppppp0", motors: "+++++0" }

  # E0028: 7 primitives, Co 0.413 (26/63), Flx 0.238 (5/21), stratum F2
  - name: "E0028"
    primitives:
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "ppxpmp", motors: "++x+-+" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "pppxmm", motors: "+++x--" }
      - { name: "mmppm0", motors: "--++-0" }

  # E0029: 7 primitives, Co 0.429 (3/7), Flx 0.286 (2/7), stratum F3
  - name: "E0029"
    primitives:
      - { name: "pxpmxm", motors: "+x+-x-" }
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "xpmpxp", motors: "x+-+x+" }
      - { name: "mmxxm0", motors: "--xx-0" }

  # E0030: 7 primitives, Co 0.381 (8/21), Flx 0.452 (19/42), stratum F4
  - name: "E0030"
    primitives:
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "ppppmx", motors: "++++-x" }
      - { name: "xxmmpx", motors: "xx--+x" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "ppxxxp", motors: "++xxx+" }
      - { name: "ppxxxm", motors: "++xxx-" }

  # E0031: 6 primitives, Co 0.639 (23/36), Flx 0.000 (0), stratum F0
  - name: "E0031"
    primitives:
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "p0000p", motors: "+0000+" }
      - { name: "000000", motors: "000000" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "0p000m", motors: "0+000-" }

  # E0032: 6 primitives, Co 0.509 (55/108), Flx 0.028 (1/36), stratum F1
  - name: "E0032"
    primitives:
      - { name: "ppmmmx", motors: "++---x" }
      - { name: "00p0pm", motors: "00+0+-" }
      - { name: "000ppp", motors: "000+++" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "000000", motors: "000000" }

  # E0033: 6 primitives, Co 0.537 (29/54), Flx 0.139 (5/36), stratum F2
  - name: "E0033"
    primitives:
      - { name: "00000x", motors: "00000x" }
      - { name: "0pxpm0", motors: "0+x+-0" }
      - { name: "000000", motors: "000000" }
      - { name: "mx000m", motors: "-x000-" }
      - { name: "xm000p", motors: "x-000+" }
      - { name: "p0pxm0", motors: "+0+x-0" }

  # E0034: 6 primitives, Co 0.398 (43/108), Flx 0.361 (13/36), stratum F3
  - name: "E0034"
    primitives:
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "xpmmxm", motors: "x+--x-" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "pxmmxp", motors: "+x--x+" }

  # E0035: 6 primitives, Co 0.343 (37/108), Flx 0.444 (4/9), stratum F4
  - name: "E0035"
    primitives:
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "ppmmxx", motors: "++--xx" }
      - { name: "xxxxpm", motors: "xxxx+-" }
      - { name: "xx00xx", motors: "xx00xx" }

  # E0036: 7 primitives, Co 0.556 (5/9), Flx 0.000 (0), stratum F0
  - name: "E0036"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "000m0m", motors: "000-0-" }
      - { name: "0p0mm0", motors: "0+0--0" }
      - { name: "00m00p", motors: "00-00+" }
      - { name: "p0m0m0", motors: "+0-0-0" }
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "mmmmp0", motors: "----+0" }

  # E0037: 7 primitives, Co 0.508 (32/63), Flx 0.095 (2/21), stratum F1
  - name: "E0037"
    primitives:
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "m0mmpm", motors: "-0--+-" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "mm00x0", motors: "--00x0" }
      - { name: "0mmmpp", motors: "0---++" }

  # E0038: 7 primitives, Co 0.532 (67/126), Flx 0.238 (5/21), stratum F2
  - name: "E0038"
    primitives:
      - { name: "pppp0p", motors: "++++0+" }
      - { name: "00xxmx", motors: "00xx-x" }
      - { name: "mm00xx", motors: "--00xx" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "00xxp0", motors: "00xx+0" }
      - { name: "pppp0m", motors: "++++0-" }
      - { name: "00mmm0", motors: "00---0" }

  # E0039: 7 primitives, Co 0.452 (19/42), Flx 0.262 (11/42), stratum F3
  - name: "E0039"
    primitives:
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "mm0mxm", motors: "--0-x-" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "mmm0xp", motors: "---0x+" }
      - { name: "00000x", motors: "00000x" }
      - { name: "00xxxm", motors: "00xxx-" }
      - { name: "00xxxp", motors: "00xxx+" }

  # E0040: 7 primitives, Co 0.389 (7/18), Flx 0.452 (19/42), stratum F4
  - name: "E0040"
    primitives:
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "ppxxx0", motors: "++xxx0" }
      - { name: "000000", motors: "000000" }
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "ppxxmx", motors: "++xx-x" }
      - { name: "00mmx0", motors: "00--x0" }
      - { name: "xxxxxp", motors: "xxxxx+" }

  # E0041: 6 primitives, Co 0.602 (65/108), Flx 0.000 (0), stratum F0
  - name: "E0041"
    primitives:
      - { name: "pp0m0m", motors: "++0-0-" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "ppm00p", motors: "++-00+" }
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "000000", motors: "000000" }

  # E0042: 6 primitives, Co 0.444 (4/9), Flx 0.056 (1/18), stratum F1
  - name: "E0042"
    primitives:
      - { name: "00pmm0", motors: "00+--0" }
      - { name: "m000mp", motors: "-000-+" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "00mpm0", motors: "00-+-0" }
      - { name: "0m00mm", motors: "0-00--" }
      - { name: "ppmm0x", motors: "++--0x" }

  # E0043: 6 primitives, Co 0.481 (13/27), Flx 0.222 (2/9), stratum F2
  - name: "E0043"
    primitives:
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "mmmmpx", motors: "----+x" }
      - { name: "xx00m0", motors: "xx00-0" }
      - { name: "mmpp0p", motors: "--++0+" }
      - { name: "mmpp0m", motors: "--++0-" }
      - { name: "00xx00", motors: "00xx00" }

  # E0044: 6 primitives, Co 0.370 (10/27), Flx 0.306 (11/36), stratum F3
  - name: "E0044"
    primitives:
      - { name: "ppxxpx", motors: "++xx+x" }
      - { name: "000000", motors: "000000" }
      - { name: "00pppx", motors: "00+++x" }
      - { name: "ppp0xm", motors: "+++0x-" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "pp0pxp", motors: "++0+x+" }

  # E0045: 6 primitives, Co 0.417 (5/12), Flx 0.417 (5/12), stratum F4
  - name: "E0045"
    primitives:
      - { name: "xxxx0m", motors: "xxxx0-" }
      - { name: "00xxm0", motors: "00xx-0" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "mmmmx0", motors: "----x0" }
      - { name: "xxxx0p", motors: "xxxx0+" }
      - { name: "ppxx00", motors: "++xx00" }

  # E0046: 7 primitives, Co 0.413 (26/63), Flx 0.000 (0), stratum F0
  - name: "E0046"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "mpmm00", motors: "-+--00" }
      - { name: "m000mm", motors: "-000--" }
      - { name: "mp0p0p", motors: "-+0+0+" }
      - { name: "pmp00m", motors: "+-+00-" }
      - { name: "0m00mp", motors: "0-00-+" }
      - { name: "pmmm00", motors: "+---00" }

  # E0047: 7 primitives, Co 0.683 (43/63), Flx 0.024 (1/42), stratum F1
  - name: "E0047"
    primitives:
      - { name: "00pp00", motors: "00++00" }
      - { name: "00000x", motors: "00000x" }
      - { name: "0m0mpm", motors: "0-0-+-" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "m0m0pp", motors: "-0-0++" }
      - { name: "pppp00", motors: "++++00" }

  # E0048: 7 primitives, Co 0.349 (22/63), Flx 0.167 (1/6), stratum F2
  - name: "E0048"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xp00pm", motors: "x+00+-" }
      - { name: "00xm0m", motors: "00x-0-" }
      - { name: "00mx0p", motors: "00-x0+" }
      - { name: "px00pp", motors: "+x00++" }
      - { name: "mmmpxm", motors: "---+x-" }
      - { name: "mmpmxp", motors: "--+-x+" }

  # E0049: 7 primitives, Co 0.389 (7/18), Flx 0.262 (11/42), stratum F3
  - name: "E0049"
    primitives:
      - { name: "xxxxm0", motors: "xxxx-0" }
      - { name: "p0m0mm", motors: "+0-0--" }
      - { name: "0p0mmp", motors: "0+0--+" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "00mmpx", motors: "00--+x" }

  # E0050: 7 primitives, Co 0.286 (2/7), Flx 0.476 (10/21), stratum F4
  - name: "E0050"
    primitives:
      - { name: "mm0xxm", motors: "--0xx-" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "mmx0xp", motors: "--x0x+" }
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "00ppmx", motors: "00++-x" }

  # E0051: 6 primitives, Co 0.556 (5/9), Flx 0.000 (0), stratum F0
  - name: "E0051"
    primitives:
      - { name: "pp0000", motors: "++0000" }
      - { name: "mpmmmm", motors: "-+----" }
      - { name: "pmmmmp", motors: "+----+" }
      - { name: "000000", motors: "000000" }
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "mmmmp0", motors: "----+0" }

  # E0052: 6 primitives, Co 0.472 (17/36), Flx 0.111 (1/9), stratum F1
  - name: "E0052"
    primitives:
      - { name: "0p0mxp", motors: "0+0-x+" }
      - { name: "p0m0xm", motors: "+0-0x-" }
      - { name: "ppmmpx", motors: "++--+x" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "00000x", motors: "00000x" }

  # E0053: 6 primitives, Co 0.463 (25/54), Flx 0.167 (1/6), stratum F2
  - name: "E0053"
    primitives:
      - { name: "00pppx", motors: "00+++x" }
      - { name: "0mxmmm", motors: "0-x---" }
      - { name: "000000", motors: "000000" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "m0mxmp", motors: "-0-x-+" }
      - { name: "xxmmpx", motors: "xx--+x" }

  # E0054: 6 primitives, Co 0.324 (35/108), Flx 0.333 (1/3), stratum F3
  - name: "E0054"
    primitives:
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "xxxxp0", motors: "xxxx+0" }
      - { name: "0pxpmm", motors: "0+x+--" }
      - { name: "p0pxmp", motors: "+0+x-+" }
      - { name: "0000mx", motors: "0000-x" }
      - { name: "00xx00", motors: "00xx00" }

  # E0055: 6 primitives, Co 0.333 (1/3), Flx 0.472 (17/36), stratum F4
  - name: "E0055"
    primitives:
      - { name: "xxxxpm", motors: "xxxx+-" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "mm00xx", motors: "--00xx" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "00pp00", motors: "00++00" }

  # E0056: 7 primitives, Co 0.619 (13/21), Flx 0.000 (0), stratum F0
  - name: "E0056"
    primitives:
      - { name: "pp0000", motors: "++0000" }
      - { name: "mmpm0m", motors: "--+-0-" }
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "mmmp0p", motors: "---+0+" }
      - { name: "000000", motors: "000000" }
      - { name: "pp00p0", motors: "++00+0" }

  # E0057: 7 primitives, Co 0.468 (59/126), Flx 0.071 (1/14), stratum F1
  - name: "E0057"
    primitives:
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "0p0000", motors: "0+0000" }
      - { name: "p00000", motors: "+00000" }
      - { name: "00000x", motors: "00000x" }
      - { name: "p0mmmm", motors: "+0----" }
      - { name: "0pmmmp", motors: "0+---+" }
      - { name: "pp00p0", motors: "++00+0" }

  # E0058: 7 primitives, Co 0.484 (61/126), Flx 0.190 (4/21), stratum F2
  - name: "E0058"
    primitives:
      - { name: "xx000x", motors: "xx000x" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "pppmpp", motors: "+++-++" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "ppmppm", motors: "++-++-" }
      - { name: "mmmmm0", motors: "-----0" }

  # E0059: 7 primitives, Co 0.413 (26/63), Flx 0.310 (13/42), stratum F3
  - name: "E0059"
    primitives:
      - { name: "pppp0x", motors: "++++0x" }
      - { name: "00xxm0", motors: "00xx-0" }
      - { name: "p0m0xm", motors: "+0-0x-" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "ppxx00", motors: "++xx00" }
      - { name: "0p0mxp", motors: "0+0-x+" }
      - { name: "00xxmx", motors: "00xx-x" }

  # E0060: 7 primitives, Co 0.333 (1/3), Flx 0.500 (1/2), stratum F4
  - name: "E0060"
    primitives:
      - { name: "xxxx0p", motors: "xxxx0+" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "00xxmx", motors: "00xx-x" }
      - { name: "000000", motors: "000000" }
      - { name: "xxmmmx", motors: "xx---x" }
      - { name: "xxxx0m", motors: "xxxx0-" }
      - { name: "mmxxx0", motors: "--xxx0" }

  # E0061: 6 primitives, Co 0.454 (49/108), Flx 0.000 (0), stratum F0
  - name: "E0061"
    primitives:
      - { name: "m0mmmm", motors: "-0----" }
      - { name: "0mmmmp", motors: "0----+" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "pmpmpp", motors: "+-+-++" }
      - { name: "mpmppm", motors: "-+-++-" }
      - { name: "000000", motors: "000000" }

  # E0062: 6 primitives, Co 0.593 (16/27), Flx 0.028 (1/36), stratum F1
  - name: "E0062"
    primitives:
      - { name: "mpmmmp", motors: "-+---+" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "mmmmmx", motors: "-----x" }
      - { name: "000000", motors: "000000" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "pmmmmm", motors: "+-----" }

  # E0063: 6 primitives, Co 0.463 (25/54), Flx 0.194 (7/36), stratum F2
  - name: "E0063"
    primitives:
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "pp0m0m", motors: "++0-0-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "ppm00p", motors: "++-00+" }

  # E0064: 6 primitives, Co 0.352 (19/54), Flx 0.361 (13/36), stratum F3
  - name: "E0064"
    primitives:
      - { name: "00000x", motors: "00000x" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "mmxxmp", motors: "--xx-+" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "xxppp0", motors: "xx+++0" }
      - { name: "mmxxmm", motors: "--xx--" }

  # E0065: 6 primitives, Co 0.333 (1/3), Flx 0.472 (17/36), stratum F4
  - name: "E0065"
    primitives:
      - { name: "mmxp0m", motors: "--x+0-" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "mmpx0p", motors: "--+x0+" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "xxxxx0", motors: "xxxxx0" }

  # E0066: 7 primitives, Co 0.302 (19/63), Flx 0.000 (0), stratum F0
  - name: "E0066"
    primitives:
      - { name: "mp00mm", motors: "-+00--" }
      - { name: "mmmpmm", motors: "---+--" }
      - { name: "000000", motors: "000000" }
      - { name: "pm00mp", motors: "+-00-+" }
      - { name: "0m00mp", motors: "0-00-+" }
      - { name: "mmpmmp", motors: "--+--+" }
      - { name: "m000mm", motors: "-000--" }

  # E0067: 7 primitives, Co 0.492 (31/63), Flx 0.071 (1/14), stratum F1
  - name: "E0067"
    primitives:
      - { name: "00pmxp", motors: "00+-x+" }
      - { name: "00mpxm", motors: "00-+x-" }
      - { name: "mmmmpm", motors: "----+-" }
      - { name: "0pmp00", motors: "0+-+00" }
      - { name: "mmmmpp", motors: "----++" }
      - { name: "p0pm00", motors: "+0+-00" }
      - { name: "00000x", motors: "00000x" }

  # E0068: 7 primitives, Co 0.500 (1/2), Flx 0.167 (1/6), stratum F2
  - name: "E0068"
    primitives:
      - { name: "ppmmpx", motors: "++--+x" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "ppx00p", motors: "++x00+" }
      - { name: "00mmm0", motors: "00---0" }
      - { name: "pp0x0m", motors: "++0x0-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mm00mx", motors: "--00-x" }

  # E0069: 7 primitives, Co 0.325 (41/126), Flx 0.262 (11/42), stratum F3
  - name: "E0069"
    primitives:
      - { name: "m0mxxm", motors: "-0-xx-" }
      - { name: "0mxmxp", motors: "0-x-x+" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "ppxxmx", motors: "++xx-x" }
      - { name: "mpmppp", motors: "-+-+++" }
      - { name: "pmpmpm", motors: "+-+-+-" }
      - { name: "mm00xx", motors: "--00xx" }

  # E0070: 7 primitives, Co 0.286 (2/7), Flx 0.452 (19/42), stratum F4
  - name: "E0070"
    primitives:
      - { name: "ppxxmm", motors: "++xx--" }
      - { name: "00000x", motors: "00000x" }
      - { name: "ppxxxx", motors: "++xxxx" }
      - { name: "xxmmm0", motors: "xx---0" }
      - { name: "xxmmpx", motors: "xx--+x" }
      - { name: "ppxxmp", motors: "++xx-+" }
      - { name: "xxxxx0", motors: "xxxxx0" }

  # E0071: 6 primitives, Co 0.444 (4/9), Flx 0.000 (0), stratum F0
  - name: "E0071"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "m0mpp0", motors: "-0-++0" }
      - { name: "mmm0mm", motors: "---0--" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "0mpmp0", motors: "0-+-+0" }
      - { name: "mm0mmp", motors: "--0--+" }

  # E0072: 6 primitives, Co 0.611 (11/18), Flx 0.056 (1/18), stratum F1
  - name: "E0072"
    primitives:
      - { name: "p0m00m", motors: "+0-00-" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "0p0m0p", motors: "0+0-0+" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "mm00mx", motors: "--00-x" }

  # E0073: 6 primitives, Co 0.389 (7/18), Flx 0.222 (2/9), stratum F2
  - name: "E0073"
    primitives:
      - { name: "pxppmp", motors: "+x++-+" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xpppmm", motors: "x+++--" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "xxppp0", motors: "xx+++0" }
      - { name: "mmppm0", motors: "--++-0" }

  # E0074: 6 primitives, Co 0.389 (7/18), Flx 0.306 (11/36), stratum F3
  - name: "E0074"
    primitives:
      - { name: "xxxxp0", motors: "xxxx+0" }
      - { name: "00mpxp", motors: "00-+x+" }
      - { name: "xxmmx0", motors: "xx--x0" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "ppppp0", motors: "+++++0" }
      - { name: "00pmxm", motors: "00+-x-" }

  # E0075: 6 primitives, Co 0.287 (31/108), Flx 0.472 (17/36), stratum F4
  - name: "E0075"
    primitives:
      - { name: "mmx0xp", motors: "--x0x+" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "mm0xxm", motors: "--0xx-" }
      - { name: "pp000x", motors: "++000x" }
      - { name: "ppxxxx", motors: "++xxxx" }
      - { name: "00xxx0", motors: "00xxx0" }

  # E0076: 7 primitives, Co 0.413 (26/63), Flx 0.000 (0), stratum F0
  - name: "E0076"
    primitives:
      - { name: "p0mmm0", motors: "+0---0" }
      - { name: "pp0pmp", motors: "++0+-+" }
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "000000", motors: "000000" }
      - { name: "ppp0mm", motors: "+++0--" }
      - { name: "0pmmm0", motors: "0+---0" }
      - { name: "pp00p0", motors: "++00+0" }

  # E0077: 7 primitives, Co 0.397 (25/63), Flx 0.095 (2/21), stratum F1
  - name: "E0077"
    primitives:
      - { name: "0m0xmm", motors: "0-0x--" }
      - { name: "pxmmmp", motors: "+x---+" }
      - { name: "000000", motors: "000000" }
      - { name: "xpmmmm", motors: "x+----" }
      - { name: "m0x0mp", motors: "-0x0-+" }
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "mmppp0", motors: "--+++0" }

  # E0078: 7 primitives, Co 0.476 (10/21), Flx 0.190 (4/21), stratum F2
  - name: "E0078"
    primitives:
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "mpmmpx", motors: "-+--+x" }
      - { name: "pp000m", motors: "++000-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "pmmmpx", motors: "+---+x" }
      - { name: "pp000p", motors: "++000+" }

  # E0079: 7 primitives, Co 0.452 (19/42), Flx 0.357 (5/14), stratum F3
  - name: "E0079"
    primitives:
      - { name: "xp00xx", motors: "x+00xx" }
      - { name: "00mxxm", motors: "00-xx-" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "px00xx", motors: "+x00xx" }
      - { name: "00xmxp", motors: "00x-x+" }

  # E0080: 7 primitives, Co 0.317 (20/63), Flx 0.500 (1/2), stratum F4
  - name: "E0080"
    primitives:
      - { name: "ppmmmx", motors: "++---x" }
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "xxxxp0", motors: "xxxx+0" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "pp000x", motors: "++000x" }
      - { name: "xxxxxm", motors: "xxxxx-" }

  # E0081: 6 primitives, Co 0.454 (49/108), Flx 0.000 (0), stratum F0
  - name: "E0081"
    primitives:
      - { name: "0p00mp", motors: "0+00-+" }
      - { name: "ppp00p", motors: "+++00+" }
      - { name: "pp0p0m", motors: "++0+0-" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "000000", motors: "000000" }
      - { name: "p000mm", motors: "+000--" }

  # E0082: 6 primitives, Co 0.546 (59/108), Flx 0.056 (1/18), stratum F1
  - name: "E0082"
    primitives:
      - { name: "p0m0mm", motors: "+0-0--" }
      - { name: "pp000x", motors: "++000x" }
      - { name: "0p0mmp", motors: "0+0--+" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "pp0000", motors: "++0000" }

  # E0083: 6 primitives, Co 0.454 (49/108), Flx 0.167 (1/6), stratum F2
  - name: "E0083"
    primitives:
      - { name: "xmppmp", motors: "x-++-+" }
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "mxppmm", motors: "-x++--" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "0000p0", motors: "0000+0" }

  # E0084: 6 primitives, Co 0.343 (37/108), Flx 0.333 (1/3), stratum F3
  - name: "E0084"
    primitives:
      - { name: "mxppm0", motors: "-x++-0" }
      - { name: "mmmmmx", motors: "-----x" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "xxxxpm", motors: "xxxx+-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xmppm0", motors: "x-++-0" }

  # E0085: 6 primitives, Co 0.324 (35/108), Flx 0.444 (4/9), stratum F4
  - name: "E0085"
    primitives:
      - { name: "xxxxp0", motors: "xxxx+0" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "pxpxmp", motors: "+x+x-+" }
      - { name: "xpxpmm", motors: "x+x+--" }

  # E0086: 7 primitives, Co 0.492 (31/63), Flx 0.000 (0), stratum F0
  - name: "E0086"
    primitives:
      - { name: "p0p0pp", motors: "+0+0++" }
      - { name: "0pmppp", motors: "0+-+++" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "000000", motors: "000000" }
      - { name: "0p0ppm", motors: "0+0++-" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "p0pmpm", motors: "+0+-+-" }

  # E0087: 7 primitives, Co 0.524 (11/21), Flx 0.119 (5/42), stratum F1
  - name: "E0087"
    primitives:
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "xpmmm0", motors: "x+---0" }
      - { name: "p0p0pp", motors: "+0+0++" }
      - { name: "pxmmm0", motors: "+x---0" }
      - { name: "0p0ppm", motors: "0+0++-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmpp00", motors: "--++00" }

  # E0088: 7 primitives, Co 0.508 (32/63), Flx 0.167 (1/6), stratum F2
  - name: "E0088"
    primitives:
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "0p0mxm", motors: "0+0-x-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "mm000x", motors: "--000x" }
      - { name: "p0m0xp", motors: "+0-0x+" }
      - { name: "ppxxx0", motors: "++xxx0" }

  # E0089: 7 primitives, Co 0.476 (10/21), Flx 0.310 (13/42), stratum F3
  - name: "E0089"
    primitives:
      - { name: "00mmm0", motors: "00---0" }
      - { name: "ppppmx", motors: "++++-x" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "000000", motors: "000000" }
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "xpxpxp", motors: "x+x+x+" }
      - { name: "pxpxxm", motors: "+x+xx-" }

  # E0090: 7 primitives, Co 0.325 (41/126), Flx 0.500 (1/2), stratum F4
  - name: "E0090"
    primitives:
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "ppxxxx", motors: "++xxxx" }
      - { name: "xxppx0", motors: "xx++x0" }
      - { name: "xxxx0p", motors: "xxxx0+" }
      - { name: "xxxx0m", motors: "xxxx0-" }
      - { name: "00mm00", motors: "00--00" }

  # E0091: 6 primitives, Co 0.565 (61/108), Flx 0.000 (0), stratum F0
  - name: "E0091"
    primitives:
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "pm0mmm", motors: "+-0---" }
      - { name: "mpm0mp", motors: "-+-0-+" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "000000", motors: "000000" }

  # E0092: 6 primitives, Co 0.509 (55/108), Flx 0.028 (1/36), stratum F1
  - name: "E0092"
    primitives:
      - { name: "ppmmpx", motors: "++--+x" }
      - { name: "000000", motors: "000000" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "0m0pmp", motors: "0-0+-+" }
      - { name: "m0p0mm", motors: "-0+0--" }

  # E0093: 6 primitives, Co 0.389 (7/18), Flx 0.250 (1/4), stratum F2
  - name: "E0093"
    primitives:
      - { name: "x0mmmp", motors: "x0---+" }
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "0xmmmm", motors: "0x----" }

  # E0094: 6 primitives, Co 0.389 (7/18), Flx 0.333 (1/3), stratum F3
  - name: "E0094"
    primitives:
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "ppxxm0", motors: "++xx-0" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "pp0x0p", motors: "++0x0+" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "ppx00m", motors: "++x00-" }

  # E0095: 6 primitives, Co 0.352 (19/54), Flx 0.444 (4/9), stratum F4
  - name: "E0095"
    primitives:
      - { name: "ppxxp0", motors: "++xx+0" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxpp0p", motors: "xx++0+" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "xxpp0m", motors: "xx++0-" }

  # E0096: 7 primitives, Co 0.286 (2/7), Flx 0.000 (0), stratum F0
  - name: "E0096"
    primitives:
      - { name: "0mpmmm", motors: "0-+---" }
      - { name: "m0mpmp", motors: "-0-+-+" }
      - { name: "pppm0m", motors: "+++-0-" }
      - { name: "mpppmp", motors: "-+++-+" }
      - { name: "pmppmm", motors: "+-++--" }
      - { name: "000000", motors: "000000" }
      - { name: "ppmp0p", motors: "++-+0+" }

  # E0097: 7 primitives, Co 0.571 (4/7), Flx 0.024 (1/42), stratum F1
  - name: "E0097"
    primitives:
      - { name: "mmmp0m", motors: "---+0-" }
      - { name: "mm00mx", motors: "--00-x" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "000000", motors: "000000" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "mmpm0p", motors: "--+-0+" }

  # E0098: 7 primitives, Co 0.516 (65/126), Flx 0.238 (5/21), stratum F2
  - name: "E0098"
    primitives:
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "mmmmpx", motors: "----+x" }
      - { name: "mmmmmp", motors: "-----+" }
      - { name: "mmmmmm", motors: "------" }
      - { name: "00pppx", motors: "00+++x" }
      - { name: "000000", motors: "000000" }

  # E0099: 7 primitives, Co 0.365 (23/63), Flx 0.310 (13/42), stratum F3
  - name: "E0099"
    primitives:
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "mmxx0m", motors: "--xx0-" }
      - { name: "000000", motors: "000000" }
      - { name: "mmxx0p", motors: "--xx0+" }
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "pxpxmp", motors: "+x+x-+" }
      - { name: "xpxpmm", motors: "x+x+--" }

  # E0100: 7 primitives, Co 0.341 (43/126), Flx 0.381 (8/21), stratum F4
  - name: "E0100"
    primitives:
      - { name: "xxmmxx", motors: "xx--xx" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "0m0pmp", motors: "0-0+-+" }
      - { name: "m0p0mm", motors: "-0+0--" }

  # E0101: 6 primitives, Co 0.657 (71/108), Flx 0.000 (0), stratum F0
  - name: "E0101"
    primitives:
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "mmmmpp", motors: "----++" }
      - { name: "000000", motors: "000000" }
      - { name: "mmmmpm", motors: "----+-" }

  # E0102: 6 primitives, Co 0.574 (31/54), Flx 0.056 (1/18), stratum F1
  - name: "E0102"
    primitives:
      - { name: "00000x", motors: "00000x" }
      - { name: "ppmmpp", motors: "++--++" }
      - { name: "ppmmpm", motors: "++--+-" }
      - { name: "mmmm0x", motors: "----0x" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "mm00p0", motors: "--00+0" }

  # E0103: 6 primitives, Co 0.389 (7/18), Flx 0.139 (5/36), stratum F2
  - name: "E0103"
    primitives:
      - { name: "00pmx0", motors: "00+-x0" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "pp0pmm", motors: "++0+--" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "ppp0mp", motors: "+++0-+" }
      - { name: "00mpx0", motors: "00-+x0" }

  # E0104: 6 primitives, Co 0.454 (49/108), Flx 0.361 (13/36), stratum F3
  - name: "E0104"
    primitives:
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "0pxpxm", motors: "0+x+x-" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "000000", motors: "000000" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "p0pxxp", motors: "+0+xx+" }

  # E0105: 6 primitives, Co 0.407 (11/27), Flx 0.417 (5/12), stratum F4
  - name: "E0105"
    primitives:
      - { name: "x000xm", motors: "x000x-" }
      - { name: "pppppx", motors: "+++++x" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "000000", motors: "000000" }
      - { name: "0x00xp", motors: "0x00x+" }
      - { name: "xxxx0x", motors: "xxxx0x" }

  # E0106: 7 primitives, Co 0.635 (40/63), Flx 0.000 (0), stratum F0
  - name: "E0106"
    primitives:
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "000000", motors: "000000" }
      - { name: "mmpm00", motors: "--+-00" }
      - { name: "mmmp00", motors: "---+00" }
      - { name: "m0m00m", motors: "-0-00-" }
      - { name: "0m0m0p", motors: "0-0-0+" }
      - { name: "mmmmm0", motors: "-----0" }

  # E0107: 7 primitives, Co 0.365 (23/63), Flx 0.071 (1/14), stratum F1
  - name: "E0107"
    primitives:
      - { name: "mmmpmp", motors: "---+-+" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "00p0p0", motors: "00+0+0" }
      - { name: "000pp0", motors: "000++0" }
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "mmpmmm", motors: "--+---" }

  # E0108: 7 primitives, Co 0.476 (10/21), Flx 0.238 (5/21), stratum F2
  - name: "E0108"
    primitives:
      - { name: "mmpppx", motors: "--+++x" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "00mmpx", motors: "00--+x" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "ppxm0m", motors: "++x-0-" }
      - { name: "ppmx0p", motors: "++-x0+" }
      - { name: "xx0000", motors: "xx0000" }

  # E0109: 7 primitives, Co 0.389 (7/18), Flx 0.333 (1/3), stratum F3
  - name: "E0109"
    primitives:
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "xmppxm", motors: "x-++x-" }
      - { name: "ppmmpx", motors: "++--+x" }
      - { name: "mmmmmx", motors: "-----x" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "mxppxp", motors: "-x++x+" }
      - { name: "0000xx", motors: "0000xx" }

  # E0110: 7 primitives, Co 0.302 (19/63), Flx 0.476 (10/21), stratum F4
  - name: "E0110"
    primitives:
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "xmxm0p", motors: "x-x-0+" }
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "xxmmxx", motors: "xx--xx" }
      - { name: "mxmx0m", motors: "-x-x0-" }

  # E0111: 6 primitives, Co 0.630 (17/27), Flx 0.000 (0), stratum F0
  - name: "E0111"
    primitives:
      - { name: "ppmp0m", motors: "++-+0-" }
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "pppm0p", motors: "+++-0+" }
      - { name: "000000", motors: "000000" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "ppppp0", motors: "+++++0" }

  # E0112: 6 primitives, Co 0.491 (53/108), Flx 0.111 (1/9), stratum F1
  - name: "E0112"
    primitives:
      - { name: "mm00mx", motors: "--00-x" }
      - { name: "mmpppx", motors: "--+++x" }
      - { name: "000000", motors: "000000" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "mpmx0p", motors: "-+-x0+" }
      - { name: "pmxm0m", motors: "+-x-0-" }

  # E0113: 6 primitives, Co 0.417 (5/12), Flx 0.139 (5/36), stratum F2
  - name: "E0113"
    primitives:
      - { name: "00mmm0", motors: "00---0" }
      - { name: "mpm0mp", motors: "-+-0-+" }
      - { name: "pp00x0", motors: "++00x0" }
      - { name: "pm0mmm", motors: "+-0---" }
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "xx0000", motors: "xx0000" }

  # E0114: 6 primitives, Co 0.472 (17/36), Flx 0.306 (11/36), stratum F3
  - name: "E0114"
    primitives:
      - { name: "00xm0m", motors: "00x-0-" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "00mx0p", motors: "00-x0+" }
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "mmmm0x", motors: "----0x" }

  # E0115: 6 primitives, Co 0.324 (35/108), Flx 0.472 (17/36), stratum F4
  - name: "E0115"
    primitives:
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "mxmpxm", motors: "-x-+x-" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "000000", motors: "000000" }
      - { name: "xmpmxp", motors: "x-+-x+" }
      - { name: "xxxxpx", motors: "xxxx+x" }

  # E0116: 7 primitives, Co 0.587 (37/63), Flx 0.000 (0), stratum F0
  - name: "E0116"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "00m0mm", motors: "00-0--" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "000mmp", motors: "000--+" }
      - { name: "0000p0", motors: "0000+0" }

  # E0117: 7 primitives, Co 0.643 (9/14), Flx 0.048 (1/21), stratum F1
  - name: "E0117"
    primitives:
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "0p0ppm", motors: "0+0++-" }
      - { name: "p0p0pp", motors: "+0+0++" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "0000m0", motors: "0000-0" }

  # E0118: 7 primitives, Co 0.460 (29/63), Flx 0.214 (3/14), stratum F2
  - name: "E0118"
    primitives:
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "mpmppm", motors: "-+-++-" }
      - { name: "ppxxp0", motors: "++xx+0" }
      - { name: "pmpmpp", motors: "+-+-++" }

  # E0119: 7 primitives, Co 0.492 (31/63), Flx 0.310 (13/42), stratum F3
  - name: "E0119"
    primitives:
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "mmmm0p", motors: "----0+" }
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "mmmm0m", motors: "----0-" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "pp00p0", motors: "++00+0" }

  # E0120: 7 primitives, Co 0.310 (13/42), Flx 0.500 (1/2), stratum F4
  - name: "E0120"
    primitives:
      - { name: "mmxxxm", motors: "--xxx-" }
      - { name: "xmxmxx", motors: "x-x-xx" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "mmxxxp", motors: "--xxx+" }
      - { name: "mxmxxx", motors: "-x-xxx" }
      - { name: "ppxx00", motors: "++xx00" }

  # E0121: 6 primitives, Co 0.620 (67/108), Flx 0.000 (0), stratum F0
  - name: "E0121"
    primitives:
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "mmmmmp", motors: "-----+" }
      - { name: "00mmpm", motors: "00--+-" }
      - { name: "000000", motors: "000000" }
      - { name: "00mmpp", motors: "00--++" }
      - { name: "mmmmmm", motors: "------" }

  # E0122: 6 primitives, Co 0.685 (37/54), Flx 0.028 (1/36), stratum F1
  - name: "E0122"
    primitives:
      - { name: "mmppmm", motors: "--++--" }
      - { name: "mmppmp", motors: "--++-+" }
      - { name: "000000", motors: "000000" }
      - { name: "pppp0x", motors: "++++0x" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "mm0000", motors: "--0000" }

  # E0123: 6 primitives, Co 0.398 (43/108), Flx 0.167 (1/6), stratum F2
  - name: "E0123"
    primitives:
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "pm0mpm", motors: "+-0-+-" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "000000", motors: "000000" }
      - { name: "mpm0pp", motors: "-+-0++" }
      - { name: "mmmmpx", motors: "----+x" }

  # E0124: 6 primitives, Co 0.398 (43/108), Flx 0.333 (1/3), stratum F3
  - name: "E0124"
    primitives:
      - { name: "00pp00", motors: "00++00" }
      - { name: "xmxmpm", motors: "x-x-+-" }
      - { name: "mmxxp0", motors: "--xx+0" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "mxmxpp", motors: "-x-x++" }
      - { name: "0000xx", motors: "0000xx" }

  # E0125: 6 primitives, Co 0.333 (1/3), Flx 0.444 (4/9), stratum F4
  - name: "E0125"
    primitives:
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "00ppx0", motors: "00++x0" }
      - { name: "ppxxx0", motors: "++xxx0" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "p0pxxp", motors: "+0+xx+" }
      - { name: "0pxpxm", motors: "0+x+x-" }

  # E0126: 7 primitives, Co 0.540 (34/63), Flx 0.000 (0), stratum F0
  - name: "E0126"
    primitives:
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "pp0pp0", motors: "++0++0" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "ppp0p0", motors: "+++0+0" }
      - { name: "00pppm", motors: "00+++-" }
      - { name: "000000", motors: "000000" }
      - { name: "00pppp", motors: "00++++" }

  # E0127: 7 primitives, Co 0.421 (53/126), Flx 0.024 (1/42), stratum F1
  - name: "E0127"
    primitives:
      - { name: "00000x", motors: "00000x" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "pp0pmp", motors: "++0+-+" }
      - { name: "m0ppm0", motors: "-0++-0" }
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "0mppm0", motors: "0-++-0" }
      - { name: "ppp0mm", motors: "+++0--" }

  # E0128: 7 primitives, Co 0.444 (4/9), Flx 0.167 (1/6), stratum F2
  - name: "E0128"
    primitives:
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "pp0m0p", motors: "++0-0+" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "xx00px", motors: "xx00+x" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "ppm00m", motors: "++-00-" }
      - { name: "00000x", motors: "00000x" }

  # E0129: 7 primitives, Co 0.444 (4/9), Flx 0.262 (11/42), stratum F3
  - name: "E0129"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "ppmmxx", motors: "++--xx" }
      - { name: "xxpppp", motors: "xx++++" }
      - { name: "xxpppm", motors: "xx+++-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "m0x0mx", motors: "-0x0-x" }
      - { name: "0m0xmx", motors: "0-0x-x" }

  # E0130: 7 primitives, Co 0.254 (16/63), Flx 0.476 (10/21), stratum F4
  - name: "E0130"
    primitives:
      - { name: "xx0000", motors: "xx0000" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "ppxxmm", motors: "++xx--" }
      - { name: "ppxxmp", motors: "++xx-+" }
      - { name: "ppxxxx", motors: "++xxxx" }
      - { name: "xxxxm0", motors: "xxxx-0" }
      - { name: "ppxxmx", motors: "++xx-x" }

  # E0131: 6 primitives, Co 0.528 (19/36), Flx 0.000 (0), stratum F0
  - name: "E0131"
    primitives:
      - { name: "mp0pp0", motors: "-+0++0" }
      - { name: "pmp0p0", motors: "+-+0+0" }
      - { name: "pp00pp", motors: "++00++" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "pp00pm", motors: "++00+-" }
      - { name: "000000", motors: "000000" }

  # E0132: 6 primitives, Co 0.556 (5/9), Flx 0.083 (1/12), stratum F1
  - name: "E0132"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "000000", motors: "000000" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "0pmpmm", motors: "0+-+--" }
      - { name: "p0pmmp", motors: "+0+--+" }
      - { name: "pp00xx", motors: "++00xx" }

  # E0133: 6 primitives, Co 0.509 (55/108), Flx 0.250 (1/4), stratum F2
  - name: "E0133"
    primitives:
      - { name: "xpppxp", motors: "x+++x+" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "0000mx", motors: "0000-x" }
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "pxppxm", motors: "+x++x-" }
      - { name: "mmmm00", motors: "----00" }

  # E0134: 6 primitives, Co 0.389 (7/18), Flx 0.361 (13/36), stratum F3
  - name: "E0134"
    primitives:
      - { name: "mmx0pm", motors: "--x0+-" }
      - { name: "mm0xpp", motors: "--0x++" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "00xx0x", motors: "00xx0x" }

  # E0135: 6 primitives, Co 0.315 (17/54), Flx 0.389 (7/18), stratum F4
  - name: "E0135"
    primitives:
      - { name: "pxp0xm", motors: "+x+0x-" }
      - { name: "mm00px", motors: "--00+x" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "xp0pxp", motors: "x+0+x+" }
      - { name: "xxmmmx", motors: "xx---x" }
      - { name: "00xx0x", motors: "00xx0x" }

  # E0136: 7 primitives, Co 0.381 (8/21), Flx 0.000 (0), stratum F0
  - name: "E0136"
    primitives:
      - { name: "mpmmpm", motors: "-+--+-" }
      - { name: "mmppmm", motors: "--++--" }
      - { name: "000m0p", motors: "000-0+" }
      - { name: "000000", motors: "000000" }
      - { name: "00m00m", motors: "00-00-" }
      - { name: "mmppmp", motors: "--++-+" }
      - { name: "pmmmpp", motors: "+---++" }

  # E0137: 7 primitives, Co 0.254 (16/63), Flx 0.048 (1/21), stratum F1
  - name: "E0137"
    primitives:
      - { name: "mm0m0m", motors: "--0-0-" }
      - { name: "p0pmmp", motors: "+0+--+" }
      - { name: "0pmpmm", motors: "0+-+--" }
      - { name: "mp00pm", motors: "-+00+-" }
      - { name: "pm00pp", motors: "+-00++" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mmm00p", motors: "---00+" }

  # E0138: 7 primitives, Co 0.429 (3/7), Flx 0.238 (5/21), stratum F2
  - name: "E0138"
    primitives:
      - { name: "xx0000", motors: "xx0000" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "pxppxm", motors: "+x++x-" }
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "xxmmm0", motors: "xx---0" }
      - { name: "xpppxp", motors: "x+++x+" }
      - { name: "00pp00", motors: "00++00" }

  # E0139: 7 primitives, Co 0.357 (5/14), Flx 0.310 (13/42), stratum F3
  - name: "E0139"
    primitives:
      - { name: "m0x00m", motors: "-0x00-" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "0m0x0p", motors: "0-0x0+" }
      - { name: "xx00m0", motors: "xx00-0" }
      - { name: "pxp00m", motors: "+x+00-" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "xp0p0p", motors: "x+0+0+" }

  # E0140: 7 primitives, Co 0.373 (47/126), Flx 0.429 (3/7), stratum F4
  - name: "E0140"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "xxxxpm", motors: "xxxx+-" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "00mmpx", motors: "00--+x" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "mmmmpx", motors: "----+x" }

  # E0141: 6 primitives, Co 0.324 (35/108), Flx 0.000 (0), stratum F0
  - name: "E0141"
    primitives:
      - { name: "ppmppm", motors: "++-++-" }
      - { name: "pmppmp", motors: "+-++-+" }
      - { name: "000000", motors: "000000" }
      - { name: "mpppmm", motors: "-+++--" }
      - { name: "pppmpp", motors: "+++-++" }
      - { name: "mmppm0", motors: "--++-0" }

  # E0142: 6 primitives, Co 0.343 (37/108), Flx 0.111 (1/9), stratum F1
  - name: "E0142"
    primitives:
      - { name: "pxp00m", motors: "+x+00-" }
      - { name: "mmm0mm", motors: "---0--" }
      - { name: "xxppp0", motors: "xx+++0" }
      - { name: "xp0p0p", motors: "x+0+0+" }
      - { name: "mm0mmp", motors: "--0--+" }
      - { name: "000000", motors: "000000" }

  # E0143: 6 primitives, Co 0.565 (61/108), Flx 0.139 (5/36), stratum F2
  - name: "E0143"
    primitives:
      - { name: "ppmpxp", motors: "++-+x+" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "000000", motors: "000000" }
      - { name: "pppmxm", motors: "+++-x-" }
      - { name: "00pp00", motors: "00++00" }

  # E0144: 6 primitives, Co 0.435 (47/108), Flx 0.361 (13/36), stratum F3
  - name: "E0144"
    primitives:
      - { name: "00mmxx", motors: "00--xx" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxppx0", motors: "xx++x0" }
      - { name: "mxmx0m", motors: "-x-x0-" }
      - { name: "xx00px", motors: "xx00+x" }
      - { name: "xmxm0p", motors: "x-x-0+" }

  # E0145: 6 primitives, Co 0.361 (13/36), Flx 0.417 (5/12), stratum F4
  - name: "E0145"
    primitives:
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "00pppx", motors: "00+++x" }
      - { name: "pp00mx", motors: "++00-x" }
      - { name: "00ppmx", motors: "00++-x" }
      - { name: "xx0000", motors: "xx0000" }

  # E0146: 7 primitives, Co 0.548 (23/42), Flx 0.000 (0), stratum F0
  - name: "E0146"
    primitives:
      - { name: "pmpm0p", motors: "+-+-0+" }
      - { name: "000000", motors: "000000" }
      - { name: "mpm0pp", motors: "-+-0++" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "mpmp0m", motors: "-+-+0-" }
      - { name: "pm0mpm", motors: "+-0-+-" }
      - { name: "mmmmm0", motors: "-----0" }

  # E0147: 7 primitives, Co 0.508 (32/63), Flx 0.119 (5/42), stratum F1
  - name: "E0147"
    primitives:
      - { name: "xxxxm0", motors: "xxxx-0" }
      - { name: "pp00x0", motors: "++00x0" }
      - { name: "mppp0p", motors: "-+++0+" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "pmpp0m", motors: "+-++0-" }
      - { name: "000000", motors: "000000" }

  # E0148: 7 primitives, Co 0.437 (55/126), Flx 0.167 (1/6), stratum F2
  - name: "E0148"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "ppxxmx", motors: "++xx-x" }
      - { name: "xxmmp0", motors: "xx--+0" }
      - { name: "m0mpmm", motors: "-0-+--" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "0mpmmp", motors: "0-+--+" }
      - { name: "0000xx", motors: "0000xx" }

  # E0149: 7 primitives, Co 0.333 (1/3), Flx 0.333 (1/3), stratum F3
  - name: "E0149"
    primitives:
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "00xxp0", motors: "00xx+0" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "x0ppmm", motors: "x0++--" }
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "0xppmp", motors: "0x++-+" }

  # E0150: 7 primitives, Co 0.325 (41/126), Flx 0.429 (3/7), stratum F4
  - name: "E0150"
    primitives:
      - { name: "xxxx0m", motors: "xxxx0-" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "ppxm0p", motors: "++x-0+" }
      - { name: "xxxx0p", motors: "xxxx0+" }
      - { name: "ppmx0m", motors: "++-x0-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xxxxm0", motors: "xxxx-0" }

  # E0151: 6 primitives, Co 0.537 (29/54), Flx 0.000 (0), stratum F0
  - name: "E0151"
    primitives:
      - { name: "m0p00p", motors: "-0+00+" }
      - { name: "mpmpmm", motors: "-+-+--" }
      - { name: "pmpmmp", motors: "+-+--+" }
      - { name: "0m0p0m", motors: "0-0+0-" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "000000", motors: "000000" }

  # E0152: 6 primitives, Co 0.509 (55/108), Flx 0.083 (1/12), stratum F1
  - name: "E0152"
    primitives:
      - { name: "m000mp", motors: "-000-+" }
      - { name: "00mmpx", motors: "00--+x" }
      - { name: "mmmmpx", motors: "----+x" }
      - { name: "000000", motors: "000000" }
      - { name: "0m00mm", motors: "0-00--" }
      - { name: "mm00mx", motors: "--00-x" }

  # E0153: 6 primitives, Co 0.407 (11/27), Flx 0.222 (2/9), stratum F2
  - name: "E0153"
    primitives:
      - { name: "mmx0pp", motors: "--x0++" }
      - { name: "ppmmx0", motors: "++--x0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mm0xpm", motors: "--0x+-" }
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "pppppx", motors: "+++++x" }

  # E0154: 6 primitives, Co 0.426 (23/54), Flx 0.333 (1/3), stratum F3
  - name: "E0154"
    primitives:
      - { name: "00mmxp", motors: "00--x+" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "00mmxm", motors: "00--x-" }
      - { name: "mxpp0x", motors: "-x++0x" }
      - { name: "xmpp0x", motors: "x-++0x" }
      - { name: "xx000x", motors: "xx000x" }

  # E0155: 6 primitives, Co 0.352 (19/54), Flx 0.389 (7/18), stratum F4
  - name: "E0155"
    primitives:
      - { name: "xmxm0p", motors: "x-x-0+" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "ppxx00", motors: "++xx00" }
      - { name: "00mmpx", motors: "00--+x" }
      - { name: "mxmx0m", motors: "-x-x0-" }

  # E0156: 7 primitives, Co 0.556 (5/9), Flx 0.000 (0), stratum F0
  - name: "E0156"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "m0m000", motors: "-0-000" }
      - { name: "p000mm", motors: "+000--" }
      - { name: "p0p0pp", motors: "+0+0++" }
      - { name: "0m0m00", motors: "0-0-00" }
      - { name: "0p00mp", motors: "0+00-+" }
      - { name: "0p0ppm", motors: "0+0++-" }

  # E0157: 7 primitives, Co 0.571 (4/7), Flx 0.119 (5/42), stratum F1
  - name: "E0157"
    primitives:
      - { name: "ppx00m", motors: "++x00-" }
      - { name: "pp0x0p", motors: "++0x0+" }
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "0000px", motors: "0000+x" }
      - { name: "mmmmpx", motors: "----+x" }
      - { name: "000000", motors: "000000" }
      - { name: "ppppp0", motors: "+++++0" }

  # E0158: 7 primitives, Co 0.381 (8/21), Flx 0.214 (3/14), stratum F2
  - name: "E0158"
    primitives:
      - { name: "0pmmpp", motors: "0+--++" }
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "p0mmpm", motors: "+0--+-" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "ppxx00", motors: "++xx00" }
      - { name: "xxxxm0", motors: "xxxx-0" }
      - { name: "mm00m0", motors: "--00-0" }

  # E0159: 7 primitives, Co 0.325 (41/126), Flx 0.310 (13/42), stratum F3
  - name: "E0159"
    primitives:
      - { name: "0mmmpp", motors: "0---++" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxpp0x", motors: "xx++0x" }
      - { name: "m0mmpm", motors: "-0--+-" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "xx00m0", motors: "xx00-0" }

  # E0160: 7 primitives, Co 0.333 (1/3), Flx 0.452 (19/42), stratum F4
  - name: "E0160"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "xxxxmm", motors: "xxxx--" }
      - { name: "xxxxmp", motors: "xxxx-+" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "xxxxpx", motors: "xxxx+x" }

  # E0161: 6 primitives, Co 0.528 (19/36), Flx 0.000 (0), stratum F0
  - name: "E0161"
    primitives:
      - { name: "00ppmm", motors: "00++--" }
      - { name: "000mpp", motors: "000-++" }
      - { name: "00ppmp", motors: "00++-+" }
      - { name: "00m0pm", motors: "00-0+-" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "000000", motors: "000000" }

  # E0162: 6 primitives, Co 0.509 (55/108), Flx 0.028 (1/36), stratum F1
  - name: "E0162"
    primitives:
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "000000", motors: "000000" }
      - { name: "pmmmmp", motors: "+----+" }
      - { name: "mpmmmm", motors: "-+----" }
      - { name: "00mmx0", motors: "00--x0" }

  # E0163: 6 primitives, Co 0.472 (17/36), Flx 0.139 (5/36), stratum F2
  - name: "E0163"
    primitives:
      - { name: "ppmmmm", motors: "++----" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "ppmmmp", motors: "++---+" }
      - { name: "00mmm0", motors: "00---0" }
      - { name: "00xx0x", motors: "00xx0x" }

  # E0164: 6 primitives, Co 0.426 (23/54), Flx 0.306 (11/36), stratum F3
  - name: "E0164"
    primitives:
      - { name: "mxmp0p", motors: "-x-+0+" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "xmpm0m", motors: "x-+-0-" }
      - { name: "pppppx", motors: "+++++x" }

  # E0165: 6 primitives, Co 0.343 (37/108), Flx 0.500 (1/2), stratum F4
  - name: "E0165"
    primitives:
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "xxmm00", motors: "xx--00" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "xxxxxm", motors: "xxxxx-" }

  # E0166: 7 primitives, Co 0.675 (85/126), Flx 0.000 (0), stratum F0
  - name: "E0166"
    primitives:
      - { name: "0000m0", motors: "0000-0" }
      - { name: "mmmm00", motors: "----00" }
      - { name: "m000mm", motors: "-000--" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "0m00mp", motors: "0-00-+" }
      - { name: "000000", motors: "000000" }
      - { name: "00mm00", motors: "00--00" }

  # E0167: 7 primitives, Co 0.444 (4/9), Flx 0.048 (1/21), stratum F1
  - name: "E0167"
    primitives:
      - { name: "000pmp", motors: "000+-+" }
      - { name: "000000", motors: "000000" }
      - { name: "mpmppm", motors: "-+-++-" }
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "00p0mm", motors: "00+0--" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "pmpmpp", motors: "+-+-++" }

  # E0168: 7 primitives, Co 0.437 (55/126), Flx 0.143 (1/7), stratum F2
  - name: "E0168"
    primitives:
      - { name: "00xpmp", motors: "00x+-+" }
      - { name: "00pxmm", motors: "00+x--" }
      - { name: "000pmx", motors: "000+-x" }
      - { name: "000000", motors: "000000" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "00p0mx", motors: "00+0-x" }
      - { name: "xx00m0", motors: "xx00-0" }

  # E0169: 7 primitives, Co 0.429 (3/7), Flx 0.286 (2/7), stratum F3
  - name: "E0169"
    primitives:
      - { name: "xxppx0", motors: "xx++x0" }
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "xp00pp", motors: "x+00++" }
      - { name: "00ppx0", motors: "00++x0" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "px00pm", motors: "+x00+-" }
      - { name: "pp000x", motors: "++000x" }

  # E0170: 7 primitives, Co 0.357 (5/14), Flx 0.476 (10/21), stratum F4
  - name: "E0170"
    primitives:
      - { name: "xxmmxx", motors: "xx--xx" }
      - { name: "ppmxxp", motors: "++-xx+" }
      - { name: "mmmmpx", motors: "----+x" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "ppxmxm", motors: "++x-x-" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "xxxx00", motors: "xxxx00" }

  # E0171: 6 primitives, Co 0.630 (17/27), Flx 0.000 (0), stratum F0
  - name: "E0171"
    primitives:
      - { name: "p0p0pm", motors: "+0+0+-" }
      - { name: "0p0ppp", motors: "0+0+++" }
      - { name: "000000", motors: "000000" }
      - { name: "00mmm0", motors: "00---0" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "pp0000", motors: "++0000" }

  # E0172: 6 primitives, Co 0.639 (23/36), Flx 0.056 (1/18), stratum F1
  - name: "E0172"
    primitives:
      - { name: "mmpp00", motors: "--++00" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mm00mp", motors: "--00-+" }
      - { name: "mm00mm", motors: "--00--" }
      - { name: "pp000x", motors: "++000x" }
      - { name: "mmmmm0", motors: "-----0" }

  # E0173: 6 primitives, Co 0.500 (1/2), Flx 0.250 (1/4), stratum F2
  - name: "E0173"
    primitives:
      - { name: "00mmm0", motors: "00---0" }
      - { name: "mmmmxx", motors: "----xx" }
      - { name: "x0p0xm", motors: "x0+0x-" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "0x0pxp", motors: "0x0+x+" }
      - { name: "mmmmm0", motors: "-----0" }

  # E0174: 6 primitives, Co 0.343 (37/108), Flx 0.306 (11/36), stratum F3
  - name: "E0174"
    primitives:
      - { name: "mm0xxp", motors: "--0xx+" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "p0mm00", motors: "+0--00" }
      - { name: "0pmm00", motors: "0+--00" }
      - { name: "mmx0xm", motors: "--x0x-" }
      - { name: "0000xx", motors: "0000xx" }

  # E0175: 6 primitives, Co 0.259 (7/27), Flx 0.444 (4/9), stratum F4
  - name: "E0175"
    primitives:
      - { name: "m0x0pp", motors: "-0x0++" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "0m0xpm", motors: "0-0x+-" }
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "xx000x", motors: "xx000x" }

  # E0176: 7 primitives, Co 0.429 (3/7), Flx 0.000 (0), stratum F0
  - name: "E0176"
    primitives:
      - { name: "0p0mp0", motors: "0+0-+0" }
      - { name: "p0m0p0", motors: "+0-0+0" }
      - { name: "000p0m", motors: "000+0-" }
      - { name: "000000", motors: "000000" }
      - { name: "000mpm", motors: "000-+-" }
      - { name: "00p00p", motors: "00+00+" }
      - { name: "00m0pp", motors: "00-0++" }

  # E0177: 7 primitives, Co 0.484 (61/126), Flx 0.048 (1/21), stratum F1
  - name: "E0177"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "p0pppm", motors: "+0+++-" }
      - { name: "00mmmx", motors: "00---x" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "00pp00", motors: "00++00" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "0ppppp", motors: "0+++++" }

  # E0178: 7 primitives, Co 0.556 (5/9), Flx 0.143 (1/7), stratum F2
  - name: "E0178"
    primitives:
      - { name: "mpmpmp", motors: "-+-+-+" }
      - { name: "xx00m0", motors: "xx00-0" }
      - { name: "000000", motors: "000000" }
      - { name: "xxmm00", motors: "xx--00" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "pmpmmm", motors: "+-+---" }

  # E0179: 7 primitives, Co 0.349 (22/63), Flx 0.262 (11/42), stratum F3
  - name: "E0179"
    primitives:
      - { name: "mmx0pp", motors: "--x0++" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "mm0xpm", motors: "--0x+-" }
      - { name: "mmmm0x", motors: "----0x" }
      - { name: "mp00xm", motors: "-+00x-" }
      - { name: "pm00xp", motors: "+-00x+" }

  # E0180: 7 primitives, Co 0.333 (1/3), Flx 0.452 (19/42), stratum F4
  - name: "E0180"
    primitives:
      - { name: "xxppx0", motors: "xx++x0" }
      - { name: "mm0mxp", motors: "--0-x+" }
      - { name: "ppxxx0", motors: "++xxx0" }
      - { name: "mmm0xm", motors: "---0x-" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxxx0x", motors: "xxxx0x" }

  # E0181: 6 primitives, Co 0.509 (55/108), Flx 0.000 (0), stratum F0
  - name: "E0181"
    primitives:
      - { name: "m0m0mm", motors: "-0-0--" }
      - { name: "00mpmp", motors: "00-+-+" }
      - { name: "000000", motors: "000000" }
      - { name: "0m0mmp", motors: "0-0--+" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "00pmmm", motors: "00+---" }

  # E0182: 6 primitives, Co 0.417 (5/12), Flx 0.056 (1/18), stratum F1
  - name: "E0182"
    primitives:
      - { name: "ppp0p0", motors: "+++0+0" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "pp0pp0", motors: "++0++0" }
      - { name: "m0000p", motors: "-0000+" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "0m000m", motors: "0-000-" }

  # E0183: 6 primitives, Co 0.426 (23/54), Flx 0.222 (2/9), stratum F2
  - name: "E0183"
    primitives:
      - { name: "mm000x", motors: "--000x" }
      - { name: "p0x0x0", motors: "+0x0x0" }
      - { name: "m0pp0p", motors: "-0++0+" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "0mpp0m", motors: "0-++0-" }
      - { name: "0p0xx0", motors: "0+0xx0" }

  # E0184: 6 primitives, Co 0.454 (49/108), Flx 0.306 (11/36), stratum F3
  - name: "E0184"
    primitives:
      - { name: "xxmmp0", motors: "xx--+0" }
      - { name: "mmppx0", motors: "--++x0" }
      - { name: "p0x00p", motors: "+0x00+" }
      - { name: "0p0x0m", motors: "0+0x0-" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "0000x0", motors: "0000x0" }

  # E0185: 6 primitives, Co 0.370 (10/27), Flx 0.472 (17/36), stratum F4
  - name: "E0185"
    primitives:
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "000000", motors: "000000" }
      - { name: "0x0xxp", motors: "0x0xx+" }
      - { name: "xxxxmx", motors: "xxxx-x" }
      - { name: "x0x0xm", motors: "x0x0x-" }
      - { name: "xxmmxx", motors: "xx--xx" }

  # E0186: 7 primitives, Co 0.619 (13/21), Flx 0.000 (0), stratum F0
  - name: "E0186"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "m0p000", motors: "-0+000" }
      - { name: "0m0p00", motors: "0-0+00" }
      - { name: "mpmp0m", motors: "-+-+0-" }
      - { name: "pmpm0p", motors: "+-+-0+" }
      - { name: "p0p00m", motors: "+0+00-" }
      - { name: "0p0p0p", motors: "0+0+0+" }

  # E0187: 7 primitives, Co 0.437 (55/126), Flx 0.119 (5/42), stratum F1
  - name: "E0187"
    primitives:
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mmm0pm", motors: "---0+-" }
      - { name: "00p00x", motors: "00+00x" }
      - { name: "mm0mpp", motors: "--0-++" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "ppmm0x", motors: "++--0x" }
      - { name: "000p0x", motors: "000+0x" }

  # E0188: 7 primitives, Co 0.389 (7/18), Flx 0.214 (3/14), stratum F2
  - name: "E0188"
    primitives:
      - { name: "x000mp", motors: "x000-+" }
      - { name: "0x00mm", motors: "0x00--" }
      - { name: "mm00x0", motors: "--00x0" }
      - { name: "mmmmmx", motors: "-----x" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "mxmmp0", motors: "-x--+0" }
      - { name: "xmmmp0", motors: "x---+0" }

  # E0189: 7 primitives, Co 0.389 (7/18), Flx 0.310 (13/42), stratum F3
  - name: "E0189"
    primitives:
      - { name: "xxppx0", motors: "xx++x0" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "pp00xx", motors: "++00xx" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mmmmmx", motors: "-----x" }
      - { name: "x0ppmm", motors: "x0++--" }
      - { name: "0xppmp", motors: "0x++-+" }

  # E0190: 7 primitives, Co 0.278 (5/18), Flx 0.500 (1/2), stratum F4
  - name: "E0190"
    primitives:
      - { name: "xxxxpm", motors: "xxxx+-" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "xxmmmx", motors: "xx---x" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "xx00m0", motors: "xx00-0" }
      - { name: "mmmmmx", motors: "-----x" }

  # E0191: 6 primitives, Co 0.380 (41/108), Flx 0.000 (0), stratum F0
  - name: "E0191"
    primitives:
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "pm00pm", motors: "+-00+-" }
      - { name: "pp0mmp", motors: "++0--+" }
      - { name: "000000", motors: "000000" }
      - { name: "mp00pp", motors: "-+00++" }
      - { name: "ppm0mm", motors: "++-0--" }

  # E0192: 6 primitives, Co 0.537 (29/54), Flx 0.111 (1/9), stratum F1
  - name: "E0192"
    primitives:
      - { name: "xx000x", motors: "xx000x" }
      - { name: "0m0mmm", motors: "0-0---" }
      - { name: "ppmmmx", motors: "++---x" }
      - { name: "00pp00", motors: "00++00" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "m0m0mp", motors: "-0-0-+" }

  # E0193: 6 primitives, Co 0.370 (10/27), Flx 0.250 (1/4), stratum F2
  - name: "E0193"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "mmxmpm", motors: "--x-+-" }
      - { name: "ppxxpx", motors: "++xx+x" }
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "mm000x", motors: "--000x" }
      - { name: "mmmxpp", motors: "---x++" }

  # E0194: 6 primitives, Co 0.398 (43/108), Flx 0.306 (11/36), stratum F3
  - name: "E0194"
    primitives:
      - { name: "00xxmx", motors: "00xx-x" }
      - { name: "000x00", motors: "000x00" }
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "00x000", motors: "00x000" }
      - { name: "xp00xp", motors: "x+00x+" }
      - { name: "px00xm", motors: "+x00x-" }

  # E0195: 6 primitives, Co 0.231 (25/108), Flx 0.472 (17/36), stratum F4
  - name: "E0195"
    primitives:
      - { name: "xxxxpm", motors: "xxxx+-" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "mpxpmx", motors: "-+x+-x" }
      - { name: "pmpxmx", motors: "+-+x-x" }
      - { name: "xxxx0x", motors: "xxxx0x" }

  # E0196: 7 primitives, Co 0.476 (10/21), Flx 0.000 (0), stratum F0
  - name: "E0196"
    primitives:
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "pm00p0", motors: "+-00+0" }
      - { name: "m0mm0p", motors: "-0--0+" }
      - { name: "mp00p0", motors: "-+00+0" }
      - { name: "0mmm0m", motors: "0---0-" }
      - { name: "000000", motors: "000000" }
      - { name: "mmppm0", motors: "--++-0" }

  # E0197: 7 primitives, Co 0.460 (29/63), Flx 0.095 (2/21), stratum F1
  - name: "E0197"
    primitives:
      - { name: "mmmm00", motors: "----00" }
      - { name: "pp0mmm", motors: "++0---" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "ppm0mp", motors: "++-0-+" }

  # E0198: 7 primitives, Co 0.381 (8/21), Flx 0.167 (1/6), stratum F2
  - name: "E0198"
    primitives:
      - { name: "p0pmpm", motors: "+0+-+-" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "m0x00m", motors: "-0x00-" }
      - { name: "0m0x0p", motors: "0-0x0+" }
      - { name: "xxxxp0", motors: "xxxx+0" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "0pmppp", motors: "0+-+++" }

  # E0199: 7 primitives, Co 0.325 (41/126), Flx 0.357 (5/14), stratum F3
  - name: "E0199"
    primitives:
      - { name: "xx0000", motors: "xx0000" }
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "xpxppp", motors: "x+x+++" }
      - { name: "00xxp0", motors: "00xx+0" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "pxpxpm", motors: "+x+x+-" }

  # E0200: 7 primitives, Co 0.389 (7/18), Flx 0.476 (10/21), stratum F4
  - name: "E0200"
    primitives:
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmxxxm", motors: "--xxx-" }
      - { name: "mmxxxp", motors: "--xxx+" }

  # E0201: 6 primitives, Co 0.380 (41/108), Flx 0.000 (0), stratum F0
  - name: "E0201"
    primitives:
      - { name: "0mpm0p", motors: "0-+-0+" }
      - { name: "000000", motors: "000000" }
      - { name: "m0mp0m", motors: "-0-+0-" }
      - { name: "p0mmpp", motors: "+0--++" }
      - { name: "mmppp0", motors: "--+++0" }
      - { name: "0pmmpm", motors: "0+--+-" }

  # E0202: 6 primitives, Co 0.389 (7/18), Flx 0.083 (1/12), stratum F1
  - name: "E0202"
    primitives:
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "mmp00p", motors: "--+00+" }
      - { name: "mm0p0m", motors: "--0+0-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mp00pm", motors: "-+00+-" }
      - { name: "pm00pp", motors: "+-00++" }

  # E0203: 6 primitives, Co 0.472 (17/36), Flx 0.167 (1/6), stratum F2
  - name: "E0203"
    primitives:
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "mpmx0p", motors: "-+-x0+" }
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "pp00px", motors: "++00+x" }
      - { name: "pmxm0m", motors: "+-x-0-" }

  # E0204: 6 primitives, Co 0.333 (1/3), Flx 0.278 (5/18), stratum F3
  - name: "E0204"
    primitives:
      - { name: "xxmmp0", motors: "xx--+0" }
      - { name: "ppp0pm", motors: "+++0+-" }
      - { name: "pp0ppp", motors: "++0+++" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "0000mx", motors: "0000-x" }

  # E0205: 6 primitives, Co 0.380 (41/108), Flx 0.417 (5/12), stratum F4
  - name: "E0205"
    primitives:
      - { name: "mmppxp", motors: "--++x+" }
      - { name: "xxpp0x", motors: "xx++0x" }
      - { name: "mmppxm", motors: "--++x-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "xxxxmx", motors: "xxxx-x" }

  # E0206: 7 primitives, Co 0.516 (65/126), Flx 0.000 (0), stratum F0
  - name: "E0206"
    primitives:
      - { name: "pmmmpp", motors: "+---++" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "00mmpp", motors: "00--++" }
      - { name: "mpmmpm", motors: "-+--+-" }
      - { name: "00mmpm", motors: "00--+-" }
      - { name: "000000", motors: "000000" }
      - { name: "ppppm0", motors: "++++-0" }

  # E0207: 7 primitives, Co 0.484 (61/126), Flx 0.119 (5/42), stratum F1
  - name: "E0207"
    primitives:
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "0p0xpm", motors: "0+0x+-" }
      - { name: "p0x0pp", motors: "+0x0++" }
      - { name: "ppmmp0", motors: "++--+0" }

  # E0208: 7 primitives, Co 0.437 (55/126), Flx 0.190 (4/21), stratum F2
  - name: "E0208"
    primitives:
      - { name: "00mm0x", motors: "00--0x" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "ppppp0", motors: "+++++0" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "0x00mp", motors: "0x00-+" }
      - { name: "x000mm", motors: "x000--" }
      - { name: "ppmmm0", motors: "++---0" }

  # E0209: 7 primitives, Co 0.357 (5/14), Flx 0.333 (1/3), stratum F3
  - name: "E0209"
    primitives:
      - { name: "pmmmxm", motors: "+---x-" }
      - { name: "mpmmxp", motors: "-+--x+" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "00ppx0", motors: "00++x0" }
      - { name: "ppmm00", motors: "++--00" }

  # E0210: 7 primitives, Co 0.365 (23/63), Flx 0.429 (3/7), stratum F4
  - name: "E0210"
    primitives:
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "xxpp00", motors: "xx++00" }
      - { name: "0mpp00", motors: "0-++00" }
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "m0pp00", motors: "-0++00" }
      - { name: "0000x0", motors: "0000x0" }

  # E0211: 6 primitives, Co 0.583 (7/12), Flx 0.000 (0), stratum F0
  - name: "E0211"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "0m0m0m", motors: "0-0-0-" }
      - { name: "m0m00p", motors: "-0-00+" }
      - { name: "ppmpp0", motors: "++-++0" }
      - { name: "pppmp0", motors: "+++-+0" }

  # E0212: 6 primitives, Co 0.657 (71/108), Flx 0.028 (1/36), stratum F1
  - name: "E0212"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "0m0mpm", motors: "0-0-+-" }
      - { name: "m0m0pp", motors: "-0-0++" }
      - { name: "00mmx0", motors: "00--x0" }

  # E0213: 6 primitives, Co 0.435 (47/108), Flx 0.222 (2/9), stratum F2
  - name: "E0213"
    primitives:
      - { name: "mmxxx0", motors: "--xxx0" }
      - { name: "mm00x0", motors: "--00x0" }
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "p0000p", motors: "+0000+" }
      - { name: "0p000m", motors: "0+000-" }
      - { name: "00xx0x", motors: "00xx0x" }

  # E0214: 6 primitives, Co 0.444 (4/9), Flx 0.306 (11/36), stratum F3
  - name: "E0214"
    primitives:
      - { name: "m0mxxp", motors: "-0-xx+" }
      - { name: "0000px", motors: "0000+x" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "0mxmxm", motors: "0-x-x-" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "00000x", motors: "00000x" }

  # E0215: 6 primitives, Co 0.389 (7/18), Flx 0.417 (5/12), stratum F4
  - name: "E0215"
    primitives:
      - { name: "xx00mp", motors: "xx00-+" }
      - { name: "xxmm00", motors: "xx--00" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxxxx0", motors: "xxxxx0" }
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "xx00mm", motors: "xx00--" }

  # E0216: 7 primitives, Co 0.333 (1/3), Flx 0.000 (0), stratum F0
  - name: "E0216"
    primitives:
      - { name: "mpmm0p", motors: "-+--0+" }
      - { name: "pmmm0m", motors: "+---0-" }
      - { name: "ppm0m0", motors: "++-0-0" }
      - { name: "pp0mm0", motors: "++0--0" }
      - { name: "0pmmmm", motors: "0+----" }
      - { name: "000000", motors: "000000" }
      - { name: "p0mmmp", motors: "+0---+" }

  # E0217: 7 primitives, Co 0.405 (17/42), Flx 0.071 (1/14), stratum F1
  - name: "E0217"
    primitives:
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "pm000p", motors: "+-000+" }
      - { name: "pm0mmm", motors: "+-0---" }
      - { name: "ppmmx0", motors: "++--x0" }
      - { name: "mp000m", motors: "-+000-" }
      - { name: "mpm0mp", motors: "-+-0-+" }

  # E0218: 7 primitives, Co 0.294 (37/126), Flx 0.214 (3/14), stratum F2
  - name: "E0218"
    primitives:
      - { name: "mm000x", motors: "--000x" }
      - { name: "ppmmmx", motors: "++---x" }
      - { name: "pmmmpx", motors: "+---+x" }
      - { name: "mpmmpx", motors: "-+--+x" }
      - { name: "ppxpmm", motors: "++x+--" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "pppxmp", motors: "+++x-+" }

  # E0219: 7 primitives, Co 0.413 (26/63), Flx 0.357 (5/14), stratum F3
  - name: "E0219"
    primitives:
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "pp000x", motors: "++000x" }
      - { name: "mmxxpx", motors: "--xx+x" }
      - { name: "x0000p", motors: "x0000+" }
      - { name: "0x000m", motors: "0x000-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxmmmx", motors: "xx---x" }

  # E0220: 7 primitives, Co 0.310 (13/42), Flx 0.500 (1/2), stratum F4
  - name: "E0220"
    primitives:
      - { name: "ppxpxp", motors: "++x+x+" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "x0x0xx", motors: "x0x0xx" }
      - { name: "pppxxm", motors: "+++xx-" }
      - { name: "0x0xxx", motors: "0x0xxx" }

  # E0221: 6 primitives, Co 0.435 (47/108), Flx 0.000 (0), stratum F0
  - name: "E0221"
    primitives:
      - { name: "ppp0mp", motors: "+++0-+" }
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "0p0pmm", motors: "0+0+--" }
      - { name: "p0p0mp", motors: "+0+0-+" }
      - { name: "pp0pmm", motors: "++0+--" }
      - { name: "000000", motors: "000000" }

  # E0222: 6 primitives, Co 0.519 (14/27), Flx 0.056 (1/18), stratum F1
  - name: "E0222"
    primitives:
      - { name: "0mpmpp", motors: "0-+-++" }
      - { name: "00000x", motors: "00000x" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "pp00mx", motors: "++00-x" }
      - { name: "m0mppm", motors: "-0-++-" }
      - { name: "00mmp0", motors: "00--+0" }

  # E0223: 6 primitives, Co 0.380 (41/108), Flx 0.167 (1/6), stratum F2
  - name: "E0223"
    primitives:
      - { name: "p0pppp", motors: "+0++++" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "ppmm0x", motors: "++--0x" }
      - { name: "00mmx0", motors: "00--x0" }
      - { name: "0ppppm", motors: "0++++-" }

  # E0224: 6 primitives, Co 0.352 (19/54), Flx 0.361 (13/36), stratum F3
  - name: "E0224"
    primitives:
      - { name: "mxmpxm", motors: "-x-+x-" }
      - { name: "00xxm0", motors: "00xx-0" }
      - { name: "xmpmxp", motors: "x-+-x+" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "pp000x", motors: "++000x" }

  # E0225: 6 primitives, Co 0.380 (41/108), Flx 0.444 (4/9), stratum F4
  - name: "E0225"
    primitives:
      - { name: "00ppx0", motors: "00++x0" }
      - { name: "mmppxx", motors: "--++xx" }
      - { name: "xx00px", motors: "xx00+x" }
      - { name: "xxxx0p", motors: "xxxx0+" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "xxxx0m", motors: "xxxx0-" }

  # E0226: 7 primitives, Co 0.548 (23/42), Flx 0.000 (0), stratum F0
  - name: "E0226"
    primitives:
      - { name: "0pmp0m", motors: "0+-+0-" }
      - { name: "m000m0", motors: "-000-0" }
      - { name: "ppppp0", motors: "+++++0" }
      - { name: "p0pm0p", motors: "+0+-0+" }
      - { name: "0m00m0", motors: "0-00-0" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "000000", motors: "000000" }

  # E0227: 7 primitives, Co 0.452 (19/42), Flx 0.095 (2/21), stratum F1
  - name: "E0227"
    primitives:
      - { name: "00x000", motors: "00x000" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "pm00mp", motors: "+-00-+" }
      - { name: "mp00mm", motors: "-+00--" }
      - { name: "ppmm0x", motors: "++--0x" }
      - { name: "000x00", motors: "000x00" }
      - { name: "mmppmx", motors: "--++-x" }

  # E0228: 7 primitives, Co 0.468 (59/126), Flx 0.214 (3/14), stratum F2
  - name: "E0228"
    primitives:
      - { name: "mm0xpm", motors: "--0x+-" }
      - { name: "mmx0pp", motors: "--x0++" }
      - { name: "mmpppx", motors: "--+++x" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "000000", motors: "000000" }
      - { name: "00mm00", motors: "00--00" }

  # E0229: 7 primitives, Co 0.373 (47/126), Flx 0.357 (5/14), stratum F3
  - name: "E0229"
    primitives:
      - { name: "xx000x", motors: "xx000x" }
      - { name: "00mmxx", motors: "00--xx" }
      - { name: "mm00xx", motors: "--00xx" }
      - { name: "xpxpmm", motors: "x+x+--" }
      - { name: "pxpxmp", motors: "+x+x-+" }
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "xxmmxx", motors: "xx--xx" }

  # E0230: 7 primitives, Co 0.397 (25/63), Flx 0.381 (8/21), stratum F4
  - name: "E0230"
    primitives:
      - { name: "xmxm0p", motors: "x-x-0+" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "mxmx0m", motors: "-x-x0-" }
      - { name: "xxpp0x", motors: "xx++0x" }
      - { name: "mmxxmx", motors: "--xx-x" }
      - { name: "00pppx", motors: "00+++x" }
      - { name: "00000x", motors: "00000x" }

  # E0231: 6 primitives, Co 0.694 (25/36), Flx 0.000 (0), stratum F0
  - name: "E0231"
    primitives:
      - { name: "mmmmmm", motors: "------" }
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "000000", motors: "000000" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "mmmmmp", motors: "-----+" }

  # E0232: 6 primitives, Co 0.546 (59/108), Flx 0.028 (1/36), stratum F1
  - name: "E0232"
    primitives:
      - { name: "0m000p", motors: "0-000+" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "000000", motors: "000000" }
      - { name: "ppmmmx", motors: "++---x" }
      - { name: "m0000m", motors: "-0000-" }

  # E0233: 6 primitives, Co 0.444 (4/9), Flx 0.139 (5/36), stratum F2
  - name: "E0233"
    primitives:
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "pp00x0", motors: "++00x0" }
      - { name: "0m0ppm", motors: "0-0++-" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "m0p0pp", motors: "-0+0++" }
      - { name: "00xx00", motors: "00xx00" }

  # E0234: 6 primitives, Co 0.444 (4/9), Flx 0.278 (5/18), stratum F3
  - name: "E0234"
    primitives:
      - { name: "xpxpxm", motors: "x+x+x-" }
      - { name: "000000", motors: "000000" }
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "pxpxxp", motors: "+x+xx+" }
      - { name: "mmpp0x", motors: "--++0x" }
      - { name: "pp00m0", motors: "++00-0" }

  # E0235: 6 primitives, Co 0.296 (8/27), Flx 0.472 (17/36), stratum F4
  - name: "E0235"
    primitives:
      - { name: "mmxxx0", motors: "--xxx0" }
      - { name: "000000", motors: "000000" }
      - { name: "xxxxmm", motors: "xxxx--" }
      - { name: "mmxxpx", motors: "--xx+x" }
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "xxxxmp", motors: "xxxx-+" }

  # E0236: 7 primitives, Co 0.571 (4/7), Flx 0.000 (0), stratum F0
  - name: "E0236"
    primitives:
      - { name: "0p000p", motors: "0+000+" }
      - { name: "000000", motors: "000000" }
      - { name: "00000p", motors: "00000+" }
      - { name: "p0pm0m", motors: "+0+-0-" }
      - { name: "0pmp0p", motors: "0+-+0+" }
      - { name: "00000m", motors: "00000-" }
      - { name: "p0000m", motors: "+0000-" }

  # E0237: 7 primitives, Co 0.500 (1/2), Flx 0.095 (2/21), stratum F1
  - name: "E0237"
    primitives:
      - { name: "mmmmpp", motors: "----++" }
      - { name: "0m0ppp", motors: "0-0+++" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "m0p0pm", motors: "-0+0+-" }
      - { name: "00pp00", motors: "00++00" }
      - { name: "mmmmpm", motors: "----+-" }

  # E0238: 7 primitives, Co 0.270 (17/63), Flx 0.190 (4/21), stratum F2
  - name: "E0238"
    primitives:
      - { name: "000pmp", motors: "000+-+" }
      - { name: "00p0mm", motors: "00+0--" }
      - { name: "xxpppx", motors: "xx+++x" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "mxppmp", motors: "-x++-+" }
      - { name: "xmppmm", motors: "x-++--" }
      - { name: "mm00m0", motors: "--00-0" }

  # E0239: 7 primitives, Co 0.405 (17/42), Flx 0.262 (11/42), stratum F3
  - name: "E0239"
    primitives:
      - { name: "mxmpxp", motors: "-x-+x+" }
      - { name: "ppmmmx", motors: "++---x" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "xmpmxm", motors: "x-+-x-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mmxxm0", motors: "--xx-0" }
      - { name: "xxppmx", motors: "xx++-x" }

  # E0240: 7 primitives, Co 0.317 (20/63), Flx 0.500 (1/2), stratum F4
  - name: "E0240"
    primitives:
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "ppmmpx", motors: "++--+x" }
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "ppxxxx", motors: "++xxxx" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mmxxpx", motors: "--xx+x" }

  # E0241: 6 primitives, Co 0.556 (5/9), Flx 0.000 (0), stratum F0
  - name: "E0241"
    primitives:
      - { name: "pmmm0p", motors: "+---0+" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "000000", motors: "000000" }
      - { name: "mpmm0m", motors: "-+--0-" }

  # E0242: 6 primitives, Co 0.491 (53/108), Flx 0.111 (1/9), stratum F1
  - name: "E0242"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "pmpppp", motors: "+-++++" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mppppm", motors: "-++++-" }
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "mmxx00", motors: "--xx00" }

  # E0243: 6 primitives, Co 0.528 (19/36), Flx 0.139 (5/36), stratum F2
  - name: "E0243"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "ppxmpm", motors: "++x-+-" }
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "ppmxpp", motors: "++-x++" }
      - { name: "00mmpx", motors: "00--+x" }

  # E0244: 6 primitives, Co 0.370 (10/27), Flx 0.333 (1/3), stratum F3
  - name: "E0244"
    primitives:
      - { name: "xx00px", motors: "xx00+x" }
      - { name: "pp0mxm", motors: "++0-x-" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "ppm0xp", motors: "++-0x+" }
      - { name: "000000", motors: "000000" }

  # E0245: 6 primitives, Co 0.435 (47/108), Flx 0.417 (5/12), stratum F4
  - name: "E0245"
    primitives:
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "000000", motors: "000000" }
      - { name: "pppp0x", motors: "++++0x" }
      - { name: "mmppp0", motors: "--+++0" }

  # E0246: 7 primitives, Co 0.468 (59/126), Flx 0.000 (0), stratum F0
  - name: "E0246"
    primitives:
      - { name: "0mppmp", motors: "0-++-+" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "000000", motors: "000000" }
      - { name: "pp00mp", motors: "++00-+" }
      - { name: "pp00mm", motors: "++00--" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "m0ppmm", motors: "-0++--" }

  # E0247: 7 primitives, Co 0.484 (61/126), Flx 0.048 (1/21), stratum F1
  - name: "E0247"
    primitives:
      - { name: "mmpmpp", motors: "--+-++" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "mmmppm", motors: "---++-" }
      - { name: "ppmmm0", motors: "++---0" }
      - { name: "000000", motors: "000000" }
      - { name: "0p0x0p", motors: "0+0x0+" }
      - { name: "p0x00m", motors: "+0x00-" }

  # E0248: 7 primitives, Co 0.468 (59/126), Flx 0.214 (3/14), stratum F2
  - name: "E0248"
    primitives:
      - { name: "pp00mx", motors: "++00-x" }
      - { name: "mx000p", motors: "-x000+" }
      - { name: "xx00p0", motors: "xx00+0" }
      - { name: "mmpppx", motors: "--+++x" }
      - { name: "xm000m", motors: "x-000-" }
      - { name: "00mmx0", motors: "00--x0" }
      - { name: "00xx00", motors: "00xx00" }

  # E0249: 7 primitives, Co 0.365 (23/63), Flx 0.310 (13/42), stratum F3
  - name: "E0249"
    primitives:
      - { name: "xxmmxx", motors: "xx--xx" }
      - { name: "00pp00", motors: "00++00" }
      - { name: "0xpppm", motors: "0x+++-" }
      - { name: "xxmmp0", motors: "xx--+0" }
      - { name: "xxxxp0", motors: "xxxx+0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "x0pppp", motors: "x0++++" }

  # E0250: 7 primitives, Co 0.317 (20/63), Flx 0.429 (3/7), stratum F4
  - name: "E0250"
    primitives:
      - { name: "mm0xxp", motors: "--0xx+" }
      - { name: "000000", motors: "000000" }
      - { name: "mmx0xm", motors: "--x0x-" }
      - { name: "xxxx0m", motors: "xxxx0-" }
      - { name: "x0x0px", motors: "x0x0+x" }
      - { name: "0x0xpx", motors: "0x0x+x" }
      - { name: "xxxx0p", motors: "xxxx0+" }

  # E0251: 6 primitives, Co 0.769 (83/108), Flx 0.000 (0), stratum F0
  - name: "E0251"
    primitives:
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "000000", motors: "000000" }
      - { name: "0000mm", motors: "0000--" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "0000mp", motors: "0000-+" }
      - { name: "00pp00", motors: "00++00" }

  # E0252: 6 primitives, Co 0.620 (67/108), Flx 0.056 (1/18), stratum F1
  - name: "E0252"
    primitives:
      - { name: "ppppp0", motors: "+++++0" }
      - { name: "x0m00p", motors: "x0-00+" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "0x0m0m", motors: "0x0-0-" }
      - { name: "000000", motors: "000000" }

  # E0253: 6 primitives, Co 0.481 (13/27), Flx 0.167 (1/6), stratum F2
  - name: "E0253"
    primitives:
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "0000px", motors: "0000+x" }
      - { name: "pm0mxp", motors: "+-0-x+" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "mpm0xm", motors: "-+-0x-" }

  # E0254: 6 primitives, Co 0.481 (13/27), Flx 0.333 (1/3), stratum F3
  - name: "E0254"
    primitives:
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "mx000p", motors: "-x000+" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "0000xx", motors: "0000xx" }
      - { name: "xm000m", motors: "x-000-" }
      - { name: "00xxx0", motors: "00xxx0" }

  # E0255: 6 primitives, Co 0.407 (11/27), Flx 0.417 (5/12), stratum F4
  - name: "E0255"
    primitives:
      - { name: "ppmmx0", motors: "++--x0" }
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "pp00mx", motors: "++00-x" }
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "0000m0", motors: "0000-0" }
      - { name: "00xx0x", motors: "00xx0x" }

  # E0256: 7 primitives, Co 0.500 (1/2), Flx 0.000 (0), stratum F0
  - name: "E0256"
    primitives:
      - { name: "mmpp00", motors: "--++00" }
      - { name: "m0m0pm", motors: "-0-0+-" }
      - { name: "0pmppm", motors: "0+-++-" }
      - { name: "0m0mpp", motors: "0-0-++" }
      - { name: "ppppp0", motors: "+++++0" }
      - { name: "000000", motors: "000000" }
      - { name: "p0pmpp", motors: "+0+-++" }

  # E0257: 7 primitives, Co 0.452 (19/42), Flx 0.024 (1/42), stratum F1
  - name: "E0257"
    primitives:
      - { name: "0m00p0", motors: "0-00+0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "m000p0", motors: "-000+0" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "mpmmpp", motors: "-+--++" }
      - { name: "pmmmpm", motors: "+---+-" }
      - { name: "mm00m0", motors: "--00-0" }

  # E0258: 7 primitives, Co 0.444 (4/9), Flx 0.238 (5/21), stratum F2
  - name: "E0258"
    primitives:
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "pmppxp", motors: "+-++x+" }
      - { name: "00ppmx", motors: "00++-x" }
      - { name: "mpppxm", motors: "-+++x-" }
      - { name: "000000", motors: "000000" }
      - { name: "00mmxx", motors: "00--xx" }
      - { name: "ppxx00", motors: "++xx00" }

  # E0259: 7 primitives, Co 0.333 (1/3), Flx 0.357 (5/14), stratum F3
  - name: "E0259"
    primitives:
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "mxm0xp", motors: "-x-0x+" }
      - { name: "pxp0px", motors: "+x+0+x" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "xp0ppx", motors: "x+0++x" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "xm0mxm", motors: "x-0-x-" }

  # E0260: 7 primitives, Co 0.325 (41/126), Flx 0.476 (10/21), stratum F4
  - name: "E0260"
    primitives:
      - { name: "xxmmpx", motors: "xx--+x" }
      - { name: "xxxxxm", motors: "xxxxx-" }
      - { name: "mmppx0", motors: "--++x0" }
      - { name: "xxxxpx", motors: "xxxx+x" }
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "ppmmp0", motors: "++--+0" }
      - { name: "00000x", motors: "00000x" }

  # E0261: 6 primitives, Co 0.407 (11/27), Flx 0.000 (0), stratum F0
  - name: "E0261"
    primitives:
      - { name: "ppmppm", motors: "++-++-" }
      - { name: "00pmpp", motors: "00+-++" }
      - { name: "00mppm", motors: "00-++-" }
      - { name: "pp0000", motors: "++0000" }
      - { name: "pppmpp", motors: "+++-++" }
      - { name: "000000", motors: "000000" }

  # E0262: 6 primitives, Co 0.583 (7/12), Flx 0.056 (1/18), stratum F1
  - name: "E0262"
    primitives:
      - { name: "0000m0", motors: "0000-0" }
      - { name: "0p0mpm", motors: "0+0-+-" }
      - { name: "00mmx0", motors: "00--x0" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mmpp00", motors: "--++00" }
      - { name: "p0m0pp", motors: "+0-0++" }

  # E0263: 6 primitives, Co 0.472 (17/36), Flx 0.222 (2/9), stratum F2
  - name: "E0263"
    primitives:
      - { name: "0000m0", motors: "0000-0" }
      - { name: "000pxm", motors: "000+x-" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "00p0xp", motors: "00+0x+" }
      - { name: "xxppp0", motors: "xx+++0" }

  # E0264: 6 primitives, Co 0.398 (43/108), Flx 0.361 (13/36), stratum F3
  - name: "E0264"
    primitives:
      - { name: "ppxxx0", motors: "++xxx0" }
      - { name: "ppmmpx", motors: "++--+x" }
      - { name: "mxmxxp", motors: "-x-xx+" }
      - { name: "xmxmxm", motors: "x-x-x-" }
      - { name: "000000", motors: "000000" }
      - { name: "mmxx0x", motors: "--xx0x" }

  # E0265: 6 primitives, Co 0.389 (7/18), Flx 0.444 (4/9), stratum F4
  - name: "E0265"
    primitives:
      - { name: "xxmm00", motors: "xx--00" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "xxxxmp", motors: "xxxx-+" }
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "xxxxmm", motors: "xxxx--" }
      - { name: "0000x0", motors: "0000x0" }

  # E0266: 7 primitives, Co 0.722 (13/18), Flx 0.000 (0), stratum F0
  - name: "E0266"
    primitives:
      - { name: "ppmm00", motors: "++--00" }
      - { name: "ppppp0", motors: "+++++0" }
      - { name: "000000", motors: "000000" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "00ppp0", motors: "00+++0" }
      - { name: "0000pm", motors: "0000+-" }
      - { name: "0000pp", motors: "0000++" }

  # E0267: 7 primitives, Co 0.484 (61/126), Flx 0.095 (2/21), stratum F1
  - name: "E0267"
    primitives:
      - { name: "mmmm00", motors: "----00" }
      - { name: "0000mx", motors: "0000-x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "mm0px0", motors: "--0+x0" }
      - { name: "0pmmmp", motors: "0+---+" }
      - { name: "p0mmmm", motors: "+0----" }
      - { name: "mmp0x0", motors: "--+0x0" }

  # E0268: 7 primitives, Co 0.325 (41/126), Flx 0.238 (5/21), stratum F2
  - name: "E0268"
    primitives:
      - { name: "00xx00", motors: "00xx00" }
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "p0mmxp", motors: "+0--x+" }
      - { name: "ppmmxx", motors: "++--xx" }
      - { name: "0xppxp", motors: "0x++x+" }
      - { name: "0pmmxm", motors: "0+--x-" }
      - { name: "x0ppxm", motors: "x0++x-" }

  # E0269: 7 primitives, Co 0.508 (32/63), Flx 0.262 (11/42), stratum F3
  - name: "E0269"
    primitives:
      - { name: "ppmmxm", motors: "++--x-" }
      - { name: "xxppxx", motors: "xx++xx" }
      - { name: "xxmmm0", motors: "xx---0" }
      - { name: "mmmmxx", motors: "----xx" }
      - { name: "mmmmp0", motors: "----+0" }
      - { name: "ppmmxp", motors: "++--x+" }
      - { name: "00000x", motors: "00000x" }

  # E0270: 7 primitives, Co 0.365 (23/63), Flx 0.476 (10/21), stratum F4
  - name: "E0270"
    primitives:
      - { name: "pp00xx", motors: "++00xx" }
      - { name: "xx000x", motors: "xx000x" }
      - { name: "xxxx0p", motors: "xxxx0+" }
      - { name: "00xxm0", motors: "00xx-0" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "xxxx0m", motors: "xxxx0-" }
      - { name: "mm00mx", motors: "--00-x" }

  # E0271: 6 primitives, Co 0.537 (29/54), Flx 0.000 (0), stratum F0
  - name: "E0271"
    primitives:
      - { name: "000000", motors: "000000" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "ppmm00", motors: "++--00" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "ppp0mp", motors: "+++0-+" }
      - { name: "pp0pmm", motors: "++0+--" }

  # E0272: 6 primitives, Co 0.565 (61/108), Flx 0.056 (1/18), stratum F1
  - name: "E0272"
    primitives:
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "mm000x", motors: "--000x" }
      - { name: "000000", motors: "000000" }
      - { name: "m0mp0m", motors: "-0-+0-" }
      - { name: "0mpm0p", motors: "0-+-0+" }
      - { name: "pp0000", motors: "++0000" }

  # E0273: 6 primitives, Co 0.426 (23/54), Flx 0.139 (5/36), stratum F2
  - name: "E0273"
    primitives:
      - { name: "0xpppm", motors: "0x+++-" }
      - { name: "mmpppx", motors: "--+++x" }
      - { name: "pp00p0", motors: "++00+0" }
      - { name: "x0pppp", motors: "x0++++" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "00pp00", motors: "00++00" }

  # E0274: 6 primitives, Co 0.389 (7/18), Flx 0.278 (5/18), stratum F3
  - name: "E0274"
    primitives:
      - { name: "00mxpm", motors: "00-x+-" }
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "xx00xx", motors: "xx00xx" }
      - { name: "00mm00", motors: "00--00" }
      - { name: "00xmpp", motors: "00x-++" }
      - { name: "mmmmmx", motors: "-----x" }

  # E0275: 6 primitives, Co 0.361 (13/36), Flx 0.444 (4/9), stratum F4
  - name: "E0275"
    primitives:
      - { name: "ppxxpx", motors: "++xx+x" }
      - { name: "p0x0xp", motors: "+0x0x+" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xxmm0x", motors: "xx--0x" }
      - { name: "0p0xxm", motors: "0+0xx-" }
      - { name: "xxxxx0", motors: "xxxxx0" }

  # E0276: 7 primitives, Co 0.365 (23/63), Flx 0.000 (0), stratum F0
  - name: "E0276"
    primitives:
      - { name: "00p0pm", motors: "00+0+-" }
      - { name: "0mpmpm", motors: "0-+-+-" }
      - { name: "000000", motors: "000000" }
      - { name: "000ppp", motors: "000+++" }
      - { name: "pp00pp", motors: "++00++" }
      - { name: "m0mppp", motors: "-0-+++" }
      - { name: "pp00pm", motors: "++00+-" }

  # E0277: 7 primitives, Co 0.603 (38/63), Flx 0.071 (1/14), stratum F1
  - name: "E0277"
    primitives:
      - { name: "00mmm0", motors: "00---0" }
      - { name: "000m0m", motors: "000-0-" }
      - { name: "00ppmx", motors: "00++-x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "00m00p", motors: "00-00+" }
      - { name: "mmppx0", motors: "--++x0" }
      - { name: "pppp00", motors: "++++00" }

  # E0278: 7 primitives, Co 0.429 (3/7), Flx 0.214 (3/14), stratum F2
  - name: "E0278"
    primitives:
      - { name: "0mppmm", motors: "0-++--" }
      - { name: "mmppmx", motors: "--++-x" }
      - { name: "00xx00", motors: "00xx00" }
      - { name: "ppppx0", motors: "++++x0" }
      - { name: "0000px", motors: "0000+x" }
      - { name: "m0ppmp", motors: "-0++-+" }
      - { name: "xx00xx", motors: "xx00xx" }

  # E0279: 7 primitives, Co 0.365 (23/63), Flx 0.357 (5/14), stratum F3
  - name: "E0279"
    primitives:
      - { name: "mm00mx", motors: "--00-x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "mp0pxp", motors: "-+0+x+" }
      - { name: "00xxp0", motors: "00xx+0" }
      - { name: "pmp0xm", motors: "+-+0x-" }
      - { name: "ppxxxx", motors: "++xxxx" }

  # E0280: 7 primitives, Co 0.357 (5/14), Flx 0.500 (1/2), stratum F4
  - name: "E0280"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "mmxxxm", motors: "--xxx-" }
      - { name: "mmxxxx", motors: "--xxxx" }
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "mmxxxp", motors: "--xxx+" }
      - { name: "xx00x0", motors: "xx00x0" }

  # E0281: 6 primitives, Co 0.417 (5/12), Flx 0.000 (0), stratum F0
  - name: "E0281"
    primitives:
      - { name: "m0mppp", motors: "-0-+++" }
      - { name: "0mpmpm", motors: "0-+-+-" }
      - { name: "000000", motors: "000000" }
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "mmmp0p", motors: "---+0+" }
      - { name: "mmpm0m", motors: "--+-0-" }

  # E0282: 6 primitives, Co 0.444 (4/9), Flx 0.111 (1/9), stratum F1
  - name: "E0282"
    primitives:
      - { name: "mmxx00", motors: "--xx00" }
      - { name: "m0ppmm", motors: "-0++--" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "0mppmp", motors: "0-++-+" }
      - { name: "00xxm0", motors: "00xx-0" }
      - { name: "000000", motors: "000000" }

  # E0283: 6 primitives, Co 0.509 (55/108), Flx 0.194 (7/36), stratum F2
  - name: "E0283"
    primitives:
      - { name: "xx00x0", motors: "xx00x0" }
      - { name: "mmxxpx", motors: "--xx+x" }
      - { name: "00mm0m", motors: "00--0-" }
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "00mm0p", motors: "00--0+" }
      - { name: "00pppx", motors: "00+++x" }

  # E0284: 6 primitives, Co 0.472 (17/36), Flx 0.278 (5/18), stratum F3
  - name: "E0284"
    primitives:
      - { name: "00000x", motors: "00000x" }
      - { name: "xxppmx", motors: "xx++-x" }
      - { name: "0m0pxm", motors: "0-0+x-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "ppxx0x", motors: "++xx0x" }
      - { name: "m0p0xp", motors: "-0+0x+" }

  # E0285: 6 primitives, Co 0.444 (4/9), Flx 0.472 (17/36), stratum F4
  - name: "E0285"
    primitives:
      - { name: "xxxxxp", motors: "xxxxx+" }
      - { name: "xx0000", motors: "xx0000" }
      - { name: "ppppx0", motors: "++++x0" }
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "00mmxx", motors: "00--xx" }
      - { name: "xxxxxm", motors: "xxxxx-" }

  # E0286: 7 primitives, Co 0.556 (5/9), Flx 0.000 (0), stratum F0
  - name: "E0286"
    primitives:
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "00mmp0", motors: "00--+0" }
      - { name: "m0m0pp", motors: "-0-0++" }
      - { name: "p0m00m", motors: "+0-00-" }
      - { name: "000000", motors: "000000" }
      - { name: "0m0mpm", motors: "0-0-+-" }
      - { name: "0p0m0p", motors: "0+0-0+" }

  # E0287: 7 primitives, Co 0.611 (11/18), Flx 0.119 (5/42), stratum F1
  - name: "E0287"
    primitives:
      - { name: "pp00mp", motors: "++00-+" }
      - { name: "ppmmxx", motors: "++--xx" }
      - { name: "mm00m0", motors: "--00-0" }
      - { name: "ppppxx", motors: "++++xx" }
      - { name: "mm0000", motors: "--0000" }
      - { name: "pp00mm", motors: "++00--" }
      - { name: "0000x0", motors: "0000x0" }

  # E0288: 7 primitives, Co 0.484 (61/126), Flx 0.167 (1/6), stratum F2
  - name: "E0288"
    primitives:
      - { name: "00000x", motors: "00000x" }
      - { name: "pp00px", motors: "++00+x" }
      - { name: "ppxx00", motors: "++xx00" }
      - { name: "mm00mx", motors: "--00-x" }
      - { name: "p0x0mp", motors: "+0x0-+" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "0p0xmm", motors: "0+0x--" }

  # E0289: 7 primitives, Co 0.349 (22/63), Flx 0.357 (5/14), stratum F3
  - name: "E0289"
    primitives:
      - { name: "0000x0", motors: "0000x0" }
      - { name: "xxpp0x", motors: "xx++0x" }
      - { name: "pxp00m", motors: "+x+00-" }
      - { name: "00xxmp", motors: "00xx-+" }
      - { name: "00xxmm", motors: "00xx--" }
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "xp0p0p", motors: "x+0+0+" }

  # E0290: 7 primitives, Co 0.365 (23/63), Flx 0.405 (17/42), stratum F4
  - name: "E0290"
    primitives:
      - { name: "xxxx0x", motors: "xxxx0x" }
      - { name: "xp0px0", motors: "x+0+x0" }
      - { name: "x0ppxm", motors: "x0++x-" }
      - { name: "00000x", motors: "00000x" }
      - { name: "pxp0x0", motors: "+x+0x0" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "0xppxp", motors: "0x++x+" }

  # E0291: 6 primitives, Co 0.704 (19/27), Flx 0.000 (0), stratum F0
  - name: "E0291"
    primitives:
      - { name: "ppppmm", motors: "++++--" }
      - { name: "mmppm0", motors: "--++-0" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "ppppmp", motors: "++++-+" }
      - { name: "000000", motors: "000000" }
      - { name: "ppppm0", motors: "++++-0" }

  # E0292: 6 primitives, Co 0.639 (23/36), Flx 0.111 (1/9), stratum F1
  - name: "E0292"
    primitives:
      - { name: "0000m0", motors: "0000-0" }
      - { name: "ppxx00", motors: "++xx00" }
      - { name: "00xp0p", motors: "00x+0+" }
      - { name: "00pp00", motors: "00++00" }
      - { name: "00px0m", motors: "00+x0-" }
      - { name: "000000", motors: "000000" }

  # E0293: 6 primitives, Co 0.639 (23/36), Flx 0.167 (1/6), stratum F2
  - name: "E0293"
    primitives:
      - { name: "xxppx0", motors: "xx++x0" }
      - { name: "ppppm0", motors: "++++-0" }
      - { name: "pp00xm", motors: "++00x-" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "pp00xp", motors: "++00x+" }
      - { name: "pppp00", motors: "++++00" }

  # E0294: 6 primitives, Co 0.389 (7/18), Flx 0.333 (1/3), stratum F3
  - name: "E0294"
    primitives:
      - { name: "xxxx00", motors: "xxxx00" }
      - { name: "xpmp0p", motors: "x+-+0+" }
      - { name: "xx00px", motors: "xx00+x" }
      - { name: "0000x0", motors: "0000x0" }
      - { name: "pxpm0m", motors: "+x+-0-" }
      - { name: "mmxxp0", motors: "--xx+0" }

  # E0295: 6 primitives, Co 0.296 (8/27), Flx 0.500 (1/2), stratum F4
  - name: "E0295"
    primitives:
      - { name: "pp000x", motors: "++000x" }
      - { name: "xxmmx0", motors: "xx--x0" }
      - { name: "xxxxpp", motors: "xxxx++" }
      - { name: "00xxx0", motors: "00xxx0" }
      - { name: "xxpp0x", motors: "xx++0x" }
      - { name: "xxxxpm", motors: "xxxx+-" }

  # E0296: 7 primitives, Co 0.595 (25/42), Flx 0.000 (0), stratum F0
  - name: "E0296"
    primitives:
      - { name: "0mpp00", motors: "0-++00" }
      - { name: "pp0p0m", motors: "++0+0-" }
      - { name: "pppp00", motors: "++++00" }
      - { name: "0000p0", motors: "0000+0" }
      - { name: "m0pp00", motors: "-0++00" }
      - { name: "000000", motors: "000000" }
      - { name: "ppp00p", motors: "+++00+" }

  # E0297: 7 primitives, Co 0.452 (19/42), Flx 0.071 (1/14), stratum F1
  - name: "E0297"
    primitives:
      - { name: "00pp0x", motors: "00++0x" }
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "pm0mxm", motors: "+-0-x-" }
      - { name: "pppm0p", motors: "+++-0+" }
      - { name: "000000", motors: "000000" }
      - { name: "mpm0xp", motors: "-+-0x+" }
      - { name: "ppmp0m", motors: "++-+0-" }

  # E0298: 7 primitives, Co 0.421 (53/126), Flx 0.238 (5/21), stratum F2
  - name: "E0298"
    primitives:
      - { name: "xxmmmm", motors: "xx----" }
      - { name: "mm00p0", motors: "--00+0" }
      - { name: "xx00mx", motors: "xx00-x" }
      - { name: "xxmmmp", motors: "xx---+" }
      - { name: "00pp00", motors: "00++00" }
      - { name: "00ppm0", motors: "00++-0" }
      - { name: "xx000x", motors: "xx000x" }

  # E0299: 7 primitives, Co 0.421 (53/126), Flx 0.286 (2/7), stratum F3
  - name: "E0299"
    primitives:
      - { name: "pmxmmm", motors: "+-x---" }
      - { name: "mmmmpx", motors: "----+x" }
      - { name: "00000x", motors: "00000x" }
      - { name: "00xxpx", motors: "00xx+x" }
      - { name: "mmmmm0", motors: "-----0" }
      - { name: "mpmxmp", motors: "-+-x-+" }
      - { name: "xxxx0x", motors: "xxxx0x" }

  # E0300: 7 primitives, Co 0.333 (1/3), Flx 0.405 (17/42), stratum F4
  - name: "E0300"
    primitives:
      - { name: "xxmmpx", motors: "xx--+x" }
      - { name: "pppxxp", motors: "+++xx+" }
      - { name: "00xx0x", motors: "00xx0x" }
      - { name: "00xxxx", motors: "00xxxx" }
      - { name: "pp00m0", motors: "++00-0" }
      - { name: "ppxpxm", motors: "++x+x-" }
      - { name: "xx00x0", motors: "xx00x0" }
