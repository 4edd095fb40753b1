//! Nearest-neighbour search over the points of a reference scan (SPEC §5, the
//! association step of every matcher).
//!
//! Two exact structures with the same interface:
//! - [`KdIndex`]: a kiddo kd-tree (`O(log n)` per query, any point order);
//! - [`BearingIndex`]: exploits scan order. Points are sorted by bearing; a query walks
//!   outwards from its own bearing and stops as soon as the lower bound
//!   `|q| sin Δφ` on the distance of every further point exceeds the best distance
//!   found (or the gate). Exact, no tree, and typically 1–3 beams per query once
//!   the estimate is close.
//!
//! The criterion bench `slam/nn` compares them on a 361-beam benchmark scan: the
//! bearing index builds in 11 µs against the kd-tree's 22 µs, but the 361 queries
//! of one matching iteration take 122 µs against 33 µs, so the kd-tree wins
//! ([`NnKind::default`]): a matcher queries 5–20 times per build.
use glm_fit::wrap_angle;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Which nearest-neighbour structure a [`crate::Keyframe`] builds.
///
/// ```
/// assert_eq!(glm_slam::NnKind::default(), glm_slam::NnKind::KdTree);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum NnKind {
    /// kiddo kd-tree (the default: 3.7× faster queries than [`NnKind::Bearing`] in
    /// the bench `slam/nn`, 33 µs against 122 µs for the 361 queries of a scan).
    #[default]
    KdTree,
    /// Bearing-ordered scan structure (2× faster to build, slower to query).
    Bearing,
}

/// Exact nearest-neighbour queries on a fixed point set.
pub trait NearestNeighbour {
    /// The index (into the build slice) and squared distance of the point nearest to
    /// `(x, y)` among those closer than `max_dist` (metres); `None` when there is none.
    fn nearest_within(&self, x: f64, y: f64, max_dist: f64) -> Option<(usize, f64)>;
}

/// A kiddo kd-tree over 2D points.
///
/// ```
/// use glm_slam::{KdIndex, NearestNeighbour};
/// let idx = KdIndex::new(&[0.0, 1.0, 2.0], &[0.0, 0.0, 0.0]);
/// assert_eq!(idx.nearest_within(1.2, 0.1, 1.0).unwrap().0, 1);
/// assert!(idx.nearest_within(10.0, 0.0, 1.0).is_none());
/// ```
pub struct KdIndex {
    tree: Option<ImmutableKdTree<f64, 2>>,
}

impl KdIndex {
    /// Builds the tree over `(x[i], y[i])` (equal lengths; extra entries ignored).
    pub fn new(x: &[f64], y: &[f64]) -> KdIndex {
        let pts: Vec<[f64; 2]> = x.iter().zip(y).map(|(&a, &b)| [a, b]).collect();
        let tree = if pts.is_empty() || pts.len() > u32::MAX as usize {
            None
        } else {
            ImmutableKdTree::new_from_slice(&pts).ok()
        };
        KdIndex { tree }
    }

    /// Indices of the `k` nearest points to `(x, y)`, nearest first, into `out`.
    ///
    /// ```
    /// let idx = glm_slam::KdIndex::new(&[0.0, 1.0, 2.0, 3.0], &[0.0; 4]);
    /// let mut out = Vec::new();
    /// idx.k_nearest(0.9, 0.0, 2, &mut out);
    /// assert_eq!(out, vec![1, 0]);
    /// ```
    pub fn k_nearest(&self, x: f64, y: f64, k: usize, out: &mut Vec<usize>) {
        out.clear();
        let (Some(tree), Some(k)) = (&self.tree, std::num::NonZeroUsize::new(k)) else {
            return;
        };
        let res = tree
            .query(&[x, y])
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute();
        out.extend(res.iter().map(|r| r.item as usize));
    }
}

impl NearestNeighbour for KdIndex {
    fn nearest_within(&self, x: f64, y: f64, max_dist: f64) -> Option<(usize, f64)> {
        let tree = self.tree.as_ref()?;
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let r = tree
            .query(&[x, y])
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute();
        (r.distance < max_dist * max_dist).then_some((r.item as usize, r.distance))
    }
}

/// Exact nearest neighbour exploiting the angular order of a scan (see the module
/// docs). Points are given in the sensor frame of the scan they come from.
///
/// ```
/// use glm_slam::{BearingIndex, NearestNeighbour};
/// let xs: Vec<f64> = (0..50).map(|i| 2.0).collect();
/// let ys: Vec<f64> = (0..50).map(|i| -1.0 + 0.04 * i as f64).collect();
/// let idx = BearingIndex::new(&xs, &ys);
/// let (i, d2) = idx.nearest_within(2.1, 0.01, 0.5).unwrap();
/// assert_eq!(i, 25);
/// assert!((d2 - 0.0101).abs() < 1e-9);
/// ```
pub struct BearingIndex {
    /// Bearings, sorted increasing, in (−π, π].
    bearing: Vec<f64>,
    /// Point coordinates in bearing order.
    x: Vec<f64>,
    y: Vec<f64>,
    /// Build index of each sorted entry.
    id: Vec<usize>,
}

impl BearingIndex {
    /// Builds the index over `(x[i], y[i])`; non-finite points are skipped.
    pub fn new(x: &[f64], y: &[f64]) -> BearingIndex {
        let mut order: Vec<(f64, usize)> = x
            .iter()
            .zip(y)
            .enumerate()
            .filter(|(_, (a, b))| a.is_finite() && b.is_finite())
            .map(|(i, (&a, &b))| (b.atan2(a), i))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        BearingIndex {
            bearing: order.iter().map(|o| o.0).collect(),
            x: order.iter().map(|o| x[o.1]).collect(),
            y: order.iter().map(|o| y[o.1]).collect(),
            id: order.iter().map(|o| o.1).collect(),
        }
    }

    #[inline]
    fn bound(rq: f64, dphi: f64) -> f64 {
        // Lower bound on |p − q| for any p at angular distance dphi from q's bearing.
        if dphi >= FRAC_PI_2 {
            rq
        } else {
            rq * dphi.sin()
        }
    }
}

impl NearestNeighbour for BearingIndex {
    fn nearest_within(&self, x: f64, y: f64, max_dist: f64) -> Option<(usize, f64)> {
        let n = self.bearing.len();
        if n == 0 || !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let phi = y.atan2(x);
        let rq = (x * x + y * y).sqrt();
        let start = self.bearing.partition_point(|&b| b < phi) % n;
        let mut best = max_dist;
        let mut best2 = max_dist * max_dist;
        let mut found = None;
        let mut check = |k: usize, best: &mut f64, best2: &mut f64| {
            let dx = self.x[k] - x;
            let dy = self.y[k] - y;
            let d2 = dx * dx + dy * dy;
            if d2 < *best2 {
                *best2 = d2;
                *best = d2.sqrt();
                found = Some((self.id[k], d2));
            }
        };
        // Walk upwards (increasing bearing, wrapping) and downwards alternately.
        let (mut up, mut down) = (0usize, 1usize);
        let (mut up_open, mut down_open) = (true, true);
        while (up_open || down_open) && up + down <= n {
            if up_open {
                let k = (start + up) % n;
                if Self::bound(rq, wrap_angle(self.bearing[k] - phi).abs()) >= best {
                    up_open = false;
                } else {
                    check(k, &mut best, &mut best2);
                    up += 1;
                }
            }
            if down_open && up + down <= n {
                let k = (start + n - down % n) % n;
                if Self::bound(rq, wrap_angle(self.bearing[k] - phi).abs()) >= best {
                    down_open = false;
                } else {
                    check(k, &mut best, &mut best2);
                    down += 1;
                }
            }
        }
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn bearing_index_agrees_with_kd_tree() {
        let mut rng = glm_fit::rng_from_seed(3);
        let n = 400;
        // A ring of noisy points plus clutter, like a 360° scan.
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for i in 0..n {
            let a = -3.1 + 6.2 * i as f64 / n as f64;
            let r = 2.0 + rng.random_range(-0.5..0.5);
            xs.push(r * a.cos());
            ys.push(r * a.sin());
        }
        let kd = KdIndex::new(&xs, &ys);
        let be = BearingIndex::new(&xs, &ys);
        for _ in 0..2000 {
            let (qx, qy) = (rng.random_range(-4.0..4.0), rng.random_range(-4.0..4.0));
            let a = kd.nearest_within(qx, qy, 0.7);
            let b = be.nearest_within(qx, qy, 0.7);
            match (a, b) {
                (Some(a), Some(b)) => assert!((a.1 - b.1).abs() < 1e-12, "{a:?} {b:?}"),
                (None, None) => {}
                other => panic!("disagree {other:?} at {qx} {qy}"),
            }
        }
    }
}
