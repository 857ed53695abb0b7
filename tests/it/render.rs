//! Headless rendering with MuJoCo's renderer through EGL (src/mujoco/render.rs) and the GIF and
//! PNG encoders (src/ops/film/encode.rs).
//!
//! These tests need EGL and Mesa (`apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri`; CI
//! installs them). Without them they fail with the renderer's message, which says so: they are
//! never skipped.

use std::sync::Arc;
use std::time::Instant;

use minidog::mujoco::render::{Camera, Image, RenderError, Renderer};
use minidog::mujoco::{Data, Model};
use minidog::ops::film::encode::{write_gif, write_png};
use minidog::robot::model::{MjcfSource, PhysicsOverrides, RobotModel};
use minidog::robot::servo::ServoParams;
use minidog::robot::{Ground, Head, Robot};

fn robot_model() -> Arc<RobotModel> {
    Arc::new(
        RobotModel::load(
            &MjcfSource::builtin(),
            Head::Original,
            Ground::FLAT,
            PhysicsOverrides::default(),
        )
        .unwrap(),
    )
}

fn renderer(model: &Model, width: u32, height: u32) -> Renderer {
    Renderer::new(model, width, height).unwrap_or_else(|e| panic!("{e}"))
}

/// Pixels of the servo housings' blue (rgba 0.1 0.3 0.7): blue well above red and green. Nothing
/// else in the scene is blue — the ground is grey-green (0.55 0.6 0.55), the torso near white,
/// the legs and feet near black, the empty background black — so, whatever the lighting and
/// shading do to brightness, such pixels are the robot's. A camera that sees no robot sees none.
fn robot_pixels(image: &Image) -> usize {
    image
        .pixels()
        .filter(|&[r, g, b]| b as i32 > r as i32 + 50 && b as i32 > g as i32 + 30)
        .count()
}

/// A camera fixed where the robot starts, far enough for the whole robot.
fn camera_on(robot: &Robot) -> Camera {
    let com = robot.com();
    Camera::following([com.x, com.y, com.z], 0.7)
}

/// Targets that swing the legs and the spine, different for each `k`.
fn swing(k: usize) -> [f64; 6] {
    let s = if k.is_multiple_of(2) { 0.6 } else { -0.6 };
    [s, -s, -s, s, 0.3 * s, 0.2 * s]
}

#[test]
fn renders_the_robot_moving() {
    let model = robot_model();
    let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let mut renderer = renderer(&model.model, 160, 120);
    let camera = camera_on(&robot);
    let mut frames = Vec::new();
    for k in 0..3 {
        frames.push(renderer.render(robot.data(), &camera).unwrap());
        robot.set_targets(swing(k));
        for _ in 0..50 {
            robot.tick().unwrap();
        }
    }
    for (k, frame) in frames.iter().enumerate() {
        assert_eq!((frame.width, frame.height), (160, 120));
        assert_eq!(frame.rgb.len(), 3 * 160 * 120);
        let first = frame.pixel(0, 0);
        assert!(
            frame.pixels().any(|p| p != first),
            "frame {k} is a single colour {first:?}"
        );
        let blue = robot_pixels(frame);
        assert!(blue > 50, "frame {k}: {blue} robot pixels");
    }
    for i in 0..frames.len() {
        for j in i + 1..frames.len() {
            let differing = frames[i]
                .pixels()
                .zip(frames[j].pixels())
                .filter(|(a, b)| a != b)
                .count();
            assert!(
                differing > 50,
                "frames {i} and {j}: {differing} pixels differ"
            );
        }
    }
    // The same state looking straight down on the ground two metres away: no robot.
    let away = Camera {
        lookat: [2.0, 2.0, 0.0],
        distance: 0.5,
        azimuth_deg: 0.0,
        elevation_deg: -89.0,
    };
    let ground = renderer.render(robot.data(), &away).unwrap();
    assert_eq!(robot_pixels(&ground), 0);
    assert!(
        ground.pixels().any(|p| p != [0, 0, 0]),
        "the ground is not drawn"
    );
    // Rows come top first: seen almost from the side, the top rows lie above the far end of the
    // ground (the empty, black background) and the bottom rows on the lit ground near by. An
    // image upside down would have them the other way round.
    let side = Camera {
        elevation_deg: -5.0,
        distance: 1.5,
        ..camera
    };
    let side = renderer.render(robot.data(), &side).unwrap();
    let row_mean = |y: u32| -> f64 {
        (0..side.width)
            .map(|x| side.pixel(x, y).iter().map(|&c| c as f64).sum::<f64>())
            .sum::<f64>()
            / side.width as f64
    };
    assert!(
        row_mean(side.height - 1) > row_mean(0) + 20.0,
        "bottom row {} should be the lit ground, the top row {} the dark background",
        row_mean(side.height - 1),
        row_mean(0)
    );
}

#[test]
fn renderers_share_a_thread_and_work_on_others() {
    let model = robot_model();
    let robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let camera = camera_on(&robot);
    let mut a = renderer(&model.model, 96, 64);
    let mut b = renderer(&model.model, 64, 48);
    let first = a.render(robot.data(), &camera).unwrap();
    let small = b.render(robot.data(), &camera).unwrap();
    assert_eq!((small.width, small.height), (64, 48));
    assert_eq!(a.render(robot.data(), &camera).unwrap(), first);
    drop(b);
    assert_eq!(a.render(robot.data(), &camera).unwrap(), first);
    // Another thread, its own renderer, the same picture (same state, same size).
    let elsewhere = std::thread::spawn(move || {
        let mut c = renderer(&model.model, 96, 64);
        c.render(robot.data(), &camera).unwrap()
    })
    .join()
    .unwrap();
    assert_eq!(elsewhere, first);
}

#[test]
fn larger_than_the_model_offscreen_buffer() {
    // The model's offscreen buffer is MuJoCo's default 640×480; 800×600 needs it enlarged.
    let model = robot_model();
    let robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let mut renderer = renderer(&model.model, 800, 600);
    let image = renderer.render(robot.data(), &camera_on(&robot)).unwrap();
    assert_eq!(image.rgb.len(), 3 * 800 * 600);
    assert!(robot_pixels(&image) > 1000);
    // The bottom-right corner is drawn too (not cut off at 640×480): ground, not black.
    assert_ne!(image.pixel(799, 599), [0, 0, 0]);
}

#[test]
fn data_of_another_model_is_refused() {
    let model = robot_model();
    let ball = Arc::new(
        Model::from_xml_str(
            r#"<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
               <body pos="0 0 .3"><freejoint/><geom type="sphere" size=".05"/></body>
               </worldbody></mujoco>"#,
        )
        .unwrap(),
    );
    let data = Data::new(ball.clone()).unwrap();
    let mut renderer = renderer(&model.model, 32, 24);
    let camera = Camera::overview(&ball);
    assert_eq!(
        renderer.render(&data, &camera),
        Err(RenderError::ModelMismatch)
    );
    assert!(matches!(
        Renderer::new(&model.model, 0, 10),
        Err(RenderError::Size { .. })
    ));
}

/// Figures for docs: frames a second at 320×240 and the size of a 120-frame GIF. Writes the GIF
/// and a PNG of its first frame under the target's tmp folder.
/// `cargo test --test it render::figures_320x240 -- --ignored --nocapture`
#[test]
#[ignore]
fn figures_320x240() {
    let model = robot_model();
    let mut robot = Robot::new(model.clone(), ServoParams::default()).unwrap();
    let started = Instant::now();
    let mut renderer = renderer(&model.model, 320, 240);
    let setup = started.elapsed();
    println!("renderer: {}", renderer.description());
    println!("Renderer::new: {:.3} s", setup.as_secs_f64());
    let ticks_per_frame = 5;
    let mut frames = Vec::new();
    let mut rendering = std::time::Duration::ZERO;
    for k in 0..120 {
        let com = robot.com();
        let camera = Camera::following([com.x, com.y, com.z], 0.7);
        let t = Instant::now();
        frames.push(renderer.render(robot.data(), &camera).unwrap());
        rendering += t.elapsed();
        robot.set_targets(swing(k / 15));
        for _ in 0..ticks_per_frame {
            robot.tick().unwrap();
        }
    }
    println!(
        "render 320x240: {} frames in {:.3} s, {:.1} frames/s",
        frames.len(),
        rendering.as_secs_f64(),
        frames.len() as f64 / rendering.as_secs_f64()
    );
    let fps = 1.0 / (ticks_per_frame as f64 * robot.tick_seconds());
    let t = Instant::now();
    let mut gif = Vec::new();
    write_gif(&frames, fps.min(50.0), &mut gif).unwrap();
    println!(
        "GIF: {} frames 320x240 at {fps:.1} fps: {} bytes ({:.2} MB), encoded in {:.3} s",
        frames.len(),
        gif.len(),
        gif.len() as f64 / 1e6,
        t.elapsed().as_secs_f64()
    );
    // The worst case for the frame-to-frame rectangles: a camera circling the robot, so that
    // every pixel of every frame changes.
    let circling: Vec<Image> = (0..120)
        .map(|k| {
            let camera = Camera {
                azimuth_deg: 3.0 * k as f64,
                ..camera_on(&robot)
            };
            renderer.render(robot.data(), &camera).unwrap()
        })
        .collect();
    let mut circling_gif = Vec::new();
    write_gif(&circling, 20.0, &mut circling_gif).unwrap();
    println!(
        "GIF, camera circling: {} frames 320x240: {} bytes ({:.2} MB)",
        circling.len(),
        circling_gif.len(),
        circling_gif.len() as f64 / 1e6
    );
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("render");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("robot.gif"), &gif).unwrap();
    std::fs::write(dir.join("circling.gif"), &circling_gif).unwrap();
    let mut png = Vec::new();
    write_png(&frames[0], &mut png).unwrap();
    std::fs::write(dir.join("first.png"), &png).unwrap();
    let mut png = Vec::new();
    write_png(&frames[119], &mut png).unwrap();
    std::fs::write(dir.join("last.png"), &png).unwrap();
    println!("wrote {}", dir.display());
}
