//! The physics multiverse (docs/physics.md). The robot's physical parameters an experiment's
//! `physics:` may set: each writes the compiled model's field it names, its baseline value
//! leaves the simulation bitwise as the MJCF's own, another value changes the motion, and the
//! experiment file range-checks it and hashes it only when set. And `runner physics generate`:
//! the committed variant files are what the design generates.

use std::sync::Arc;

use minidog::mujoco::ObjType;
use minidog::robot::gait::GaitParams;
use minidog::robot::model::{BodyParams, MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, MOTORS, Robot};

fn model(body: BodyParams) -> Arc<RobotModel> {
    let overrides = PhysicsOverrides {
        body,
        ..PhysicsOverrides::default()
    };
    Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            Head::Original,
            Ground::FLAT,
            overrides,
        )
        .unwrap(),
    )
}

/// The bits of qpos after `seconds` of the gait from the spawn.
fn gait_run(model: &Arc<RobotModel>, seconds: f64) -> Vec<u64> {
    let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let gait = GaitParams::builtin();
    let ticks = (seconds / robot.tick_seconds()).round() as u64;
    for _ in 0..ticks {
        robot.set_targets(gait.targets(robot.time()));
        robot.tick().unwrap();
    }
    robot.data().qpos().iter().map(|v| v.to_bits()).collect()
}

/// Each parameter but the contact's by itself at `value(name)`.
fn one_at_a_time(value: fn(&str) -> f64) -> Vec<(&'static str, BodyParams)> {
    BodyParams::NAMES
        .into_iter()
        .enumerate()
        .filter(|(_, name)| *name != "contact_timeconst")
        .map(|(i, name)| {
            let mut p = BodyParams::default();
            *p.fields_mut()[i] = Some(value(name));
            (name, p)
        })
        .collect()
}

/// The MJCF's own values (docs/model.md).
fn baseline(name: &str) -> f64 {
    match name {
        "friction" => 1.0,
        "servo_kp" => 15.0,
        "servo_kv" => 0.2,
        "servo_torque" => 1.5,
        "armature" => 0.002,
        "joint_damping" => 0.05,
        "leg_spring" => 600.0,
        "head_mass" => 0.12,
        _ => unreachable!(),
    }
}

#[test]
fn baseline_values_simulate_bitwise_as_the_mjcf_and_others_change_the_motion() {
    let reference = gait_run(&model(BodyParams::default()), 1.0);
    for (name, params) in one_at_a_time(baseline) {
        assert_eq!(
            gait_run(&model(params), 1.0),
            reference,
            "{name} at its baseline"
        );
    }
    for (name, params) in one_at_a_time(|n| 1.5 * baseline(n)) {
        assert_ne!(gait_run(&model(params), 1.0), reference, "{name} × 1.5");
    }
    // Contacts: every geom at the model's mixed time constant moves as the model does (to
    // rounding: 0.5·0.004 + 0.5·0.02 is 0.012 within an ulp); a softer contact sinks deeper.
    let soft = model(BodyParams {
        contact_timeconst: Some(0.024),
        ..BodyParams::default()
    });
    assert_ne!(gait_run(&soft, 1.0), reference);
}

#[test]
fn each_parameter_writes_the_field_it_names() {
    let base = model(BodyParams::default());
    let changed = model(BodyParams {
        friction: Some(0.6),
        servo_kp: Some(30.0),
        servo_kv: Some(0.4),
        servo_torque: Some(2.0),
        armature: Some(0.004),
        joint_damping: Some(0.1),
        leg_spring: Some(1200.0),
        head_mass: Some(0.16),
        contact_timeconst: Some(0.006),
    });
    let m = &changed.model;
    for motor in MOTORS {
        let actuator = m.id(ObjType::Actuator, motor.joint_name()).unwrap();
        assert_eq!(m.position_gains(actuator), (30.0, 0.4), "{motor:?}");
        assert_eq!(
            base.model.position_gains(actuator),
            (15.0, 0.2),
            "{motor:?}"
        );
        let joint = m.id(ObjType::Joint, motor.joint_name()).unwrap();
        let dof = m.jnt_dofadr()[joint] as usize;
        assert_eq!(m.dof_armature_damping(dof), (0.004, 0.1), "{motor:?}");
    }
    // The head's mass, and the total by as much; the head's centre of mass stays.
    let head = m.id(ObjType::Body, "head").unwrap();
    assert_eq!(m.body_mass()[head], 0.16);
    let total = |model: &RobotModel| model.model.body_mass().iter().sum::<f64>();
    assert!((total(&changed) - total(&base) - 0.04).abs() < 1e-12);
    let scale = 0.16 / 0.12;
    for k in 0..3 {
        let (a, b) = (
            m.body_inertia()[head][k],
            base.model.body_inertia()[head][k],
        );
        assert!((a - scale * b).abs() <= 1e-15, "inertia {k}: {a} vs {b}");
    }
}

#[test]
fn the_experiment_file_checks_and_hashes_them() {
    use crate::common::{EXPERIMENT, write_experiment};
    use minidog::experiment::Experiment;
    let dir = tempfile::tempdir().unwrap();
    let plain = Experiment::load(&write_experiment(dir.path(), EXPERIMENT)).unwrap();
    let with = |lines: &str| {
        let path = write_experiment(dir.path(), &format!("{EXPERIMENT}physics:\n{lines}"));
        Experiment::load(&path)
    };
    let variant = with("  servo_kp: 30\n  head_mass: 0.16\n").unwrap();
    assert_eq!(variant.physics.body.servo_kp, Some(30.0));
    assert_eq!(variant.physics.body.head_mass, Some(0.16));
    assert_ne!(variant.canonical_json(), plain.canonical_json());
    let canonical = variant.canonical_json();
    assert!(
        canonical.contains("\"servo_kp\":30.0") && canonical.contains("\"head_mass\":0.16"),
        "{canonical}"
    );
    assert!(!plain.canonical_json().contains("servo_kp"));
    for (lines, says) in [
        (
            "  servo_kp: 0\n",
            "physics.servo_kp 0 N·m/rad is out of range",
        ),
        ("  head_mass: .nan\n", "physics.head_mass"),
        ("  contact_timeconst: 2\n", "valid: a number above 0 to 1 s"),
        ("  friction: -1\n", "physics.friction -1 is out of range"),
    ] {
        let e = with(lines).unwrap_err().to_string();
        assert!(e.contains(says) && e.contains("exp.yaml:"), "{lines}: {e}");
    }
}

#[test]
fn the_committed_variants_are_what_the_design_generates() {
    use std::process::Command;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let design = root.join("experiments/physics_design.yaml");
    let committed = root.join("experiments/physics");
    let runner = |args: &[&std::ffi::OsStr]| {
        let o = Command::new(env!("CARGO_BIN_EXE_runner"))
            .arg("physics")
            .arg("generate")
            .args(args)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, out, err) = runner(&[design.as_os_str(), "--check".as_ref()]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("24 variants"), "{out}");
    // Generated afresh elsewhere: the same bytes (the paths in them are relative).
    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join("experiments/physics");
    std::fs::create_dir_all(dir.path().join("experiments")).unwrap();
    for f in [
        "physics_design.yaml",
        "full_grid.yaml",
        "gait.yaml",
        "vocabularies.yaml",
    ] {
        std::fs::copy(
            root.join("experiments").join(f),
            dir.path().join("experiments").join(f),
        )
        .unwrap();
    }
    let copy = dir.path().join("experiments/physics_design.yaml");
    let (code, out, err) = runner(&[copy.as_os_str()]);
    assert_eq!(code, Some(0), "{out}{err}");
    let names = |d: &std::path::Path| {
        let mut n: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        n.sort();
        n
    };
    assert_eq!(names(&fresh), names(&committed));
    for name in names(&committed) {
        assert_eq!(
            std::fs::read(fresh.join(&name)).unwrap(),
            std::fs::read(committed.join(&name)).unwrap(),
            "{name:?}"
        );
    }
    // An edited variant fails the check (1); a stray file in the folder is refused (2).
    let edited = fresh.join("friction_low.yaml");
    let text = std::fs::read_to_string(&edited).unwrap();
    std::fs::write(&edited, text.replace("friction: 0.6", "friction: 0.7")).unwrap();
    let (code, _, err) = runner(&[copy.as_os_str(), "--check".as_ref()]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("friction_low.yaml is not what"), "{err}");
    std::fs::write(fresh.join("extra.yaml"), "name: x\n").unwrap();
    let (code, _, err) = runner(&[copy.as_os_str()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("extra.yaml"), "{err}");
}

/// The report's reading of a results folder is Table 2's: the committed full grid, read as a
/// variant, has table2.json's ranks, its 13 equal ranks and mean ρ, the paper's classes and a
/// running gait; against itself every W and ρ is 1, and the headline follows the thresholds.
#[test]
fn the_report_reads_the_committed_grid_as_table_2_does() {
    use minidog::report::physics;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let grid = root.join("results/full_grid");
    let v = physics::variant("baseline", &grid).unwrap();
    assert!(v.invalid.is_empty(), "{:?}", v.invalid);
    let table2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(grid.join("table2.json")).unwrap()).unwrap();
    for (column, ranks) in &v.columns {
        let committed: Vec<usize> = ["V1", "V2", "V3", "V4", "V5", "V6"]
            .iter()
            .map(|n| table2["ours"][n][column].as_u64().unwrap() as usize)
            .collect();
        assert_eq!(*ranks, committed, "{column}");
        let rho = table2["spearman"][column].as_f64();
        let ours = v.rho_vs_paper[column];
        assert!(
            (ours.unwrap() - rho.unwrap()).abs() < 1e-12,
            "{column}: {ours:?} vs {rho:?}"
        );
    }
    assert_eq!(v.equal_ranks, 13);
    // Per vocabulary, all eleven columns in Table 2's order, Co and Flx the paper's.
    for (i, (name, paper)) in minidog::report::table2::PAPER.iter().enumerate() {
        let row = &v.table2[*name];
        assert_eq!(row[..2], paper[..2], "{name}");
        for (c, column) in minidog::report::table2::COLUMNS.iter().enumerate().skip(2) {
            assert_eq!(row[c], v.columns[*column][i], "{name} {column}");
        }
    }
    assert!((v.mean_rho_vs_paper.unwrap() - 0.1116).abs() < 1e-3);
    assert_eq!(v.classes[&minidog::robot::Head::Round].len(), 2);
    assert!((v.gait_body_lengths_per_s - 1.60).abs() < 0.01, "{v:?}");
    // The claims, judged from the compact form, are the report's (table2.json, full records).
    let claims: std::collections::BTreeMap<String, String> = table2["claims"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["id"].as_str().unwrap().into(),
                c["outcome"].as_str().unwrap().into(),
            )
        })
        .collect();
    let ours: std::collections::BTreeMap<String, String> = v
        .claims
        .iter()
        .map(|(id, o)| {
            (
                id.clone(),
                serde_json::to_value(o).unwrap().as_str().unwrap().into(),
            )
        })
        .collect();
    assert_eq!(ours, claims);
    // The re-simulated knockdowns are the start bank's first 32 trials: every class they rest
    // in has the bank's count (the bank adds a class's canonical state found later, once).
    for head in minidog::robot::Head::ALL {
        let record: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(grid.join(format!("cells/V1_{head}_flat.json"))).unwrap(),
        )
        .unwrap();
        let bank = &record["result"]["learning"]["bank"];
        let k = &v.knockdown_classes[&head];
        assert_eq!((k.trials, k.diverged), (32, 0));
        for (posture, share) in &k.shares {
            let count = (share * 32.0).round() as u64;
            let banked = bank[posture.to_string()].as_u64().unwrap_or(0);
            if *posture == minidog::robot::Posture::Upright {
                assert_eq!(banked, 0);
            } else if count > 0 {
                assert_eq!(count, banked, "{head} {posture}");
            } else {
                assert!(banked <= 1, "{head} {posture}");
            }
        }
    }
    let doc = physics::build(&grid, &[("same".to_owned(), grid.clone())]).unwrap();
    for (column, w) in &doc.kendall_w {
        assert_eq!(*w, Some(1.0), "{column}");
        assert!((doc.variants[0].rho_vs_baseline[column].unwrap() - 1.0).abs() < 1e-12);
    }
    assert_eq!(doc.headline, "out of reach");
    // Written and checked through the CLI, and a changed file fails the check.
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(&grid, dir.path().join("servo_kp_low")).unwrap();
    let report = |check: bool| {
        let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_runner"));
        cmd.args(["physics", "report"])
            .arg(dir.path())
            .arg("--baseline")
            .arg(&grid);
        if check {
            cmd.arg("--check");
        }
        let o = cmd.output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    assert_eq!(report(false), (Some(0), String::new()));
    assert_eq!(report(true), (Some(0), String::new()));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("physics.json")).unwrap())
            .unwrap();
    let variant = &json["variants"][0];
    assert_eq!(variant["name"], "servo_kp_low");
    assert_eq!(
        (&variant["parameter"], &variant["level"]),
        (&"servo_kp".into(), &"low".into())
    );
    assert_eq!(variant["table2"]["V5"].as_array().unwrap().len(), 11);
    assert_eq!(json["kendall_w"]["LP_O"], 1.0);
    assert_eq!(json["column_verdicts"]["LP_O"], "stable");
    assert_eq!(json["influence"][0]["parameter"], "servo_kp");
    assert_eq!(json["influence"][0]["low"], 0.0);
    assert_eq!(json["influence"][0]["negligible"], true);
    assert_eq!(json["most_influential"], serde_json::json!([]));
    assert_eq!(variant["claims"]["resting_positions"], "reproduced");
    for plot in ["physics_influence.png", "physics_heat_map.svg"] {
        assert!(dir.path().join("plots").join(plot).is_file(), "{plot}");
    }
    std::fs::write(dir.path().join("physics.md"), "edited").unwrap();
    let (code, err) = report(true);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("physics.md") && err.contains("differs"),
        "{err}"
    );
}
