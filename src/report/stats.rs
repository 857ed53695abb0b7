//! Rank statistics for Table 2: ranks with shared ties, Spearman's ρ and Kendall's τ-b between
//! our ranks and the paper's, and percentile intervals of bootstrap replicates.

/// Rank 1 for the best value, where `better(a, b)` says a is strictly better than b; ties share
/// the rank 1 + (number of strictly better values), as the paper's "4 4 4" for the three
/// highest Flx. `None` values rank after every value and share the last rank among themselves.
pub fn ranks_by<T>(values: &[Option<T>], better: impl Fn(&T, &T) -> bool) -> Vec<usize> {
    values
        .iter()
        .map(|v| {
            1 + values
                .iter()
                .filter(|w| match (w, v) {
                    (Some(w), Some(v)) => better(w, v),
                    (Some(_), None) => true,
                    _ => false,
                })
                .count()
        })
        .collect()
}

/// Rank 1 for the least value (Co, Flx: "ordered numerically, 1 least").
pub fn ranks_ascending(values: &[Option<f64>]) -> Vec<usize> {
    ranks_by(values, |a, b| a < b)
}

/// Rank 1 for the greatest value (BDI, robustness: more is better).
pub fn ranks_descending(values: &[Option<f64>]) -> Vec<usize> {
    ranks_by(values, |a, b| a > b)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Pearson's correlation; `None` when either side is constant or the lengths differ.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let (mx, my) = (mean(x), mean(y));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// Average ranks (1-based), ties getting the mean of the positions they span: the ranks
/// Spearman's ρ is defined on.
pub fn average_ranks(x: &[f64]) -> Vec<f64> {
    // Sorted once: a value's rank is (number strictly less) + (number equal + 1) / 2.
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    x.iter()
        .map(|v| {
            let less = sorted.partition_point(|w| w < v) as f64;
            let equal = (sorted.partition_point(|w| w <= v) as f64) - less;
            less + (equal + 1.0) / 2.0
        })
        .collect()
}

/// Spearman's ρ: Pearson's correlation of the average ranks (ties handled as usual).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&average_ranks(x), &average_ranks(y))
}

/// Kendall's τ-b (ties on either side reduce the denominator); `None` when a side is constant.
pub fn kendall(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let (mut concordant, mut discordant, mut ties_x, mut ties_y) = (0i64, 0i64, 0i64, 0i64);
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let dx = x[i].partial_cmp(&x[j])?;
            let dy = y[i].partial_cmp(&y[j])?;
            use std::cmp::Ordering::Equal;
            match (dx, dy) {
                (Equal, Equal) => {}
                (Equal, _) => ties_x += 1,
                (_, Equal) => ties_y += 1,
                _ if dx == dy => concordant += 1,
                _ => discordant += 1,
            }
        }
    }
    let n1 = (concordant + discordant + ties_x) as f64;
    let n2 = (concordant + discordant + ties_y) as f64;
    (n1 > 0.0 && n2 > 0.0).then(|| (concordant - discordant) as f64 / (n1 * n2).sqrt())
}

/// The `q`-quantile (0..=1) of `values` by linear interpolation between order statistics;
/// `None` for no values.
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    Some(sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_share_ties_as_the_paper_does() {
        // Table 2's Flx column: V1..V3 tie for the highest value and all get rank 4.
        let flx = [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0, 0.0, 0.056, 0.119].map(Some);
        assert_eq!(ranks_ascending(&flx), vec![4, 4, 4, 1, 2, 3]);
        assert_eq!(ranks_descending(&flx), vec![1, 1, 1, 6, 5, 4]);
        // Missing values rank last together.
        let with_none = [Some(2.0), None, Some(5.0), None];
        assert_eq!(ranks_descending(&with_none), vec![2, 3, 1, 3]);
        assert_eq!(ranks_ascending(&with_none), vec![1, 3, 2, 3]);
    }

    #[test]
    fn correlations_by_hand() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0];
        let reversed = [5.0, 4.0, 3.0, 2.0, 1.0];
        assert_eq!(spearman(&a, &a), Some(1.0));
        assert_eq!(spearman(&a, &reversed), Some(-1.0));
        assert_eq!(kendall(&a, &a), Some(1.0));
        assert_eq!(kendall(&a, &reversed), Some(-1.0));
        // One swapped pair of five: 9 concordant, 1 discordant → τ = 0.8; ρ = 1 − 6·2/120.
        let swapped = [2.0, 1.0, 3.0, 4.0, 5.0];
        assert!((kendall(&a, &swapped).unwrap() - 0.8).abs() < 1e-12);
        assert!((spearman(&a, &swapped).unwrap() - 0.9).abs() < 1e-12);
        // Ties: x = 1 1 2, y = 1 2 3 → one tie in x, 2 concordant: τ-b = 2/√(2·3).
        let t = kendall(&[1.0, 1.0, 2.0], &[1.0, 2.0, 3.0]).unwrap();
        assert!((t - 2.0 / 6f64.sqrt()).abs() < 1e-12);
        // A constant side has no correlation.
        assert_eq!(spearman(&[4.0, 4.0, 4.0], &a[..3]), None);
        assert_eq!(kendall(&[4.0, 4.0, 4.0], &a[..3]), None);
        assert_eq!(
            average_ranks(&[4.0, 4.0, 4.0, 1.0]),
            vec![3.0, 3.0, 3.0, 1.0]
        );
    }

    #[test]
    fn quantiles_interpolate() {
        let v = [3.0, 1.0, 2.0, 4.0];
        assert_eq!(quantile(&v, 0.0), Some(1.0));
        assert_eq!(quantile(&v, 1.0), Some(4.0));
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        assert_eq!(quantile(&[], 0.5), None);
    }
}
