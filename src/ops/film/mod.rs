//! Filming sequences: a logged or recorded sequence's [`Recipe`] executed again through the one
//! execution path (as `runner replay` does) and drawn with MuJoCo's own renderer every few
//! control ticks, the camera following the robot.

pub mod encode;
pub mod output;
pub mod shots;

use std::sync::Arc;

use crate::experiment::log::recipe::{Recipe, SequenceHeader};
use crate::mujoco::render::{Camera, Image, Renderer};
use crate::robot::sim::RobotSnapshot;
use crate::robot::{Robot, RobotModel};

/// How a film is shot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shot {
    /// Frames per second of the film (ticks are 100 per simulated second by default: a frame
    /// every `round(ticks per second / fps)` ticks, at least every tick).
    pub frames_per_second: f64,
    /// Camera distance from the robot's torso, m.
    pub distance_m: f64,
    /// Seconds the last frame is held at the end (a looping GIF then shows the outcome).
    pub hold_end_s: f64,
}

impl Default for Shot {
    fn default() -> Self {
        Shot {
            frames_per_second: 20.0,
            distance_m: 0.9,
            hold_end_s: 1.0,
        }
    }
}

/// Share of the way the camera moves towards the torso each frame: it follows the robot
/// without shaking with every step of the gait.
const FOLLOW: f64 = 0.5;

/// A film being shot: frames appended sequence after sequence, one camera throughout.
pub struct Film<'a> {
    renderer: &'a mut Renderer,
    shot: Shot,
    lookat: Option<[f64; 3]>,
    pub frames: Vec<Image>,
}

impl<'a> Film<'a> {
    pub fn new(renderer: &'a mut Renderer, shot: Shot) -> Film<'a> {
        Film {
            renderer,
            shot,
            lookat: None,
            frames: Vec::new(),
        }
    }

    /// Films `header`'s recipe from its start state on `model`: the start, then a frame every
    /// few ticks. Errors name what failed (the state, the simulation, the renderer).
    pub fn sequence(
        &mut self,
        model: &Arc<RobotModel>,
        header: &SequenceHeader,
    ) -> Result<(), String> {
        let start = RobotSnapshot::from_record(model, &header.start)
            .map_err(|e| format!("the start state: {e}"))?;
        self.recipe(model, &header.recipe, header.servo, &start)
    }

    /// Films `recipe` from `start`.
    pub fn recipe(
        &mut self,
        model: &Arc<RobotModel>,
        recipe: &Recipe,
        servo: crate::robot::servo::ServoParams,
        start: &RobotSnapshot,
    ) -> Result<(), String> {
        let mut robot = Robot::new(model.clone(), servo).map_err(|e| e.to_string())?;
        robot.restore(start).map_err(|e| e.to_string())?;
        let ticks_per_s = 1.0 / robot.tick_seconds();
        let every = ((ticks_per_s / self.shot.frames_per_second).round() as u64).max(1);
        self.frame(&robot)?;
        let mut tick = 0u64;
        let mut failure = None;
        let run = recipe.run(&mut robot, |r, _| {
            tick += 1;
            if failure.is_none() && tick.is_multiple_of(every) {
                failure = self.frame(r).err();
            }
        });
        if let Some(e) = failure {
            return Err(e);
        }
        run.map_err(|e| e.to_string())?;
        Ok(())
    }

    /// Repeats the last frame for the shot's end hold.
    pub fn hold_end(&mut self) {
        if let Some(last) = self.frames.last().cloned() {
            let n = (self.shot.hold_end_s * self.shot.frames_per_second).round() as usize;
            self.frames.extend(std::iter::repeat_n(last, n));
        }
    }

    fn frame(&mut self, robot: &Robot) -> Result<(), String> {
        let c = robot.torso_centre();
        let target = [c.x, c.y, c.z];
        let lookat = match self.lookat {
            None => target,
            Some(l) => std::array::from_fn(|i| l[i] + FOLLOW * (target[i] - l[i])),
        };
        self.lookat = Some(lookat);
        let camera = Camera::following(lookat, self.shot.distance_m);
        let image = self
            .renderer
            .render(robot.data(), &camera)
            .map_err(|e| e.to_string())?;
        self.frames.push(image);
        Ok(())
    }
}
