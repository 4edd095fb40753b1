//! The sums behind IRLS (SPEC §1.2): the weighted moments of one reweighting step
//! over any [`PointSet`], in interleaved lanes, the slice form of a point set, and
//! the median of the residuals.
use crate::estimators::tls::unrolled;
use crate::{Line, Moments, Point2, PointSet};

pub(crate) type SumArgs<'a> = (&'a Line, f64, (f64, f64));

/// The slice form of a point set: `points` (or `points[j]` for j in `subset`),
/// weighted by `weights[i]`, indexed like `points`.
pub(crate) struct SliceView<'a> {
    pub(crate) points: &'a [Point2],
    pub(crate) weights: Option<&'a [f64]>,
    pub(crate) subset: Option<&'a [usize]>,
}

impl SliceView<'_> {
    #[inline(always)]
    fn index(&self, j: usize) -> usize {
        self.subset.map_or(j, |s| s[j])
    }
}

impl PointSet for SliceView<'_> {
    #[inline(always)]
    fn len(&self) -> usize {
        self.subset.map_or(self.points.len(), <[usize]>::len)
    }

    #[inline(always)]
    fn xy(&self, j: usize) -> (f64, f64) {
        let p = &self.points[self.index(j)];
        (p.x, p.y)
    }

    #[inline(always)]
    fn weight(&self, j: usize) -> f64 {
        self.weights.map_or(1.0, |w| w[self.index(j)])
    }
}

/// The weighted moment sums of one IRLS step in `L` interleaved lanes (see
/// [`crate::estimators::tls`]): those with the weights when `W1`, with the squared
/// weights when `SQ` (the others stay 0); points of weight 0 add exact zeros.
#[inline(always)]
pub(crate) fn sums<const W1: bool, const SQ: bool, P, const L: usize, W>(
    set: &P,
    geo: SumArgs<'_>,
    wf: W,
) -> Moments
where
    P: PointSet + ?Sized,
    W: Fn(f64) -> f64,
{
    let (line, inv, shift) = geo;
    let (s, c) = line.alpha().sin_cos();
    let r = line.r();
    let (sx, sy) = shift;
    let mut acc = [[0.0f64; L]; 6];
    let mut acc2 = [[0.0f64; L]; 6];
    let mut count = 0usize;
    let mut add = |x: f64, y: f64, a: f64, k: usize| {
        let e = (x * c + y * s - r) * inv;
        let w = a * wf(e);
        let (u, v) = (x - sx, y - sy);
        let t = [1.0, u, v, u * u, v * v, u * v];
        for q in 0..6 {
            if W1 {
                acc[q][k] += w * t[q];
            }
            if SQ {
                acc2[q][k] += w * w * t[q];
            }
        }
        count += (w > 0.0) as usize;
    };
    match set.as_soa_subset() {
        // One lane, in the set's order, weight 1: the same sums as the generic loop.
        Some((xs, ys, subset)) if L == 1 => {
            for &i in subset {
                add(xs[i], ys[i], 1.0, 0);
            }
        }
        _ => unrolled::<L>(set.len(), |j, k| {
            let (x, y) = set.xy(j);
            add(x, y, set.weight(j), k);
        }),
    }
    let mut w = [0.0; 6];
    let mut w2 = [0.0; 6];
    for q in 0..6 {
        w[q] = acc[q].iter().sum();
        w2[q] = acc2[q].iter().sum();
    }
    Moments::from_sums(shift, count, w, w2)
}

/// Median of `v` (reorders it); 0 for an empty slice.
pub(crate) fn median(v: &mut [f64]) -> f64 {
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    let mid = n / 2;
    let (lo, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    let m = *m;
    if n % 2 == 1 {
        m
    } else {
        let below = lo.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (below + m)
    }
}
