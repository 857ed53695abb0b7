//! Resting-posture classes (the paper's initial positions) and the "standing" test.
//!
//! The torso frame: x from the hind half's centre to the front half's centre, z the mean of the
//! two halves' up axes made orthogonal to x, y = z × x (left). The class is the torso axis that
//! points most nearly *into* the ground, i.e. the face the robot rests on (docs/postures.md).

use nalgebra::{Matrix3, Vector3};

#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Posture {
    /// On its feet: the belly faces the ground.
    Upright,
    /// Standing on its head: the nose points into the ground.
    Head,
    /// Lying on its left side.
    Left,
    /// Lying on its right side.
    Right,
    /// Lying on its back.
    Back,
}

impl Posture {
    pub const ALL: [Posture; 5] = [
        Posture::Upright,
        Posture::Head,
        Posture::Left,
        Posture::Right,
        Posture::Back,
    ];
    /// The positions a stand-up sequence starts from.
    pub const FALLEN: [Posture; 4] = [Posture::Head, Posture::Left, Posture::Right, Posture::Back];

    pub fn name(self) -> &'static str {
        match self {
            Posture::Upright => "Upright",
            Posture::Head => "Head",
            Posture::Left => "Left",
            Posture::Right => "Right",
            Posture::Back => "Back",
        }
    }

    /// Classifies from the ground normal `n_torso` expressed in the torso frame.
    ///
    /// Each class has the torso direction that faces down onto the ground; the class whose
    /// direction has the largest component along −n wins. Standing on the tail (+x down) is not a
    /// class of the paper and not a rest state of MiniDog6M; it is not a candidate.
    pub fn classify(n_torso: Vector3<f64>) -> Posture {
        let down = -n_torso;
        let candidates = [
            (Posture::Upright, -down.z),
            (Posture::Back, down.z),
            (Posture::Left, down.y),
            (Posture::Right, -down.y),
            (Posture::Head, down.x),
        ];
        candidates
            .into_iter()
            .fold((Posture::Upright, f64::NEG_INFINITY), |best, c| {
                if c.1 > best.1 { c } else { best }
            })
            .0
    }
}

impl std::fmt::Display for Posture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Posture {
    type Err = String;
    fn from_str(s: &str) -> Result<Posture, String> {
        Posture::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!("unknown initial position '{s}'; valid: Upright, Head, Left, Right, Back")
            })
    }
}

/// The torso frame as a rotation matrix (columns x, y, z) from the two halves' poses.
pub fn torso_frame(
    hind_pos: Vector3<f64>,
    hind_rot: &Matrix3<f64>,
    front_pos: Vector3<f64>,
    front_rot: &Matrix3<f64>,
) -> Matrix3<f64> {
    let x = (front_pos - hind_pos).normalize();
    let up = hind_rot.column(2) + front_rot.column(2);
    let z = (up - x * x.dot(&up)).normalize();
    let y = z.cross(&x);
    Matrix3::from_columns(&[x, y, z])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constructed_poses() {
        // n_torso is the ground normal seen from the torso.
        let cases = [
            (Vector3::new(0.0, 0.0, 1.0), Posture::Upright),
            (Vector3::new(0.0, 0.0, -1.0), Posture::Back),
            // Left side down: the torso's +y points into the ground, so the normal reads −y.
            (Vector3::new(0.0, -1.0, 0.0), Posture::Left),
            (Vector3::new(0.0, 1.0, 0.0), Posture::Right),
            // Nose down: the torso's +x points into the ground.
            (Vector3::new(-1.0, 0.0, 0.0), Posture::Head),
            (Vector3::new(-0.5, 0.0, 0.8), Posture::Upright),
            (Vector3::new(-0.8, 0.0, 0.5), Posture::Head),
            (Vector3::new(0.2, 0.6, -0.7), Posture::Back),
            (Vector3::new(0.2, -0.75, -0.6), Posture::Left),
            // On the tail (+x down) is no class: the nearest other face wins.
            (Vector3::new(0.9, 0.0, 0.4), Posture::Upright),
        ];
        for (n, expected) in cases {
            assert_eq!(Posture::classify(n.normalize()), expected, "normal {n:?}");
        }
    }

    #[test]
    fn torso_frame_is_orthonormal() {
        let rot = Matrix3::identity();
        let f = torso_frame(Vector3::zeros(), &rot, Vector3::new(0.15, 0.0, 0.0), &rot);
        assert!((f - Matrix3::identity()).norm() < 1e-12);
    }
}
