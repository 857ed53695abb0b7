//! Normalized Gaussian RBF network on a grid (docs/learning.md, "Features").
//!
//! Each state dimension is split into `partitions` equal partitions with one centre in the
//! middle of each. Per dimension only the centres within `radius` partitions of the one holding
//! the value are active; their Gaussians (σ = `sigma` partition widths, ½ by default, i.e.
//! 1/(2·partitions) in normalized units) are divided by their sum. A feature is one grid cell
//! and its activation the product of its dimensions' activations, so the active features of a
//! state sum to 1 — the sum of the products is the product of the per-dimension sums. Periodic
//! dimensions wrap: the last partition neighbours the first.

use serde::{Deserialize, Serialize};

/// One state dimension of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dimension {
    pub min: f64,
    pub max: f64,
    pub partitions: usize,
    /// `max` is the same point as `min` (an angle).
    pub periodic: bool,
}

impl Dimension {
    /// A dimension whose centres fall exactly on `partitions` evenly spaced values from `lo` to
    /// `hi` (both included), e.g. a motor's −, 0 and + positions. Periodic: `hi` is `lo` once
    /// round, and the centres are `lo + k·(hi − lo)/partitions`.
    pub fn centred_on(lo: f64, hi: f64, partitions: usize, periodic: bool) -> Dimension {
        let (min, max) = if periodic {
            let w = (hi - lo) / partitions as f64;
            (lo - 0.5 * w, hi - 0.5 * w)
        } else if partitions > 1 {
            let w = (hi - lo) / (partitions - 1) as f64;
            (lo - 0.5 * w, hi + 0.5 * w)
        } else {
            (lo, hi)
        };
        Dimension {
            min,
            max,
            partitions,
            periodic,
        }
    }

    /// Centre of partition `k`, in the dimension's own units.
    pub fn centre(&self, k: usize) -> f64 {
        self.min + (k as f64 + 0.5) * (self.max - self.min) / self.partitions as f64
    }

    /// The value in partition widths from `min`: non-periodic values are clamped into the range,
    /// periodic ones wrapped into [0, partitions).
    fn position(&self, x: f64) -> f64 {
        let p = self.partitions as f64;
        let u = (x - self.min) / (self.max - self.min) * p;
        if self.periodic {
            let w = u.rem_euclid(p);
            // rem_euclid can round up to exactly p.
            if w >= p { 0.0 } else { w }
        } else {
            u.clamp(0.0, p)
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RbfError {
    #[error("the RBF grid needs at least one dimension")]
    NoDimensions,
    #[error("dimension {index}: range [{min}, {max}] is empty or not finite")]
    BadRange { index: usize, min: f64, max: f64 },
    #[error("dimension {index}: needs at least one partition")]
    NoPartitions { index: usize },
    #[error(
        "dimension {index}: periodic with {partitions} partitions, but a radius of {radius} \
         needs at least {needed} (a centre would be active twice)"
    )]
    PeriodicTooSmall {
        index: usize,
        partitions: usize,
        radius: usize,
        needed: usize,
    },
    #[error("sigma must be positive and finite, got {0}")]
    BadSigma(f64),
    #[error("the grid has {0} cells; more than 10 million is surely a mistake")]
    TooLarge(u128),
}

/// The active features of one state: indices (ascending) and activations summing to 1.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SparseFeatures {
    pub indices: Vec<usize>,
    pub values: Vec<f64>,
}

impl SparseFeatures {
    pub fn len(&self) -> usize {
        self.indices.len()
    }
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }
    pub fn iter(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.indices
            .iter()
            .copied()
            .zip(self.values.iter().copied())
    }
    /// Dot product with a dense vector.
    pub fn dot(&self, dense: &[f64]) -> f64 {
        self.iter().map(|(i, v)| v * dense[i]).sum()
    }
}

/// The grid of Gaussians.
#[derive(Debug, Clone, PartialEq)]
pub struct RbfNetwork {
    dims: Vec<Dimension>,
    /// Index stride of each dimension (the first dimension varies slowest).
    strides: Vec<usize>,
    size: usize,
    /// Gaussian width in partition widths.
    sigma: f64,
    /// Active centres per side of the partition holding the value.
    radius: usize,
}

/// Scratch for one dimension: active partitions and their normalized activations.
#[derive(Default)]
struct Axis {
    partitions: Vec<usize>,
    values: Vec<f64>,
}

impl RbfNetwork {
    /// The standard shape: σ = ½ partition width (1/(2·partitions) normalized), one neighbour
    /// on each side active, i.e. three centres per dimension (two at a non-periodic edge).
    pub fn new(dims: Vec<Dimension>) -> Result<RbfNetwork, RbfError> {
        RbfNetwork::with_shape(dims, 0.5, 1)
    }

    pub fn with_shape(
        dims: Vec<Dimension>,
        sigma: f64,
        radius: usize,
    ) -> Result<RbfNetwork, RbfError> {
        if dims.is_empty() {
            return Err(RbfError::NoDimensions);
        }
        if !(sigma > 0.0 && sigma.is_finite()) {
            return Err(RbfError::BadSigma(sigma));
        }
        let mut size: u128 = 1;
        for (index, d) in dims.iter().enumerate() {
            if !(d.min.is_finite() && d.max.is_finite() && d.max > d.min) {
                return Err(RbfError::BadRange {
                    index,
                    min: d.min,
                    max: d.max,
                });
            }
            if d.partitions == 0 {
                return Err(RbfError::NoPartitions { index });
            }
            let needed = 2 * radius + 1;
            if d.periodic && d.partitions < needed {
                return Err(RbfError::PeriodicTooSmall {
                    index,
                    partitions: d.partitions,
                    radius,
                    needed,
                });
            }
            size *= d.partitions as u128;
            if size > 10_000_000 {
                return Err(RbfError::TooLarge(size));
            }
        }
        let mut strides = vec![1; dims.len()];
        for i in (0..dims.len() - 1).rev() {
            strides[i] = strides[i + 1] * dims[i + 1].partitions;
        }
        Ok(RbfNetwork {
            size: size as usize,
            dims,
            strides,
            sigma,
            radius,
        })
    }

    /// Number of features (grid cells).
    pub fn len(&self) -> usize {
        self.size
    }
    pub fn is_empty(&self) -> bool {
        self.size == 0
    }
    pub fn dims(&self) -> &[Dimension] {
        &self.dims
    }

    /// Centre of feature `index`, one value per dimension.
    pub fn centre(&self, index: usize) -> Vec<f64> {
        self.dims
            .iter()
            .zip(&self.strides)
            .map(|(d, &s)| d.centre((index / s) % d.partitions))
            .collect()
    }

    /// Index of the feature whose cell holds `x` (the most active one).
    pub fn cell(&self, x: &[f64]) -> usize {
        self.dims
            .iter()
            .zip(&self.strides)
            .zip(x)
            .map(|((d, &s), &v)| (d.position(v).floor() as usize).min(d.partitions - 1) * s)
            .sum()
    }

    fn axis(&self, d: &Dimension, x: f64, out: &mut Axis) {
        out.partitions.clear();
        out.values.clear();
        let u = d.position(x);
        let p = d.partitions as i64;
        let home = (u.floor() as i64).min(p - 1);
        let r = self.radius as i64;
        let two_s2 = 2.0 * self.sigma * self.sigma;
        for k in home - r..=home + r {
            let partition = if d.periodic {
                k.rem_euclid(p)
            } else if (0..p).contains(&k) {
                k
            } else {
                continue;
            };
            // Distance to the unwrapped centre k, so a periodic neighbour across the seam is
            // measured the short way round.
            let dist = u - (k as f64 + 0.5);
            out.partitions.push(partition as usize);
            out.values.push((-dist * dist / two_s2).exp());
        }
        let sum: f64 = out.values.iter().sum();
        for v in &mut out.values {
            *v /= sum;
        }
    }

    /// The active features of state `x` (one value per dimension), indices ascending.
    pub fn features(&self, x: &[f64], out: &mut SparseFeatures) {
        assert_eq!(x.len(), self.dims.len(), "state has the wrong dimension");
        out.indices.clear();
        out.values.clear();
        out.indices.push(0);
        out.values.push(1.0);
        let mut axis = Axis::default();
        let mut next = SparseFeatures::default();
        for ((d, &stride), &v) in self.dims.iter().zip(&self.strides).zip(x) {
            self.axis(d, v, &mut axis);
            next.indices.clear();
            next.values.clear();
            for (&i, &a) in out.indices.iter().zip(&out.values) {
                for (&k, &b) in axis.partitions.iter().zip(&axis.values) {
                    next.indices.push(i + k * stride);
                    next.values.push(a * b);
                }
            }
            std::mem::swap(out, &mut next);
        }
        // Periodic wrap can put partitions out of order; keep indices ascending.
        if !out.indices.is_sorted() {
            let mut pairs: Vec<(usize, f64)> = out.iter().collect();
            pairs.sort_by_key(|p| p.0);
            out.indices = pairs.iter().map(|p| p.0).collect();
            out.values = pairs.iter().map(|p| p.1).collect();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dim(min: f64, max: f64, partitions: usize, periodic: bool) -> Dimension {
        Dimension {
            min,
            max,
            partitions,
            periodic,
        }
    }

    fn features(net: &RbfNetwork, x: &[f64]) -> SparseFeatures {
        let mut f = SparseFeatures::default();
        net.features(x, &mut f);
        f
    }

    #[test]
    fn activations_sum_to_one_everywhere() {
        let net = RbfNetwork::new(vec![
            dim(-1.0, 1.0, 5, false),
            dim(0.0, std::f64::consts::TAU, 8, true),
            dim(2.0, 3.0, 1, false),
        ])
        .unwrap();
        for i in 0..=200 {
            let t = i as f64 / 200.0;
            let x = [-1.3 + 2.6 * t, -7.0 + 20.0 * t, 2.0 + t];
            let f = features(&net, &x);
            let sum: f64 = f.values.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "x = {x:?}: sum {sum}");
            assert!(f.values.iter().all(|&v| v > 0.0));
            assert!(f.indices.windows(2).all(|w| w[0] < w[1]), "{:?}", f.indices);
            assert!(f.indices.iter().all(|&i| i < net.len()));
            // At most three per dimension: 3 · 3 · 1.
            assert!(f.len() <= 9 && f.len() >= 4, "{} active", f.len());
        }
    }

    #[test]
    fn centres_are_mid_partition_and_peak_there() {
        let net = RbfNetwork::new(vec![dim(0.0, 1.0, 4, false), dim(-2.0, 2.0, 2, false)]).unwrap();
        assert_eq!(net.len(), 8);
        // Feature (2, 1): first dimension's third partition [0.5, 0.75], second's [0, 2].
        let index = 2 * 2 + 1;
        assert_eq!(net.centre(index), vec![0.625, 1.0]);
        let f = features(&net, &[0.625, 1.0]);
        let (best, _) = f.iter().fold(
            (usize::MAX, 0.0),
            |b, (i, v)| if v > b.1 { (i, v) } else { b },
        );
        assert_eq!(best, index);
        assert_eq!(net.cell(&[0.625, 1.0]), index);
        // At a centre of an interior partition: neighbours at one width get e^{-2} relative to
        // the centre (σ = ½ width), so the centre holds 1/(1 + 2e^{-2}) of the axis.
        let net1 = RbfNetwork::new(vec![dim(0.0, 1.0, 4, false)]).unwrap();
        let f = features(&net1, &[0.375]);
        assert_eq!(f.indices, vec![0, 1, 2]);
        let e2 = (-2.0f64).exp();
        let expect = [e2, 1.0, e2].map(|v| v / (1.0 + 2.0 * e2));
        for (v, e) in f.values.iter().zip(expect) {
            assert!((v - e).abs() < 1e-14, "{v} vs {e}");
        }
    }

    #[test]
    fn edges_clamp_and_keep_two_active() {
        let net = RbfNetwork::new(vec![dim(0.0, 1.0, 4, false)]).unwrap();
        let below = features(&net, &[-5.0]);
        let at_min = features(&net, &[0.0]);
        assert_eq!(below, at_min);
        assert_eq!(below.indices, vec![0, 1]);
        let above = features(&net, &[7.0]);
        assert_eq!(above.indices, vec![2, 3]);
        assert_eq!(above, features(&net, &[1.0]));
    }

    #[test]
    fn periodic_dimension_wraps() {
        let tau = std::f64::consts::TAU;
        let net = RbfNetwork::new(vec![dim(0.0, tau, 6, true)]).unwrap();
        // Just above min: the last partition is the neighbour across the seam, and as close as
        // the second partition's centre is from the other side of the first.
        let f = features(&net, &[0.01]);
        assert_eq!(f.indices, vec![0, 1, 5]);
        // Either side of the seam is one point: partitions 0 and 5 get the same activation
        // (the third active centre, 1 or 4, lies 1.5 widths away on either side).
        let eps = 1e-9;
        let lo = features(&net, &[eps]);
        let hi = features(&net, &[tau - eps]);
        assert_eq!(hi.indices, vec![0, 4, 5]);
        let get = |f: &SparseFeatures, i: usize| f.iter().find(|p| p.0 == i).unwrap().1;
        for i in [0, 5] {
            assert!((get(&lo, i) - get(&hi, i)).abs() < 1e-6);
        }
        assert!((get(&lo, 1) - get(&hi, 4)).abs() < 1e-6);
        // A full turn changes nothing.
        for x in [0.3, 2.0, 5.9] {
            let a = features(&net, &[x]);
            let b = features(&net, &[x + tau]);
            let c = features(&net, &[x - 3.0 * tau]);
            for (p, q) in a
                .values
                .iter()
                .zip(&b.values)
                .chain(a.values.iter().zip(&c.values))
            {
                assert!((p - q).abs() < 1e-9);
            }
            assert_eq!(a.indices, b.indices);
            assert_eq!(a.indices, c.indices);
        }
    }

    #[test]
    fn centred_on_puts_centres_on_the_levels() {
        let d = Dimension::centred_on(-0.5, 0.5, 3, false);
        for (k, v) in [-0.5, 0.0, 0.5].into_iter().enumerate() {
            assert!((d.centre(k) - v).abs() < 1e-12);
        }
        let pi = std::f64::consts::PI;
        let r = Dimension::centred_on(-pi, pi, 8, true);
        for k in 0..8 {
            assert!((r.centre(k) - (-pi + k as f64 * pi / 4.0)).abs() < 1e-12);
        }
        // +π and −π are one point: the same cell.
        let net = RbfNetwork::new(vec![r]).unwrap();
        assert_eq!(net.cell(&[pi - 1e-12]), net.cell(&[-pi]));
    }

    #[test]
    fn rejects_bad_grids() {
        assert_eq!(RbfNetwork::new(vec![]), Err(RbfError::NoDimensions));
        assert!(matches!(
            RbfNetwork::new(vec![dim(1.0, 1.0, 3, false)]),
            Err(RbfError::BadRange { index: 0, .. })
        ));
        assert!(matches!(
            RbfNetwork::new(vec![dim(0.0, 1.0, 3, false), dim(0.0, 1.0, 0, false)]),
            Err(RbfError::NoPartitions { index: 1 })
        ));
        assert!(matches!(
            RbfNetwork::new(vec![dim(0.0, 1.0, 2, true)]),
            Err(RbfError::PeriodicTooSmall { needed: 3, .. })
        ));
    }
}
