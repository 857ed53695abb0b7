# The six vocabularies of the stand-up study (src/primitives/vocabulary.rs; design and indices in
# docs/vocabularies.md). Motors in the order front-left, front-right, hind-left, hind-right, bend,
# twist. Symbols: - minimum, 0 mid, + maximum, x don't care (the motor keeps its last target).
# By the MJCF's joint axes: a leg at + has its foot swept back (towards the tail), at - forward;
# bend + lowers the nose, - raises it; twist + rolls the front half to its right, - to its left.
# The order of the primitives is the action numbering a learner uses.
vocabularies:
  # Lateral: sweep one side's legs together with the twist; bend only ever homed by stand.
  - name: V1
    primitives:
      - { name: stand,         motors: "000000" }
      - { name: left_back,     motors: "+x+xx+" }
      - { name: right_back,    motors: "x+x+x-" }
      - { name: left_forward,  motors: "-x-xx+" }
      - { name: right_forward, motors: "x-x-x-" }
      - { name: roll_right,    motors: "+-+-x+" }
      - { name: roll_left,     motors: "-+-+x-" }

  # Fore and aft: the front pair with the bend, the hind pair alone, spread-and-twist for the back.
  - name: V2
    primitives:
      - { name: stand,           motors: "000000" }
      - { name: front_reach,     motors: "--xx-x" }
      - { name: front_tuck,      motors: "++xx+x" }
      - { name: hind_push,       motors: "xx++xx" }
      - { name: back_roll_right, motors: "--++x+" }
      - { name: back_roll_left,  motors: "--++x-" }

  # Symmetric legs, spine kept: leg postures leave the spine alone; the bend is never driven.
  - name: V3
    primitives:
      - { name: stand_legs,  motors: "0000xx" }
      - { name: tuck,        motors: "++++xx" }
      - { name: reach,       motors: "----xx" }
      - { name: spread,      motors: "--++xx" }
      - { name: spine_home,  motors: "xxxx00" }
      - { name: twist_right, motors: "0000x+" }
      - { name: twist_left,  motors: "0000x-" }

  # Complete postures: every motor set in every primitive (Flx = 0).
  - name: V4
    primitives:
      - { name: stand,           motors: "000000" }
      - { name: head_off,        motors: "++++-0" }
      - { name: roll_right,      motors: "+-+-0+" }
      - { name: roll_left,       motors: "-+-+0-" }
      - { name: back_roll_right, motors: "--++-+" }
      - { name: back_roll_left,  motors: "--++--" }

  # V4 with the bend left free in the back rolls: the least flexibility that still has some.
  - name: V5
    primitives:
      - { name: stand,           motors: "000000" }
      - { name: head_off,        motors: "++++-0" }
      - { name: roll_right,      motors: "+-+-0+" }
      - { name: roll_left,       motors: "-+-+0-" }
      - { name: back_roll_right, motors: "--++x+" }
      - { name: back_roll_left,  motors: "--++x-" }

  # Home-centred: each primitive moves one cluster away from home; the spine kept where harmless.
  - name: V6
    primitives:
      - { name: stand,       motors: "000000" }
      - { name: tuck,        motors: "++++0x" }
      - { name: reach,       motors: "----0x" }
      - { name: nose_up,     motors: "0000-x" }
      - { name: twist_right, motors: "00000+" }
      - { name: twist_left,  motors: "00000-" }
      - { name: spread,      motors: "--++xx" }
