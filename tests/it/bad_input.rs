//! Bad input, one case each: the real binary, in a folder of its own, must exit with code 2 and
//! a message that names the file (with line and column where there is one), says what is wrong
//! and what would be valid, and must leave every file in the folder as it was (no results, no
//! logs, no MUJOCO_LOG.TXT, no empty results folder).

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{self, EXPERIMENT, VOCABULARIES, with_line};

/// One bad input: the files to write (over the default `exp.yaml` and `vocabularies.yaml`), the
/// arguments, and what stderr must contain.
struct Case {
    name: &'static str,
    files: Vec<(&'static str, String)>,
    args: Vec<&'static str>,
    expect: Vec<&'static str>,
    /// Run before the snapshot, e.g. to leave results of another configuration.
    setup: Option<fn(&Path)>,
}

fn case(name: &'static str, files: Vec<(&'static str, String)>, expect: &[&'static str]) -> Case {
    Case {
        name,
        files,
        args: vec!["exp.yaml", "--out", "out"],
        expect: expect.to_vec(),
        setup: None,
    }
}

/// `exp.yaml` with one line replaced (see `common::EXPERIMENT` for the line numbers).
fn exp(line: usize, new: &str) -> Vec<(&'static str, String)> {
    vec![("exp.yaml", with_line(line, new))]
}

/// `vocabularies.yaml` with a text replaced.
fn vocab(from: &str, to: &str) -> Vec<(&'static str, String)> {
    assert!(VOCABULARIES.contains(from), "{from}");
    vec![("vocabularies.yaml", VOCABULARIES.replacen(from, to, 1))]
}

/// A copy of the repository's `mjcf/` under `mjcf/`, with a text of minidog6m.xml replaced,
/// and `exp.yaml` pointing at it.
fn mjcf(from: &str, to: &str) -> Vec<(&'static str, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    let read = |rel: &str| std::fs::read_to_string(root.join(rel)).unwrap();
    let robot = read("minidog6m.xml");
    assert!(robot.contains(from), "{from}");
    vec![
        ("mjcf/minidog6m.xml", robot.replace(from, to)),
        ("mjcf/heads/original.xml", read("heads/original.xml")),
        ("mjcf/heads/vertical.xml", read("heads/vertical.xml")),
        ("mjcf/heads/round.xml", read("heads/round.xml")),
        ("exp.yaml", with_line(15, "mjcf: mjcf")),
    ]
}

/// The repository's gait file.
fn gait() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments/gait.yaml"))
        .unwrap()
}

/// `exp.yaml` naming `gait.yaml`, the repository's gait with a text replaced.
fn gait_with(from: &str, to: &str) -> Vec<(&'static str, String)> {
    let g = gait();
    assert!(g.contains(from), "{from}");
    vec![
        ("exp.yaml", with_line(15, "gait: gait.yaml")),
        ("gait.yaml", g.replacen(from, to, 1)),
    ]
}

/// Inline vocabularies in `exp.yaml` (from line 10), V1's first motors as given.
fn inline(motors: &str) -> Vec<(&'static str, String)> {
    let body: String = VOCABULARIES
        .replacen("\"000000\"", motors, 1)
        .lines()
        .skip(1)
        .map(|l| format!("{l}\n"))
        .collect();
    exp(10, &format!("vocabularies:\n{}", body.trim_end()))
}

fn cases() -> Vec<Case> {
    vec![
        // ---- names with characters a terminal acts on ----
        case(
            "an experiment name with an ANSI escape",
            exp(1, "name: \"t\\e[31mred\""),
            &["exp.yaml:1:", "not a usable name"],
        ),
        case(
            "an experiment name with a right-to-left override",
            exp(1, "name: \"t\\u202Eevil\""),
            &["exp.yaml:1:", "not a usable name"],
        ),
        case(
            "a vocabulary name with a NUL",
            vocab("  - name: V2\n", "  - name: \"V\\0two\"\n"),
            &["vocabularies.yaml:8:", "V\\u{0}two", "control character"],
        ),
        case(
            "a primitive name with a NUL",
            vocab("{ name: tuck,", "{ name: \"tu\\0ck\","),
            &["vocabularies.yaml", "tu\\u{0}ck", "control character"],
        ),
        case(
            "a head name with an ANSI escape",
            exp(5, "  heads: [\"orig\\e[2Jinal\"]"),
            &["exp.yaml:5:"],
        ),
        // ---- YAML syntax ----
        case(
            "yaml: unclosed list",
            exp(5, "  heads: [original, round"),
            &["exp.yaml:6:", "':'"],
        ),
        case(
            "yaml: bad indentation",
            exp(9, "   hold_s: 0.5"),
            &[
                "exp.yaml:8:10",
                "'2 hold_s' is not a number",
                "from 1 to 12",
            ],
        ),
        case(
            "yaml: duplicate key",
            exp(3, "seed: 4\ngrid:"),
            &["exp.yaml:3:1", "seed"],
        ),
        case(
            "yaml: syntax error in an included file",
            vocab("  - name: V2\n", "  - name: V2\n   - {"),
            &["vocabularies.yaml:"],
        ),
        // ---- unknown keys at every level ----
        case(
            "unknown key at the top",
            exp(14, "loging: none"),
            &[
                "exp.yaml:14:1",
                "unknown key 'loging'; did you mean 'logging'? valid keys:",
            ],
        ),
        case(
            "unknown key in grid",
            exp(5, "  head: [original]"),
            &["exp.yaml:5:3", "head", "heads"],
        ),
        case(
            "unknown key in search",
            exp(8, "  deph: 2"),
            &[
                "exp.yaml:8:3",
                "unknown key 'deph' in search; did you mean 'depth'?",
            ],
        ),
        case(
            "unknown key in learning",
            exp(13, "  episodes: 10\n  epsilonn: 0.3"),
            &["exp.yaml:14:3", "epsilonn", "epsilon"],
        ),
        case(
            "unknown field in a parameter override",
            exp(15, "knockdown:\n  force: 3"),
            &[
                "exp.yaml:16:",
                "unknown key 'force' in knockdown; did you mean 'force_n'?",
            ],
        ),
        case(
            "unknown key in physics",
            exp(15, "physics:\n  timestp: 0.001"),
            &["exp.yaml:16:3", "timestp", "timestep", "memory_bytes"],
        ),
        case(
            "unknown key in one head's physics",
            exp(
                15,
                "physics:\n  heads:\n    round: { timestep: 0.001, arena: 5 }",
            ),
            &["exp.yaml:17:", "arena", "memory_bytes"],
        ),
        case(
            "unknown key in the gait file",
            vec![
                ("exp.yaml", with_line(15, "gait: gait.yaml")),
                ("gait.yaml", format!("{}stride: 3\n", gait())),
            ],
            &["gait.yaml:", "unknown key 'stride';", "valid keys:"],
        ),
        case(
            "unknown key in a vocabulary",
            vocab("  - name: V1\n", "  - name: V1\n    colour: red\n"),
            &["vocabularies.yaml:3:5", "colour", "primitives"],
        ),
        case(
            "unknown key in a primitive",
            vocab("{ name: tuck,  motors:", "{ name: tuck,  motor:"),
            &["vocabularies.yaml:5:", "motor", "motors"],
        ),
        // ---- wrong types ----
        case(
            "wrong type: seed",
            exp(2, "seed: abc"),
            &[
                "exp.yaml:2:7",
                "'abc' is not a number",
                "valid: a whole number",
            ],
        ),
        case(
            "wrong type: a list given a name",
            exp(5, "  heads: original"),
            &["exp.yaml:5:10", "grid.heads", "expected a list"],
        ),
        case(
            "wrong type: a flag",
            exp(11, "learning:\n  enabled: maybe"),
            &[
                "exp.yaml:12:12",
                "'maybe' is not true or false",
                "valid: true, false",
            ],
        ),
        // ---- unknown names ----
        case(
            "unknown vocabulary",
            exp(4, "  vocabularies: [V1, V9]"),
            &["exp.yaml:4:", "V9", "defined: V1, V2"],
        ),
        case(
            "unknown head",
            exp(5, "  heads: [original, square]"),
            &["exp.yaml:5:", "square", "original", "vertical", "round"],
        ),
        case(
            "unknown ground",
            exp(6, "  grounds: [flat, sideways]"),
            &["exp.yaml:6:", "sideways", "valid grounds", "up22", "left30"],
        ),
        case(
            "unknown head in physics",
            exp(15, "physics:\n  heads:\n    square: { timestep: 0.001 }"),
            &["exp.yaml:17:", "square", "original", "vertical", "round"],
        ),
        // ---- primitives and vocabularies ----
        case(
            "primitive with five motors",
            vocab("\"++++xx\"", "\"++++x\""),
            &["vocabularies.yaml:5:", "++++x", "6"],
        ),
        case(
            "primitive with an invalid motor value",
            vocab("\"++++xx\"", "\"++y+xx\""),
            &["vocabularies.yaml:5:", "position 3", "'y'"],
        ),
        case(
            "vocabulary with too few primitives",
            vocab("      - { name: roll,  motors: \"+-+-x+\" }\n", ""),
            &["vocabularies.yaml:2:", "V1", "3 primitives", "4 to 8"],
        ),
        case(
            "vocabulary with the same motors twice",
            vocab("\"+-+-x+\"", "\"----xx\""),
            &["vocabularies.yaml:2:", "reach", "roll", "----xx"],
        ),
        // ---- the grid ----
        case(
            "empty grid axis",
            exp(6, "  grounds: []"),
            &["exp.yaml:6:", "grid.grounds is empty", "valid grounds"],
        ),
        case(
            "duplicate cell: a vocabulary listed twice",
            exp(4, "  vocabularies: [V1, V2, V1]"),
            &[
                "exp.yaml:4:26",
                "'V1' is listed twice",
                "each vocabulary once",
            ],
        ),
        case(
            "a ground not written in its one name",
            exp(6, "  grounds: [flat, up22, up22.5]"),
            &[
                "exp.yaml:6:",
                "ground 'up22.5' is written 'up22'",
                "22 means 22.5°",
            ],
        ),
        case(
            "a ground written with leading zeros",
            exp(6, "  grounds: [flat, up022]"),
            &["exp.yaml:6:", "ground 'up022' is written 'up22.0'"],
        ),
        case(
            "a ground whose angle is a subnormal number",
            exp(6, "  grounds: [flat, up1e-320]"),
            &[
                "exp.yaml:6:",
                "unknown ground 'up1e-320'",
                "at most three decimals",
            ],
        ),
        case(
            "duplicate cell: the same ground twice",
            exp(6, "  grounds: [flat, up22, up22]"),
            &["exp.yaml:6:", "up22", "listed twice"],
        ),
        // ---- numbers out of range ----
        case(
            "zero duration",
            exp(9, "  hold_s: 0"),
            &["exp.yaml:9:11", "0 s is not positive", "valid: a positive"],
        ),
        case(
            "negative duration",
            exp(9, "  hold_s: -0.5"),
            &["exp.yaml:9:11", "-0.5", "not positive"],
        ),
        case(
            "NaN duration",
            exp(9, "  hold_s: .nan"),
            &["exp.yaml:9:11", ".nan", "positive, finite"],
        ),
        case(
            "infinite duration",
            exp(9, "  hold_s: .inf"),
            &["exp.yaml:9:11", "inf", "finite"],
        ),
        case(
            "zero duration in an override",
            exp(15, "criteria:\n  run_s: 0"),
            &["exp.yaml:16:", "criteria.run_s", "positive"],
        ),
        case(
            "stillness window longer than the robot remembers",
            exp(15, "criteria:\n  still_for_s: 0.5"),
            &[
                "exp.yaml:16:",
                "criteria.still_for_s",
                "50 control ticks",
                "at most",
            ],
        ),
        case(
            "slope too steep",
            exp(6, "  grounds: [flat, up75]"),
            &["exp.yaml:6:", "up75", "below 60"],
        ),
        case(
            "negative slope",
            exp(6, "  grounds: [flat, up-10]"),
            &["exp.yaml:6:", "up-10", "valid grounds"],
        ),
        case(
            "NaN seed",
            exp(2, "seed: .nan"),
            &["exp.yaml:2:7", "valid: a whole number"],
        ),
        case(
            "negative seed",
            exp(2, "seed: -1"),
            &["exp.yaml:2:7", "-1 is out of range", "from 0 to"],
        ),
        case(
            "learning rate above 1",
            exp(13, "  episodes: 10\n  alpha: 1.5"),
            &["exp.yaml:14:10", "1.5", "[0, 1]"],
        ),
        case(
            "negative exploration rate",
            exp(13, "  episodes: 10\n  epsilon: -0.1"),
            &["exp.yaml:14:12", "-0.1", "[0, 1]"],
        ),
        case(
            "NaN discount",
            exp(13, "  episodes: 10\n  gamma: .nan"),
            &["exp.yaml:14:10", ".nan", "from 0 to 1"],
        ),
        case(
            "zero learning episodes",
            exp(13, "  episodes: 0"),
            &["exp.yaml:13:13", "0", "from 1 to"],
        ),
        case(
            "a 5 MB key",
            vec![(
                "exp.yaml",
                format!("name: t\nseed: 3\n{}: 1\n", "k".repeat(5_000_000)),
            )],
            &["exp.yaml:3:1", "longer than 1024 characters"],
        ),
        case(
            "a seed beyond 64 bits",
            exp(2, "seed: 99999999999999999999999"),
            &[
                "exp.yaml:2:7",
                "99999999999999999999999 is out of range",
                "from 0 to",
            ],
        ),
        case(
            "a depth beyond 64 bits",
            exp(8, "  depth: 99999999999999999999999"),
            &["exp.yaml:8:10", "99999999999999999999999", "from 1 to 12"],
        ),
        case(
            "zero timestep",
            exp(15, "physics:\n  timestep: 0"),
            &["exp.yaml:16:13", "not positive"],
        ),
        case(
            "a timestep override beyond <option timestep>'s range",
            exp(15, "physics:\n  timestep: 1e308"),
            &[
                "exp.yaml:16:13",
                "timestep 1e308 s is too long",
                "at most 1, as for <option timestep>",
            ],
        ),
        case(
            "a per-head timestep override beyond <option timestep>'s range",
            exp(15, "physics:\n  heads:\n    round: { timestep: 2 }"),
            &["exp.yaml:17:24", "timestep 2 s is too long", "at most 1"],
        ),
        case(
            "a memory override beyond <size memory>'s range",
            exp(15, "physics:\n  memory_bytes: 2147483648"),
            &["exp.yaml:16:", "memory_bytes", "2147483648"],
        ),
        case(
            "depth out of range",
            exp(8, "  depth: 13"),
            &["exp.yaml:8:10", "13", "from 1 to 12"],
        ),
        case(
            "depth that would take days",
            exp(8, "  depth: 12"),
            &[
                "exp.yaml",
                "would take about",
                "days",
                "search.depth",
                "--allow-long-run",
            ],
        ),
        // ---- text that YAML would read as something else ----
        case(
            "unquoted motors: a number",
            vocab("motors: \"000000\" }", "motors: 000000 }"),
            &[
                "vocabularies.yaml:4:32",
                "motors 000000 is read by YAML as the number 0",
                "quote it: '000000'",
            ],
        ),
        case(
            "unquoted motors: a boolean",
            vocab("\"++++xx\"", "true"),
            &[
                "vocabularies.yaml:5:32",
                "motors true is read by YAML as the boolean true",
                "quote it: 'true'",
            ],
        ),
        case(
            "unquoted motors: null",
            vocab("\"++++xx\"", "~"),
            &[
                "vocabularies.yaml:5:32",
                "motors ~",
                "null",
                "quote it: '~'",
            ],
        ),
        case(
            "unquoted motors: inline, not finite",
            inline(".inf"),
            &["exp.yaml:13:32", "motors .inf", "quote it: '.inf'"],
        ),
        case(
            "empty motors",
            vocab("motors: \"000000\" }", "motors: }"),
            &["vocabularies.yaml:4:", "motors has no value", "in quotes"],
        ),
        case(
            "duplicate key in a primitive",
            vocab("{ name: tuck,", "{ name: tuck, name: fold,"),
            &[
                "vocabularies.yaml:5:",
                "the key 'name' appears twice",
                "keep one",
            ],
        ),
        case(
            "numeric vocabulary name",
            vocab("  - name: V2\n", "  - name: 1e3\n"),
            &[
                "vocabularies.yaml:8:11",
                "vocabulary name 1e3 is read by YAML as the number 1000",
                "quote it: '1e3'",
            ],
        ),
        case(
            "numeric primitive name",
            vocab("{ name: tuck,", "{ name: 0x10,"),
            &[
                "vocabularies.yaml:5:17",
                "primitive name 0x10 is read by YAML as the number 16",
                "quote it: '0x10'",
            ],
        ),
        // ---- every parameter section's ranges ----
        case(
            "gait: NaN frequency",
            gait_with("frequency_hz: 3.8", "frequency_hz: .nan"),
            &[
                "gait.yaml:12:49",
                "front_left.frequency_hz .nan is not a finite number",
                "above 0 to 20 Hz",
            ],
        ),
        case(
            "gait: zero frequency",
            gait_with("frequency_hz: 3.8", "frequency_hz: 0"),
            &["gait.yaml:12:49", "frequency_hz 0 Hz is out of range"],
        ),
        case(
            "gait: negative frequency",
            gait_with("frequency_hz: 7.6", "frequency_hz: -7.6"),
            &["gait.yaml:16:", "bend.frequency_hz -7.6 Hz is out of range"],
        ),
        case(
            "gait: huge amplitude",
            gait_with("amplitude_deg: 20", "amplitude_deg: 1e308"),
            &[
                "gait.yaml:16:31",
                "bend.amplitude_deg 1e308 degrees is out of range",
                "from 0 to 90 degrees",
            ],
        ),
        case(
            "gait: infinite offset",
            gait_with(
                "twist:       { amplitude_deg: 0,  frequency_hz: 3.8, offset_deg: 0,",
                "twist:       { amplitude_deg: 0,  frequency_hz: 3.8, offset_deg: .inf,",
            ),
            &[
                "gait.yaml:17:66",
                "twist.offset_deg .inf is not a finite number",
                "-90 to 90",
            ],
        ),
        case(
            "gait: a text for a number",
            gait_with("phase_deg: 107", "phase_deg: late"),
            &[
                "gait.yaml:14:",
                "hind_left.phase_deg late is a text, not a number",
            ],
        ),
        case(
            "servo: zero speed",
            exp(15, "servo:\n  speed_rad_s: 0"),
            &[
                "exp.yaml:16:16",
                "servo.speed_rad_s 0 rad/s is out of range",
                "above 0 to 1000 rad/s",
            ],
        ),
        case(
            "servo: NaN control period",
            exp(15, "servo:\n  control_period_s: .nan"),
            &[
                "exp.yaml:16:21",
                "servo.control_period_s .nan is not a finite number",
            ],
        ),
        case(
            "knockdown: huge force",
            exp(15, "knockdown:\n  force_n: [5, 1e308]"),
            &[
                "exp.yaml:16:12",
                "knockdown.force_n [5, 1e308] is out of range",
                "0 <= low <= high <= 1000 N",
            ],
        ),
        case(
            "knockdown: a fraction of a push",
            exp(15, "knockdown:\n  max_pushes: 1.5"),
            &[
                "exp.yaml:16:15",
                "knockdown.max_pushes 1.5 must be a whole number, e.g. 2",
            ],
        ),
        case(
            "knockdown: a number for a choice",
            exp(15, "knockdown:\n  reflex: 5"),
            &[
                "exp.yaml:16:11",
                "knockdown.reflex 5 is a number",
                "valid: mid, hold_gait",
            ],
        ),
        case(
            "criteria: negative tilt",
            exp(15, "criteria:\n  max_tilt_deg: -5"),
            &[
                "exp.yaml:16:17",
                "criteria.max_tilt_deg -5 degrees is out of range",
            ],
        ),
        case(
            "criteria: speeds are a pair of speeds",
            exp(15, "criteria:\n  still_speed: [1, 2, 3]"),
            &[
                "exp.yaml:16:16",
                "criteria.still_speed [1, 2, 3] is not two numbers",
                "m/s",
                "rad/s",
            ],
        ),
        case(
            "learning: too many seeds",
            exp(12, "  seeds: 20000"),
            &[
                "exp.yaml:12:10",
                "learning.seeds 20000 is out of range",
                "from 1 to 10000",
            ],
        ),
        case(
            "learning: infinite discount",
            exp(13, "  episodes: 10\n  gamma: .inf"),
            &[
                "exp.yaml:14:10",
                ".inf is not a finite number",
                "from 0 to 1",
            ],
        ),
        // ---- durations shorter than a control tick ----
        case(
            "hold shorter than a tick",
            exp(9, "  hold_s: 1e-300"),
            &[
                "exp.yaml:9:11",
                "search.hold_s 1e-300 s is shorter than one control tick (0.01 s, \
                 servo.control_period_s)",
            ],
        ),
        case(
            "settling shorter than a tick",
            exp(15, "criteria:\n  settle_s: 0.001"),
            &[
                "exp.yaml:16:13",
                "criteria.settle_s 0.001 s is shorter than one control tick",
            ],
        ),
        case(
            "nudge shorter than a longer tick",
            exp(
                15,
                "servo:\n  control_period_s: 0.05\nknockdown:\n  nudge_s: 0.02",
            ),
            &[
                "exp.yaml:18:12",
                "knockdown.nudge_s 0.02 s",
                "(0.05 s, servo.control_period_s)",
            ],
        ),
        // ---- messages in the user's words ----
        case(
            "duplicate key in a section",
            exp(8, "  depth: 2\n  depth: 3"),
            &[
                "exp.yaml:9:3",
                "the key 'depth' appears twice in search; keep one",
            ],
        ),
        case(
            "several YAML documents",
            vec![("exp.yaml", format!("{EXPERIMENT}---\n{EXPERIMENT}"))],
            &["exp.yaml:", "a second YAML document", "remove the --- line"],
        ),
        case(
            "deep nesting",
            exp(
                15,
                &format!("criteria:\n  run_s: {}{}", "[".repeat(70), "]".repeat(70)),
            ),
            &[
                "exp.yaml:",
                "nests lists and mappings deeper than 64 levels",
            ],
        ),
        case(
            "a list for the logging level",
            exp(14, "logging: [all]"),
            &[
                "exp.yaml:14:10",
                "a list is not a logging level",
                "valid: none, solutions, all",
            ],
        ),
        case(
            "a mapping for a head",
            exp(5, "  heads: [original, { a: 1 }]"),
            &[
                "exp.yaml:5:21",
                "a mapping is not a head",
                "valid: original, vertical, round",
            ],
        ),
        case(
            "a mapping expected, a number given",
            exp(11, "learning: 5"),
            &["exp.yaml:11:11", "learning: expected a mapping"],
        ),
        case(
            "an empty name",
            exp(1, "name: ~"),
            &["exp.yaml:1:7", "name: an empty value"],
        ),
        case(
            "a name of 101 characters",
            vec![(
                "exp.yaml",
                with_line(1, &format!("name: {}", "n".repeat(101))),
            )],
            &["exp.yaml:1:7", "(101 characters)", "at most 100 characters"],
        ),
        case(
            "a fractional depth",
            exp(8, "  depth: 1.0"),
            &[
                "exp.yaml:8:10",
                "search.depth must be a whole number, e.g. 1",
            ],
        ),
        case(
            "a list for a duration",
            exp(9, "  hold_s: [1]"),
            &["exp.yaml:9:11", "a list is not a number"],
        ),
        case(
            "a 1 MB bad value",
            vec![(
                "exp.yaml",
                with_line(2, &format!("seed: {}", "7x".repeat(500_000))),
            )],
            &["exp.yaml:2:7", "…(1000000 characters)", "is not a number"],
        ),
        // ---- files and folders ----
        Case {
            args: vec!["nothere.yaml", "--out", "out"],
            ..case(
                "missing experiment file",
                vec![],
                &[
                    "nothere.yaml",
                    "cannot read the experiment file",
                    "No such file",
                ],
            )
        },
        Case {
            args: vec!["smoke.yaml"],
            ..case(
                "experiment file named without its folder",
                vec![("experiments/smoke.yaml", EXPERIMENT.to_owned())],
                &[
                    "smoke.yaml: cannot read the experiment file",
                    "did you mean experiments/smoke.yaml?",
                ],
            )
        },
        Case {
            args: vec!["check", "nothere.yaml"],
            ..case(
                "missing experiment file (check)",
                vec![],
                &["nothere.yaml", "cannot read the experiment file"],
            )
        },
        case(
            "missing included vocabularies file",
            exp(10, "vocabularies: nothere.yaml"),
            &[
                "exp.yaml:10:",
                "nothere.yaml",
                "cannot read",
                "relative to this file",
            ],
        ),
        case(
            "missing MJCF folder",
            exp(15, "mjcf: nothere"),
            &[
                "exp.yaml:15:7",
                "nothere",
                "minidog6m.xml",
                "heads/round.xml",
            ],
        ),
        case(
            "malformed MJCF",
            mjcf("<actuator>", "<actuator"),
            &["mjcf", "minidog6m.xml", "XML"],
        ),
        // ---- MJCF naming files the runner does not load (and so cannot hash) ----
        case(
            "an MJCF include the runner does not supply",
            mjcf(
                "<include file=\"ground.xml\"/>",
                "<include file=\"ground.xml\"/><include file=\"extra.xml\"/>",
            ),
            &[
                "minidog6m.xml:46:",
                "<include file=\"extra.xml\">",
                "inline",
            ],
        ),
        case(
            "an MJCF mesh file",
            mjcf(
                "<worldbody>",
                "<asset><mesh name=\"m\" file=\"m.stl\"/></asset><worldbody>",
            ),
            &[
                "minidog6m.xml:",
                "<mesh file=\"m.stl\">",
                "not in the config hash",
            ],
        ),
        case(
            "a file named in MJCF the runner's XML parser cannot read",
            mjcf(
                "<worldbody>",
                "<asset><mesh name=\"m\" file=\"m.stl\"/></asset><worldbody a=\"1\" a=\"2\">",
            ),
            &[
                "minidog6m.xml:",
                "file=\"m.stl\" in XML the runner cannot read",
                "config hash",
            ],
        ),
        case(
            "an MJCF texture file written with spaces around '='",
            mjcf(
                "<worldbody>",
                "<asset><texture name=\"t\" type=\"2d\" file = 't.png'/></asset><worldbody>",
            ),
            &[
                "minidog6m.xml:",
                "<texture file=\"t.png\">",
                "not in the config hash",
            ],
        ),
        case(
            "an include in a head file",
            mjcf("<actuator>", "<actuator>")
                .into_iter()
                .map(|(p, t)| {
                    if p == "mjcf/heads/round.xml" {
                        (
                            p,
                            t.replacen("<mujoco>", "<mujoco><include file=\"more.xml\"/>", 1),
                        )
                    } else {
                        (p, t)
                    }
                })
                .collect(),
            &["heads/round.xml:", "<include file=\"more.xml\">"],
        ),
        case(
            "MJCF without a required joint",
            mjcf("<joint name=\"bend\"", "<joint name=\"bow\"")
                .into_iter()
                .map(|(p, t)| (p, t.replace("joint=\"bend\"", "joint=\"bow\"")))
                .collect(),
            &["exp.yaml: mjcf:", "incomplete", "joint named 'bend'"],
        ),
        case(
            "MJCF without a required actuator",
            mjcf("<position name=\"twist\"", "<position name=\"spin\""),
            &["incomplete", "actuator named 'twist'"],
        ),
        Case {
            args: vec!["exp.yaml", "--out", "afile/out"],
            ..case(
                "output folder that cannot be written",
                vec![("afile", "not a folder\n".into())],
                &["afile/out", "Not a directory"],
            )
        },
        Case {
            args: vec!["exp.yaml", "--out", "elsewhere"],
            ..case(
                "output folder that is not a results folder",
                vec![("elsewhere/notes.txt", "mine\n".into())],
                &["elsewhere", "not a results folder", "--out"],
            )
        },
        Case {
            setup: Some(earlier_results),
            ..case(
                "results from another configuration",
                exp(2, "seed: 4"),
                &["out", "another configuration", "--fresh", "--out"],
            )
        },
        Case {
            args: vec!["exp.yaml", "--out", "out", "--jobs", "0"],
            ..case("zero jobs on the command line", vec![], &["--jobs", "0"])
        },
        // ---- inputs that never end, or are too large (refused before reading) ----
        Case {
            args: vec!["fifo.yaml", "--out", "out"],
            setup: Some(|d| fifo(d, "fifo.yaml")),
            ..case(
                "a FIFO as the experiment file",
                vec![],
                &["fifo.yaml", "not a regular file (a FIFO)"],
            )
        },
        Case {
            args: vec!["check", "/dev/urandom"],
            ..case(
                "a device as the experiment file (check)",
                vec![],
                &["/dev/urandom", "not a regular file (a character device)"],
            )
        },
        Case {
            args: vec!["adir.yaml", "--out", "out"],
            setup: Some(|d| std::fs::create_dir(d.join("adir.yaml")).unwrap()),
            ..case(
                "a directory as the experiment file",
                vec![],
                &["adir.yaml", "not a regular file (a directory)"],
            )
        },
        case(
            "/dev/zero as the gait file",
            exp(15, "gait: /dev/zero"),
            &[
                "exp.yaml:15:",
                "/dev/zero",
                "not a regular file (a character device)",
            ],
        ),
        Case {
            setup: Some(|d| fifo(d, "voc.fifo")),
            ..case(
                "a FIFO as the vocabularies file",
                exp(10, "vocabularies: voc.fifo"),
                &["exp.yaml:10:", "voc.fifo", "not a regular file (a FIFO)"],
            )
        },
        Case {
            setup: Some(|d| {
                let f = std::fs::File::create(d.join("vocabularies.yaml")).unwrap();
                f.set_len(65 << 20).unwrap();
            }),
            ..case(
                "a vocabularies file over 64 MiB",
                vec![],
                &["vocabularies.yaml", "larger than 64 MiB"],
            )
        },
        Case {
            setup: Some(|d| {
                std::fs::write(d.join("exp.yaml"), b"name: t\nseed: 3 # caf\xe9\n").unwrap()
            }),
            ..case(
                "an experiment file that is not UTF-8",
                vec![],
                &["exp.yaml", "2:14: not UTF-8", "offset 21"],
            )
        },
        Case {
            setup: Some(|d| {
                std::fs::create_dir_all(d.join("mjcf/heads")).unwrap();
                fifo(d, "mjcf/heads/round.xml");
            }),
            ..case(
                "a FIFO in the MJCF folder",
                mjcf("<actuator>", "<actuator>")
                    .into_iter()
                    .filter(|(p, _)| *p != "mjcf/heads/round.xml")
                    .collect(),
                &["heads/round.xml", "not a regular file (a FIFO)"],
            )
        },
        Case {
            args: vec!["replay", "log.mcap"],
            setup: Some(|d| fifo(d, "log.mcap")),
            ..case(
                "a FIFO as the replayed log",
                vec![],
                &["log.mcap", "not a regular file (a FIFO)"],
            )
        },
        Case {
            args: vec!["search", "--vocabulary", "V1", "--from", "states.json"],
            setup: Some(|d| fifo(d, "states.json")),
            ..case(
                "a FIFO as the exported initial states",
                vec![],
                &["states.json", "not a regular file (a FIFO)"],
            )
        },
    ]
}

/// Makes a FIFO at `dir/rel` (reading it would wait for a writer forever).
fn fifo(dir: &Path, rel: &str) {
    let status = Command::new("mkfifo").arg(dir.join(rel)).status().unwrap();
    assert!(status.success(), "mkfifo {rel}");
}

/// Leaves results of the default experiment (fake computer, fast) in `out/`.
fn earlier_results(dir: &Path) {
    std::fs::write(dir.join("exp.yaml"), EXPERIMENT).unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_runner"))
        .current_dir(dir)
        .args(["exp.yaml", "--out", "out", "--quiet"])
        .env("RUNNER_FAKE_CELLS", "sleep_ms=0")
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    assert!(dir.join("out/cells/V1_original_flat.json").exists());
}

/// Wordings of serde, serde-saphyr and serde_json that speak of the code, not the file (an
/// option to set, a function to call, a Rust type); no message may contain them.
const LIBRARY_PHRASES: &[&str] = &[
    "DuplicateKeyPolicy",
    "from_str_multiple",
    "budget breached",
    "externally tagged",
    "invalid type:",
    "invalid value:",
    "expected u64",
    "expected u32",
    "expected f64",
    "u128",
    "Option<String>",
    "string scalar",
    "mapping start",
    "configured policy",
    "unknown variant",
    "unknown field",
    "expected one of",
];

/// Every entry under `dir`: folders (as `None`) and files with their bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Option<Vec<u8>>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Option<Vec<u8>>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            let t = std::fs::symlink_metadata(&p).unwrap().file_type();
            if t.is_dir() {
                out.insert(rel, None);
                walk(root, &p, out);
            } else if t.is_file() {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            } else {
                // A FIFO or other special file of a case: never read (it would block).
                out.insert(rel, Some(b"<special file>".to_vec()));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Runs the binary with a time limit (a bad input that slipped through would start the grid).
fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String, String) {
    common::run_with_deadline(dir, args, Duration::from_secs(120))
}

fn check(case: &Case) -> Result<(), String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("vocabularies.yaml"), VOCABULARIES).unwrap();
    std::fs::write(dir.path().join("exp.yaml"), EXPERIMENT).unwrap();
    if let Some(setup) = case.setup {
        setup(dir.path());
    }
    for (path, text) in &case.files {
        let path = dir.path().join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let before = snapshot(dir.path());
    let (code, stdout, stderr) = run(dir.path(), &case.args);
    if std::env::var_os("SHOW_ERRORS").is_some() {
        eprintln!(
            "{}:\n  {}",
            case.name,
            stderr.trim_end().replace('\n', "\n  ")
        );
    }
    let mut wrong = Vec::new();
    if code != Some(2) {
        wrong.push(format!("exit code {code:?}, not 2"));
    }
    if !stdout.is_empty() {
        wrong.push(format!("stdout is not empty: {stdout}"));
    }
    if !stderr.starts_with("error: ") {
        wrong.push("stderr does not start with 'error: '".into());
    }
    if stderr.contains("panicked") {
        wrong.push("a panic".into());
    }
    for e in &case.expect {
        if !stderr.contains(e) {
            wrong.push(format!("no '{e}' in the message"));
        }
    }
    for phrase in LIBRARY_PHRASES {
        if stderr.contains(phrase) {
            wrong.push(format!("a library phrase in the message: '{phrase}'"));
        }
    }
    if stderr.len() > 2500 {
        wrong.push(format!("stderr is {} bytes long", stderr.len()));
    }
    // Nothing the terminal would act on: no control character but the newline, no
    // bidirectional override (a name is shown escaped, never raw).
    let acted_on = |c: char| {
        (c.is_control() && c != '\n')
            || ('\u{202a}'..='\u{202e}').contains(&c)
            || ('\u{2066}'..='\u{2069}').contains(&c)
    };
    if let Some(c) = stderr.chars().find(|&c| acted_on(c)) {
        wrong.push(format!("a raw {c:?} in the message"));
    }
    let after = snapshot(dir.path());
    if after != before {
        let changed: Vec<&String> = before
            .keys()
            .chain(after.keys())
            .filter(|k| before.get(*k) != after.get(*k))
            .collect();
        wrong.push(format!("files changed: {changed:?}"));
    }
    if wrong.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}: {}\n  stderr: {stderr}",
            case.name,
            wrong.join("; ")
        ))
    }
}

#[test]
fn every_bad_input_exits_2_with_a_located_message_and_writes_nothing() {
    let cases = cases();
    assert!(cases.len() >= 25, "{} cases", cases.len());
    // Two at a time (each case is one process of the binary, mostly waiting on start-up).
    let next = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(c) = cases.get(i) else { break };
                    if let Err(e) = check(c) {
                        failures.lock().unwrap().push((i, e));
                    }
                }
            });
        }
    });
    let mut failures = failures.into_inner().unwrap();
    failures.sort();
    let failures: Vec<String> = failures.into_iter().map(|(_, e)| e).collect();
    assert!(
        failures.is_empty(),
        "{} of {} cases wrong:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// The long-run guard is a guard, not a wall: `runner check` shows the estimate, and with
/// `--allow-long-run` the run starts (the test stops it once its results folder exists).
#[test]
fn a_long_run_starts_when_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    common::write_experiment(dir.path(), &with_line(8, "  depth: 12"));
    let (code, stdout, stderr) = run(dir.path(), &["check", "exp.yaml"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stdout.contains("days") || stdout.contains("years"),
        "{stdout}"
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_runner"))
        .current_dir(dir.path())
        .args(["exp.yaml", "--out", "out", "--allow-long-run", "--quiet"])
        .env_remove("RUNNER_FAKE_CELLS")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let started = loop {
        if dir.path().join("out/experiment.json").exists() {
            break true;
        }
        if child.try_wait().unwrap().is_some() || start.elapsed() > Duration::from_secs(60) {
            break false;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    child.kill().unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(started, "{}", String::from_utf8_lossy(&out.stderr));
}

/// Every committed experiment (the files of experiments/ with a grid) loads: the ranges admit
/// every value the repository uses.
#[test]
fn every_committed_experiment_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    let mut loaded = Vec::new();
    // experiments/ and its folders (the physics multiverse's variants).
    let mut paths: Vec<std::path::PathBuf> = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            paths.extend(std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().path()));
        } else {
            paths.push(path);
        }
    }
    for path in paths {
        let text = std::fs::read_to_string(&path).unwrap();
        if path.extension().is_some_and(|x| x == "yaml") && text.contains("\ngrid:") {
            if let Err(err) = minidog::experiment::Experiment::load(&path) {
                panic!("{}: {err}", path.display());
            }
            loaded.push(path.file_name().unwrap().to_string_lossy().into_owned());
        }
    }
    loaded.sort();
    assert!(loaded.len() >= 6 + 24, "{loaded:?}");
    assert!(loaded.contains(&"joint_4.yaml".to_owned()), "{loaded:?}");
    assert!(loaded.contains(&"full_grid.yaml".to_owned()), "{loaded:?}");
}
