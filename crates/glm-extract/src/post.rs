//! The acceptance and clean-up steps every baseline extractor shares (SPEC §2.4):
//! boundary refinement between neighbouring segments, trimming of outlying end
//! points, minimum size, merging across the seam of 360° scans, and the (α, r)
//! covariance from the sensor σ.
//!
//! Extractors collect *candidate supports* (sorted reading indices) in a [`Cands`]
//! pool and hand them to [`finalize`], which fills the [`LineMap`].
use crate::{LineMap, Scan, SldOptions};
use glm_fit::{LineSimilarity, Moments, NormalLine, Segment};
use serde::{Deserialize, Serialize};

/// Acceptance and clean-up options shared by the baseline extractors.
///
/// ```
/// let p = glm_extract::PostOptions::default();
/// assert_eq!(p.sigma, 0.02);
/// assert_eq!(p.min_points, 5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PostOptions {
    /// σ of the sensor's point noise, metres, used for the (α, r) covariance
    /// (`σ² × Moments::covariance_unit`). Default 0.02 m (SPEC, default sensor).
    pub sigma: f64,
    /// Fewest supporting points of an accepted line (≥ 2). Default 5.
    pub min_points: usize,
    /// Shortest accepted segment (distance between the projections of its first and
    /// last points), metres. Default 0.1 m.
    pub min_length: f64,
    /// End points of a segment farther than this from the segment's TLS line are
    /// trimmed (repeatedly, worst end first), metres. Default 0.05 m (2.5 σ).
    pub max_end_residual: f64,
    /// Largest standard deviation of α of an accepted line, radians, from its
    /// covariance (`sigma` above): short or sparse segments whose direction the
    /// noise leaves undetermined are rejected. Default 2°.
    pub max_alpha_std: f64,
    /// Largest standard deviation of r of an accepted line, metres. Default 0.04 m.
    pub max_r_std: f64,
    /// Smallest angle between a line and the beam to its segment's midpoint,
    /// radians: a laser cannot read a surface at such grazing incidence (Borges &
    /// Aldon's λ), so nearly radial "lines" are clutter (e.g. short returns on
    /// neighbouring beams). Default 5°.
    pub min_grazing: f64,
    /// Segments whose supports are at most `sld.max_skipped + 1` readings apart in
    /// scan order exchange boundary points: a boundary point goes to the line it is
    /// closer to. `sld` also decides seam adjacency on 360° scans (default SLD
    /// options, SPEC §2.3).
    pub sld: SldOptions,
    /// Two lines meeting at the seam of a 360° scan are merged when similar by this
    /// measure (app. B). Default [`LineSimilarity::default`] (3°, 5 cm, a ≥ 0.5).
    pub seam_similarity: LineSimilarity,
}

impl Default for PostOptions {
    fn default() -> Self {
        PostOptions {
            sigma: 0.02,
            min_points: 5,
            min_length: 0.1,
            max_end_residual: 0.05,
            max_alpha_std: 2f64.to_radians(),
            max_r_std: 0.04,
            min_grazing: 5f64.to_radians(),
            sld: SldOptions::default(),
            seam_similarity: LineSimilarity::default(),
        }
    }
}

/// A reusable pool of candidate supports (index lists); clearing keeps every inner
/// buffer, so refilling it scan after scan does not allocate.
#[derive(Debug, Default)]
pub(crate) struct Cands {
    sets: Vec<Vec<usize>>,
    n: usize,
    // Largest capacity of any buffer: every buffer handed out is grown to it, so
    // that buffers moving around the pool (sorting, compaction) never need to grow
    // once the pool has seen the largest candidate.
    max_cap: usize,
}

impl Cands {
    pub(crate) fn clear(&mut self) {
        self.n = 0;
        self.max_cap = self.sets.iter().map(Vec::capacity).max().unwrap_or(0);
    }

    /// A new, empty candidate at the end of the pool.
    pub(crate) fn push_new(&mut self) -> &mut Vec<usize> {
        if self.n == self.sets.len() {
            self.sets.push(Vec::new());
        }
        let s = &mut self.sets[self.n];
        s.clear();
        s.reserve_exact(self.max_cap);
        self.n += 1;
        s
    }

    pub(crate) fn push_slice(&mut self, idx: &[usize]) {
        self.push_new().extend_from_slice(idx);
    }

    pub(crate) fn sets(&self) -> &[Vec<usize>] {
        &self.sets[..self.n]
    }

    pub(crate) fn sets_mut(&mut self) -> &mut [Vec<usize>] {
        &mut self.sets[..self.n]
    }

    /// Removes the empty candidates, keeping the order of the others.
    pub(crate) fn compact(&mut self) {
        let mut w = 0;
        for r in 0..self.n {
            if !self.sets[r].is_empty() {
                self.sets.swap(w, r);
                w += 1;
            }
        }
        self.n = w;
    }
}

/// Euclidean norm of (dx, dy) (no overflow care needed at scan scales; much faster
/// than `hypot`).
#[inline]
pub(crate) fn dist(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}

/// Running unweighted TLS sums of a point set (add and remove in O(1)), whose line
/// comes as a [`NormalLine`] without trigonometric calls: the principal direction by the
/// half-angle formulas. The same line as `Moments::line`; used where many fits are
/// needed (growth tests, boundary refinement, trimming). Coordinates are taken
/// relative to the first point added.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Acc {
    n: usize,
    ox: f64,
    oy: f64,
    s: [f64; 5], // Σu, Σv, Σu², Σv², Σuv with (u, v) = p − first point
}

impl Acc {
    pub(crate) fn of(scan: &Scan, set: &[usize]) -> Acc {
        let (x, y) = (scan.x(), scan.y());
        let mut a = Acc::default();
        for &i in set {
            a.add(x[i], y[i]);
        }
        a
    }

    pub(crate) fn count(&self) -> usize {
        self.n
    }

    #[inline]
    fn acc(&mut self, x: f64, y: f64, sign: f64) {
        let (u, v) = (x - self.ox, y - self.oy);
        for (a, t) in self.s.iter_mut().zip([u, v, u * u, v * v, u * v]) {
            *a += sign * t;
        }
    }

    #[inline]
    pub(crate) fn add(&mut self, x: f64, y: f64) {
        if self.n == 0 {
            (self.ox, self.oy) = (x, y);
            self.s = [0.0; 5];
        }
        self.n += 1;
        self.acc(x, y, 1.0);
    }

    #[inline]
    pub(crate) fn remove(&mut self, x: f64, y: f64) {
        self.n = self.n.saturating_sub(1);
        self.acc(x, y, -1.0);
    }

    /// The TLS line, or `None` with fewer than 2 points or no defined direction.
    #[inline]
    pub(crate) fn nf(&self) -> Option<NormalLine> {
        if self.n < 2 {
            return None;
        }
        let n = self.n as f64;
        let (mu, mv) = (self.s[0] / n, self.s[1] / n);
        let cxx = self.s[2] - n * mu * mu;
        let cyy = self.s[3] - n * mv * mv;
        let cxy = self.s[4] - n * mu * mv;
        let (a, b) = (cxx - cyy, 2.0 * cxy);
        let rho = (a * a + b * b).sqrt();
        if !rho.is_finite() || rho <= 1e-14 * (self.s[2] + self.s[3]) || rho <= 1e-300 {
            return None;
        }
        let c2 = a / rho;
        // Direction (dc, ds) of largest spread; the normal is (−ds, dc).
        let dc = (0.5 * (1.0 + c2)).max(0.0).sqrt();
        let ds = (0.5 * (1.0 - c2)).max(0.0).sqrt().copysign(b);
        let (c, s) = (-ds, dc);
        let r = c * (self.ox + mu) + s * (self.oy + mv);
        Some(NormalLine::from_unit_normal(c, s, r))
    }
}

/// Moments of the valid readings `set` of `scan`.
pub(crate) fn moments_of(scan: &Scan, set: &[usize]) -> Moments {
    // A plain loop: `set` holds valid reading indices already, so the checked
    // subset view (one more pass over `set`) is not needed on this hot path.
    let (x, y) = (scan.x(), scan.y());
    let mut m = Moments::new();
    for &i in set {
        m.add(x[i], y[i], 1.0);
    }
    m
}

#[inline]
pub(crate) fn residual(scan: &Scan, line: &NormalLine, i: usize) -> f64 {
    line.distance(scan.x()[i], scan.y()[i])
}

/// Moves boundary points between two candidates adjacent in scan order (`a`
/// before `b`), each to the line it is closer to; a point shared by both is kept by
/// the closer line only.
fn refine_pair(scan: &Scan, a: &mut Vec<usize>, b: &mut Vec<usize>, opts: &PostOptions) {
    let (Some(&a_last), Some(&b_first)) = (a.last(), b.first()) else {
        return;
    };
    if b_first < a_last || b_first - a_last > opts.sld.max_skipped + 1 {
        return;
    }
    let (x, y) = (scan.x(), scan.y());
    let mut ma = Acc::of(scan, a);
    let mut mb = Acc::of(scan, b);
    if b_first == a_last {
        let (Some(la), Some(lb)) = (ma.nf(), mb.nf()) else {
            return;
        };
        if residual(scan, &la, a_last) <= residual(scan, &lb, a_last) || a.len() <= 2 {
            if b.len() > 2 || a.len() <= 2 {
                b.remove(0);
                mb.remove(x[a_last], y[a_last]);
            }
        } else {
            a.pop();
            ma.remove(x[a_last], y[a_last]);
        }
        if a.is_empty() || b.is_empty() || a.last() == b.first() {
            return;
        }
    }
    // Each point moves at most once in each direction: bounded by the set sizes.
    for _ in 0..(a.len() + b.len()) {
        let (Some(la), Some(lb)) = (ma.nf(), mb.nf()) else {
            return;
        };
        let p = a[a.len() - 1];
        if a.len() > 2 && residual(scan, &lb, p) < residual(scan, &la, p) {
            a.pop();
            ma.remove(x[p], y[p]);
            b.insert(0, p);
            mb.add(x[p], y[p]);
            continue;
        }
        let q = b[0];
        if b.len() > 2 && residual(scan, &la, q) < residual(scan, &lb, q) {
            b.remove(0);
            mb.remove(x[q], y[q]);
            a.push(q);
            ma.add(x[q], y[q]);
            continue;
        }
        break;
    }
}

/// Trims end points farther than `t` from the set's TLS line, worst end first.
fn trim_ends(scan: &Scan, set: &mut Vec<usize>, t: f64) {
    let (x, y) = (scan.x(), scan.y());
    let mut m = Acc::of(scan, set);
    let (mut lo, mut hi) = (0, set.len());
    while hi - lo > 2 {
        let Some(line) = m.nf() else { break };
        let (i, j) = (set[lo], set[hi - 1]);
        let (ei, ej) = (residual(scan, &line, i), residual(scan, &line, j));
        if ei.max(ej) <= t {
            break;
        }
        if ei >= ej {
            m.remove(x[i], y[i]);
            lo += 1;
        } else {
            m.remove(x[j], y[j]);
            hi -= 1;
        }
    }
    set.truncate(hi);
    set.drain(..lo);
}

/// Whether a line's covariance passes the precision gate of `opts`.
fn precise(cov: &glm_fit::Matrix2, opts: &PostOptions) -> bool {
    cov[(0, 0)] <= opts.max_alpha_std * opts.max_alpha_std
        && cov[(1, 1)] <= opts.max_r_std * opts.max_r_std
}

/// Whether the beam to the segment's midpoint meets the line at `min_grazing` or more.
fn observable(seg: &Segment, opts: &PostOptions) -> bool {
    let d = seg.midpoint().coords.norm();
    d == 0.0 || seg.line().r() >= d * opts.min_grazing.sin()
}

/// Turns the candidates into the map: refine boundaries, trim ends, merge across the
/// seam of 360° scans, drop small segments, fit and push (with covariance), finish.
pub(crate) fn finalize(scan: &Scan, cands: &mut Cands, opts: &PostOptions, out: &mut LineMap) {
    out.clear();
    // Candidates too small to become lines are dropped first (they would only cost
    // fits below); their points stay unassociated.
    let min_points = opts.min_points.max(2);
    for s in cands.sets_mut() {
        if s.len() < min_points {
            s.clear();
        }
    }
    cands.compact();
    let sets = cands.sets_mut();
    for s in sets.iter_mut() {
        if !s.is_sorted() {
            s.sort_unstable();
        }
    }
    if !sets.is_sorted_by_key(|s| s[0]) {
        sets.sort_unstable_by_key(|s| s[0]);
    }
    for k in 1..sets.len() {
        let (left, right) = sets.split_at_mut(k);
        refine_pair(scan, &mut left[k - 1], &mut right[0], opts);
    }
    for s in sets.iter_mut() {
        trim_ends(scan, s, opts.max_end_residual);
    }
    cands.compact();
    let sets = cands.sets_mut();
    // Seam of a full turn: the candidate holding the first readings continues the one
    // holding the last readings.
    let mut seam: Option<(usize, usize)> = None; // (later part, earlier part)
    if scan.wraps_around() && sets.len() >= 2 {
        let first = 0;
        let last = (0..sets.len())
            .max_by_key(|&k| sets[k][sets[k].len() - 1])
            .unwrap_or(0);
        if first != last {
            let (i, j) = (sets[last][sets[last].len() - 1], sets[first][0]);
            let close = crate::sld::joined(scan, i, j, (scan.len() - 1 - i) + j, &opts.sld);
            let (mf, ml) = (
                moments_of(scan, &sets[first]),
                moments_of(scan, &sets[last]),
            );
            if let (true, Ok(lf), Ok(ll)) = (close, mf.line(), ml.line())
                && opts.seam_similarity.are_similar(&lf, &ll)
            {
                seam = Some((last, first));
            }
        }
    }
    if let Some((later, earlier)) = seam {
        let (lo, hi) = (later.min(earlier), later.max(earlier));
        let (left, right) = sets.split_at_mut(hi);
        let (a, b) = (&mut left[lo], &mut right[0]);
        let (later_set, earlier_set) = if later < earlier { (a, b) } else { (b, a) };
        let start = later_set[0];
        let end = earlier_set[earlier_set.len() - 1];
        later_set.append(earlier_set);
        let m = moments_of(scan, later_set);
        if later_set.len() >= min_points
            && let Ok(line) = m.line()
        {
            let seg = Segment::new(line, scan.point(start), scan.point(end));
            let cov = m.covariance_unit(&line) * (opts.sigma * opts.sigma);
            if seg.length() >= opts.min_length && precise(&cov, opts) && observable(&seg, opts) {
                let _ = out.push_with_segment(scan, line, cov, later_set.iter().copied(), seg);
            }
        }
        later_set.clear();
    }
    for s in cands.sets() {
        if s.len() < min_points {
            continue;
        }
        let m = moments_of(scan, s);
        let Ok(line) = m.line() else { continue };
        let seg = Segment::new(line, scan.point(s[0]), scan.point(s[s.len() - 1]));
        if seg.length() < opts.min_length {
            continue;
        }
        let cov = m.covariance_unit(&line) * (opts.sigma * opts.sigma);
        if !precise(&cov, opts) || !observable(&seg, opts) {
            continue;
        }
        let _ = out.push(scan, line, cov, s.iter().copied());
    }
    out.finish(scan);
}

/// Runs `f` with this thread's scratch of type `T` from `key`, or with a fresh one
/// when it is already in use (re-entrant calls, e.g. a wrapper around itself).
pub(crate) fn with_scratch<T: Default, R>(
    key: &'static std::thread::LocalKey<std::cell::RefCell<T>>,
    f: impl FnOnce(&mut T) -> R,
) -> R {
    key.with(|cell| match cell.try_borrow_mut() {
        Ok(mut s) => f(&mut s),
        Err(_) => f(&mut T::default()),
    })
}
