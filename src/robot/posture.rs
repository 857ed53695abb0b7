//! Resting-posture classes (the paper's initial positions) and the "standing" test.
//!
//! The torso frame: x from the hind half's centre to the front half's centre, z the mean of the
//! two halves' up axes made orthogonal to x, y = z × x (left). The class is the torso axis that
//! points most nearly *into* the ground, i.e. the face the robot rests on (docs/knockdown.md has
//! worked examples). Class boundaries are where two candidate axes point equally far into the
//! ground (45° between two faces); [`Posture::margin`] says how far a rest is from one.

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

    /// Each class with its score for the ground normal `n_torso` (torso frame): the component
    /// along −n of the torso direction that faces the ground in that class.
    ///
    /// Standing on the tail (−x down) is not a class of the paper; MiniDog6M's tail makes it no
    /// rest state (mjcf/minidog6m.xml), so it is not a candidate.
    fn scores(n_torso: Vector3<f64>) -> [(Posture, f64); 5] {
        let down = -n_torso;
        [
            (Posture::Upright, -down.z),
            (Posture::Back, down.z),
            (Posture::Left, down.y),
            (Posture::Right, -down.y),
            (Posture::Head, down.x),
        ]
    }

    /// Classifies from the ground normal `n_torso` expressed in the torso frame: the class
    /// whose ground-facing direction has the largest component along −n wins.
    pub fn classify(n_torso: Vector3<f64>) -> Posture {
        Self::scores(n_torso)
            .into_iter()
            .fold((Posture::Upright, f64::NEG_INFINITY), |best, c| {
                if c.1 > best.1 { c } else { best }
            })
            .0
    }

    /// The winning score minus the runner-up's, for a unit `n_torso`: 0 on a class boundary,
    /// 1 when the robot lies squarely on one face. A rest on a 45° boundary would be ambiguous;
    /// the knockdown test requires every rest to be clear of them.
    pub fn margin(n_torso: Vector3<f64>) -> f64 {
        let mut s = Self::scores(n_torso).map(|c| c.1);
        s.sort_by(|a, b| b.total_cmp(a));
        s[0] - s[1]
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
            // On the tail (−x down) is no class: the nearest other face wins.
            (Vector3::new(0.9, 0.0, 0.4), Posture::Upright),
        ];
        for (n, expected) in cases {
            assert_eq!(Posture::classify(n.normalize()), expected, "normal {n:?}");
        }
    }

    #[test]
    fn margin_is_zero_on_a_boundary_and_one_on_a_face() {
        let diagonal = Vector3::new(0.0, -1.0, -1.0).normalize(); // between Left and Back
        assert!(Posture::margin(diagonal).abs() < 1e-12);
        assert!((Posture::margin(Vector3::new(0.0, 0.0, -1.0)) - 1.0).abs() < 1e-12);
        // 30° from the left side towards the back: Left by cos 30° − sin 30°.
        let tilted = Vector3::new(0.0, -30f64.to_radians().cos(), -30f64.to_radians().sin());
        assert_eq!(Posture::classify(tilted), Posture::Left);
        assert!((Posture::margin(tilted) - (30f64.to_radians().cos() - 0.5)).abs() < 1e-12);
    }

    #[test]
    fn torso_frame_is_orthonormal() {
        let rot = Matrix3::identity();
        let f = torso_frame(Vector3::zeros(), &rot, Vector3::new(0.15, 0.0, 0.0), &rot);
        assert!((f - Matrix3::identity()).norm() < 1e-12);
    }
}
