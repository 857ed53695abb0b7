//! MiniDog6M: the model variants (heads, grounds), the servo model, the running gait, the
//! resting-posture classifier and the knockdown that produces the paper's initial positions.
//!
//! Pure simulation: no file or terminal I/O happens here except reading MJCF sources.

pub mod gait;
pub mod ground;
pub mod head;
pub mod initial;
pub mod knockdown;
pub mod model;
pub mod motor;
pub mod posture;
pub mod rest;
pub mod servo;
pub mod sim;
pub mod stand;

pub use ground::{Ground, SlopeDirection};
pub use head::Head;
pub use model::{MjcfSource, RobotModel};
pub use motor::{MOTORS, Motor, MotorTargets};
pub use posture::Posture;
pub use sim::Robot;
