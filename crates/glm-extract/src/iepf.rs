//! IEPF, iterative end-point fit (split-and-merge's split), SPEC §2.4, thesis alg. 8.
//!
//! The valid readings are first cut where consecutive points are farther apart than
//! `max_gap`; each run is then split recursively at the point farthest from the
//! chord joining its first and last points while that distance exceeds `t`. The
//! split point starts both halves. Neighbouring pieces whose union passes the split
//! test again are merged back (the merge of split-and-merge); the shared clean-up of
//! [`PostOptions`] gives each split point to the closer line.
use crate::post::{Acc, Cands, Nf, finalize, with_scratch};
use crate::{Extractor, LineMap, PostOptions, Scan};
use glm_fit::{GlmRng, Line};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Options of [`Iepf`] (and of [`crate::Rlf`]).
///
/// ```
/// let o = glm_extract::IepfOptions::default();
/// assert_eq!(o.t, 0.05);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IepfOptions {
    /// t: a set is split while its farthest point is more than `t` from the
    /// reference line (the chord for IEPF, the TLS fit for RLF), metres. Default
    /// 0.05 m (2.5 σ of the default sensor).
    pub t: f64,
    /// Consecutive valid points farther apart than this start a new run before any
    /// split (a Cartesian SBD), metres. Default 0.25 m (the SLD t_b).
    pub max_gap: f64,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]).
    pub post: PostOptions,
}

impl Default for IepfOptions {
    fn default() -> Self {
        IepfOptions {
            t: 0.05,
            max_gap: 0.25,
            post: PostOptions::default(),
        }
    }
}

/// The IEPF extractor (registry name `iepf`).
///
/// ```
/// use glm_extract::{Extractor, Iepf, Scan};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=20).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = Iepf::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Iepf {
    /// The options.
    pub options: IepfOptions,
}

impl Iepf {
    /// IEPF with `options`.
    ///
    /// ```
    /// let e = glm_extract::Iepf::new(glm_extract::IepfOptions { t: 0.02, ..Default::default() });
    /// assert_eq!(e.options.t, 0.02);
    /// ```
    pub fn new(options: IepfOptions) -> Self {
        Iepf { options }
    }
}

/// Which reference line the recursive split measures distances to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Reference {
    /// The chord joining the first and last points (IEPF).
    Chord,
    /// The TLS line of the set (RLF).
    Fit,
}

/// Scratch of the recursive splitters.
#[derive(Debug, Default)]
pub(crate) struct SplitScratch {
    pub(crate) cands: Cands,
    pub(crate) stack: Vec<(usize, usize)>,
}

/// Index (into `run`, strictly inside) and distance of the point farthest from the
/// chord of `run[a]`, `run[b]`.
fn farthest_from_chord(scan: &Scan, run: &[usize], a: usize, b: usize) -> (usize, f64) {
    let (x, y) = (scan.x(), scan.y());
    let (ax, ay) = (x[run[a]], y[run[a]]);
    let (dx, dy) = (x[run[b]] - ax, y[run[b]] - ay);
    let len = (dx * dx + dy * dy).sqrt();
    let mut best = (a + 1, -1.0);
    for (k, &i) in run.iter().enumerate().take(b).skip(a + 1) {
        let (ux, uy) = (x[i] - ax, y[i] - ay);
        let d = if len > 0.0 {
            (dx * uy - dy * ux).abs() / len
        } else {
            (ux * ux + uy * uy).sqrt()
        };
        if d > best.1 {
            best = (k, d);
        }
    }
    best
}

/// Splits `run` (reading indices in scan order) recursively and appends the accepted
/// pieces to `scratch.cands`, in scan order. Neighbouring pieces share their split
/// point.
pub(crate) fn split_run(
    scan: &Scan,
    run: &[usize],
    t: f64,
    reference: Reference,
    scratch: &mut SplitScratch,
) {
    if run.len() < 2 {
        return;
    }
    let (x, y) = (scan.x(), scan.y());
    scratch.stack.clear();
    scratch.stack.push((0, run.len() - 1));
    // Depth-first, left half first: pieces come out in scan order.
    while let Some((a, b)) = scratch.stack.pop() {
        if b - a < 2 {
            scratch.cands.push_slice(&run[a..=b]);
            continue;
        }
        let split = match reference {
            Reference::Chord => {
                let (k, d) = farthest_from_chord(scan, run, a, b);
                (d > t).then_some(k)
            }
            Reference::Fit => match Acc::of(scan, &run[a..=b]).nf() {
                Some(line) => {
                    let (mut k, mut dmax) = (a, -1.0);
                    for (j, &i) in run.iter().enumerate().take(b + 1).skip(a) {
                        let d = line.dist(x[i], y[i]);
                        if d > dmax {
                            (k, dmax) = (j, d);
                        }
                    }
                    if dmax <= t {
                        None
                    } else if k == a || k == b {
                        // The fit is worst at an end: split where the chord is
                        // worst instead, so that every split makes progress.
                        Some(farthest_from_chord(scan, run, a, b).0)
                    } else {
                        Some(k)
                    }
                }
                None => None,
            },
        };
        match split {
            Some(k) => {
                scratch.stack.push((k, b));
                scratch.stack.push((a, k));
            }
            None => scratch.cands.push_slice(&run[a..=b]),
        }
    }
}

/// Largest distance of the points of `a` and `b` to the reference line of their
/// union (chord from the first point of `a` to the last of `b`, or TLS fit).
fn union_spread(scan: &Scan, a: &[usize], b: &[usize], reference: Reference) -> f64 {
    let (x, y) = (scan.x(), scan.y());
    let line = match reference {
        Reference::Chord => Line::through_points(scan.point(a[0]), scan.point(b[b.len() - 1]))
            .ok()
            .map(|l| Nf::of(&l)),
        Reference::Fit => {
            let mut m = Acc::of(scan, a);
            for &i in b {
                m.add(x[i], y[i]);
            }
            m.nf()
        }
    };
    let Some(line) = line else {
        return f64::INFINITY;
    };
    a.iter()
        .chain(b)
        .map(|&i| line.dist(x[i], y[i]))
        .fold(0.0, f64::max)
}

/// The merge step of split-and-merge: neighbouring pieces that share their split
/// point are joined again while their union passes the split test. (A split at a
/// point in the middle of a wall, farthest from a long chord across other walls,
/// is undone here.)
pub(crate) fn merge_pieces(scan: &Scan, cands: &mut Cands, t: f64, reference: Reference) {
    let sets = cands.sets_mut();
    let mut w = 0;
    for r in 0..sets.len() {
        if w > 0 {
            let (prev, cur) = (&sets[w - 1], &sets[r]);
            if !prev.is_empty()
                && prev.last() == cur.first()
                && union_spread(scan, prev, &cur[1..], reference) <= t
            {
                let (left, right) = sets.split_at_mut(r);
                left[w - 1].extend_from_slice(&right[0][1..]);
                continue;
            }
        }
        sets.swap(w, r);
        w += 1;
    }
    for set in &mut sets[w..] {
        set.clear();
    }
}

/// Cuts `valid` at gaps wider than `max_gap` and splits every run.
pub(crate) fn split_all(
    scan: &Scan,
    valid: &[usize],
    t: f64,
    max_gap: f64,
    reference: Reference,
    scratch: &mut SplitScratch,
) {
    let (x, y) = (scan.x(), scan.y());
    let mut start = 0;
    for k in 1..=valid.len() {
        let cut = k == valid.len() || {
            let (p, q) = (valid[k - 1], valid[k]);
            let d = crate::post::dist(x[q] - x[p], y[q] - y[p]);
            d.is_nan() || d > max_gap
        };
        if cut {
            split_run(scan, &valid[start..k], t, reference, scratch);
            start = k;
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<SplitScratch> = RefCell::default();
}

pub(crate) fn extract_split(
    scan: &Scan,
    o: &IepfOptions,
    reference: Reference,
    key: &'static std::thread::LocalKey<RefCell<SplitScratch>>,
    out: &mut LineMap,
) {
    with_scratch(key, |s| {
        s.cands.clear();
        split_all(scan, scan.valid_indices(), o.t, o.max_gap, reference, s);
        merge_pieces(scan, &mut s.cands, o.t, reference);
        finalize(scan, &mut s.cands, &o.post, out);
    });
}

impl Extractor for Iepf {
    fn name(&self) -> &str {
        "iepf"
    }

    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        extract_split(scan, &self.options, Reference::Chord, &SCRATCH, out);
    }
}
