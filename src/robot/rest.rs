//! How long the robot has been still: a short history of the root body's speeds, one entry per
//! control tick, kept with the robot's state so that a snapshot restores it too.
//!
//! The stand judgement (docs/standing.md) ends its settling time as soon as the robot has been
//! still for a while, counting the end of the last primitive's hold: a robot that is already at
//! rest when the hold ends has no landing bounce to wait for.

/// Control ticks remembered (0.32 s at 100 Hz); a stillness window may not be longer. Every
/// snapshot carries them, so they are kept few (the learning cache holds many snapshots).
pub const RECENT_TICKS: usize = 32;

/// Root linear (m/s) and angular (rad/s) speed of the last [`RECENT_TICKS`] control ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecentMotion {
    speeds: [[f64; 2]; RECENT_TICKS],
    /// Index the next tick is written to.
    next: usize,
    /// Ticks recorded since the last reset, saturating at [`RECENT_TICKS`].
    len: usize,
}

impl Default for RecentMotion {
    fn default() -> Self {
        RecentMotion {
            speeds: [[0.0; 2]; RECENT_TICKS],
            next: 0,
            len: 0,
        }
    }
}

impl RecentMotion {
    pub fn record(&mut self, linear: f64, angular: f64) {
        self.speeds[self.next] = [linear, angular];
        self.next = (self.next + 1) % RECENT_TICKS;
        self.len = (self.len + 1).min(RECENT_TICKS);
    }

    /// Every recorded value and the ring's position as bits, for bitwise identity of snapshots.
    pub fn push_bits(&self, out: &mut Vec<u64>) {
        out.extend(self.speeds.iter().flatten().map(|v| v.to_bits()));
        out.extend([self.next as u64, self.len as u64]);
    }

    /// The ring as stored: every entry in slot order, the next slot, the count recorded.
    pub fn parts(&self) -> (&[[f64; 2]; RECENT_TICKS], usize, usize) {
        (&self.speeds, self.next, self.len)
    }

    /// The ring from [`RecentMotion::parts`]; `None` if the slots or counts are out of range.
    pub fn from_parts(speeds: &[[f64; 2]], next: usize, len: usize) -> Option<RecentMotion> {
        let speeds: [[f64; 2]; RECENT_TICKS] = speeds.try_into().ok()?;
        (next < RECENT_TICKS && len <= RECENT_TICKS).then_some(RecentMotion { speeds, next, len })
    }

    /// True when each of the last `ticks` ticks had both speeds below `below` (m/s, rad/s).
    /// False when fewer ticks were recorded, and for more than [`RECENT_TICKS`] ticks.
    pub fn still_for(&self, ticks: usize, below: [f64; 2]) -> bool {
        if ticks > self.len {
            return false;
        }
        (1..=ticks).all(|back| {
            let [v, w] = self.speeds[(self.next + RECENT_TICKS - back) % RECENT_TICKS];
            v < below[0] && w < below[1]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BELOW: [f64; 2] = [0.01, 0.05];

    /// (speeds recorded oldest first, window, still?)
    #[test]
    fn stillness_windows() {
        let slow = [0.001, 0.01];
        let moving = [0.02, 0.01];
        let turning = [0.001, 0.2];
        let cases: Vec<(Vec<[f64; 2]>, usize, bool)> = vec![
            (vec![], 1, false),
            (vec![slow; 3], 3, true),
            (vec![slow; 3], 4, false),
            (vec![moving, slow, slow], 2, true),
            (vec![moving, slow, slow], 3, false),
            (vec![slow, slow, turning], 1, false),
            (vec![slow; 3], 0, true),
            // The window wraps around the ring: only the newest entries count.
            ([vec![moving; 70], vec![slow; 10]].concat(), 10, true),
            ([vec![moving; 70], vec![slow; 10]].concat(), 11, false),
            (vec![slow; 100], RECENT_TICKS, true),
            (vec![slow; 100], RECENT_TICKS + 1, false),
        ];
        for (speeds, ticks, expected) in cases {
            let mut motion = RecentMotion::default();
            for [v, w] in &speeds {
                motion.record(*v, *w);
            }
            assert_eq!(
                motion.still_for(ticks, BELOW),
                expected,
                "{} ticks recorded, window {ticks}",
                speeds.len()
            );
        }
    }
}
