//! The one range type of every number the runner checks: an interval of finite reals whose
//! ends are open or closed. MJCF `<option>` attributes (`mujoco`) and experiment-file fields
//! (`experiment::config::ranges`) both say their ranges with it, so one quantity set in either
//! place (a timestep, an arena size) can be checked against one shared value.

/// One end of an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum End {
    /// The end value itself is valid.
    Closed(f64),
    /// Values must be beyond it (e.g. a frequency above 0).
    Open(f64),
}

/// Finite numbers between two ends; NaN and infinities are never inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub lo: End,
    pub hi: End,
}

impl Interval {
    /// Above 0, at most `max` (a timestep, a ratio).
    pub const fn positive(max: f64) -> Interval {
        Interval {
            lo: End::Open(0.0),
            hi: End::Closed(max),
        }
    }

    /// From 0 to `max`, both included (a tolerance, a density).
    pub const fn non_negative(max: f64) -> Interval {
        Interval::closed(0.0, max)
    }

    /// From `-max` to `max` (a gravity component).
    pub const fn magnitude(max: f64) -> Interval {
        Interval::closed(-max, max)
    }

    /// From `lo` to `hi`, both included.
    pub const fn closed(lo: f64, hi: f64) -> Interval {
        Interval {
            lo: End::Closed(lo),
            hi: End::Closed(hi),
        }
    }

    /// Whether `v` is inside: finite and beyond or at each end as the end says.
    pub fn admits(self, v: f64) -> bool {
        let above = match self.lo {
            End::Closed(l) => v >= l,
            End::Open(l) => v > l,
        };
        let below = match self.hi {
            End::Closed(h) => v <= h,
            End::Open(h) => v < h,
        };
        v.is_finite() && above && below
    }

    /// The interval in words, e.g. "above 0 to 20 Hz" (`unit` may be empty).
    pub fn words(self, unit: &str) -> String {
        let lo = match self.lo {
            End::Closed(v) => format!("from {}", num(v)),
            End::Open(v) => format!("above {}", num(v)),
        };
        let hi = match self.hi {
            End::Closed(v) => format!("to {}", num(v)),
            End::Open(v) => format!("below {}", num(v)),
        };
        format!("{lo} {hi} {unit}")
    }
}

/// A number as people write it: `0.5`, `1000000`, `1e-300`.
pub fn num(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.0}")
    } else {
        // Debug switches to exponents for tiny and huge values (Display would print 1e-300
        // as 300 digits).
        format!("{v:?}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_open_and_closed_and_never_nan() {
        let table: &[(Interval, f64, bool)] = &[
            (Interval::positive(1.0), 0.0, false),
            (Interval::positive(1.0), 1e-300, true),
            (Interval::positive(1.0), 1.0, true),
            (Interval::positive(1.0), 1.0000001, false),
            (Interval::non_negative(1.0), 0.0, true),
            (Interval::non_negative(1.0), -0.0, true),
            (Interval::non_negative(1.0), -1e-300, false),
            (Interval::magnitude(1000.0), -1000.0, true),
            (Interval::magnitude(1000.0), -1000.5, false),
            (Interval::magnitude(f64::MAX), f64::INFINITY, false),
            (Interval::magnitude(f64::MAX), f64::NAN, false),
            (Interval::closed(-45.0, 45.0), 45.0, true),
        ];
        for &(interval, v, inside) in table {
            assert_eq!(interval.admits(v), inside, "{interval:?} ∋ {v}");
        }
        let open = Interval {
            lo: End::Open(0.0),
            hi: End::Open(20.0),
        };
        assert!(!open.admits(20.0) && open.admits(19.999));
        assert_eq!(open.words("Hz"), "above 0 below 20 Hz");
        assert_eq!(Interval::positive(1.0).words("s"), "above 0 to 1 s");
        assert_eq!(num(1e-300), "1e-300");
        assert_eq!(num(1e6), "1000000");
        assert_eq!(num(0.5), "0.5");
    }
}
