//! IEPF, iterative end-point fit (split-and-merge's split), SPEC §2.4, thesis alg. 8.
//!
//! As split-and-merge is used in practice (Nguyen et al. 2005 run a breakpoint
//! detector before IEPF):
//! 1. **Clusters**: the valid readings are cut where consecutive points are farther
//!    apart than `max_gap`; clusters of fewer than `min_cluster` points (isolated
//!    short returns, e.g. chair legs) are set aside (unassociated), and consecutive
//!    surviving clusters whose facing ends are within `max_gap` are joined again
//!    (a wall cut only by clutter in front of it).
//! 2. **Split**: each cluster is split recursively at the point farthest from the
//!    chord joining its first and last points while that distance exceeds `t`. The
//!    split point starts both halves.
//! 3. **Merge**: pieces of fewer than `post.min_points` are dropped; consecutive
//!    pieces with similar lines (app. B, `similarity`) or whose union lies within
//!    `max_spread` of its TLS line (the merge of split-and-merge: a split at a point
//!    in the middle of a wall, farthest from a long chord across other walls, is
//!    undone here), and whose facing ends are within `max_gap`, merge and are
//!    refitted.
//! 4. **Outliers**: points farther than `max_residual` from their segment's TLS line
//!    are removed and the line refitted; then the shared clean-up of
//!    [`PostOptions`] gives each split point to the closer line.
use crate::post::{Acc, Cands, finalize, with_scratch};
use crate::{Extractor, LineMap, OptionsError, PostOptions, Scan};
use glm_fit::{GlmRng, LineSimilarity};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Options of [`Iepf`] (and of [`crate::Rlf`]).
///
/// ```
/// let o = glm_extract::IepfOptions::default();
/// assert_eq!(o.t, 0.05);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IepfOptions {
    /// t: a set is split while its farthest point is more than `t` from the
    /// reference line (the chord for IEPF, the TLS fit for RLF), metres. Default
    /// 0.05 m (2.5 σ of the default sensor).
    pub t: f64,
    /// Consecutive valid points farther apart than this start a new run before any
    /// split (a Cartesian SBD), metres. Default 0.25 m (the SLD t_b).
    pub max_gap: f64,
    /// Clusters (runs between gaps wider than `max_gap`) of fewer points are set
    /// aside before the split, points. Short returns in front of a wall are
    /// isolated readings that would otherwise cut every wall; 1 keeps every
    /// cluster. Default 2 (a single reading between gaps; tuned on seeds
    /// 12345/2024/99: 3 also drops the many 2-point runs of wall between short
    /// returns).
    pub min_cluster: usize,
    /// Consecutive split pieces merge when their TLS lines are similar by this
    /// measure (app. B) and their facing ends are within `max_gap`. Default
    /// [`LineSimilarity::default`] (3°, 5 cm, a ≥ 0.5).
    pub similarity: LineSimilarity,
    /// Consecutive close pieces also merge when every point of their union is
    /// within this distance of the union's TLS line (the merge test of
    /// split-and-merge; app. B similarity cannot judge short noisy pieces),
    /// metres; `f64::INFINITY` disables. Default 0.06 m (3 σ of the default sensor).
    pub max_spread: f64,
    /// Points of a merged segment farther than this from its TLS line are removed
    /// before the final fit (repeatedly, refitting), metres; `f64::INFINITY`
    /// disables. Default 0.05 m (2.5 σ of the default sensor).
    pub max_residual: f64,
    /// Shared clean-up and acceptance (defaults of [`PostOptions`]).
    pub post: PostOptions,
}

impl Default for IepfOptions {
    fn default() -> Self {
        IepfOptions {
            t: 0.05,
            max_gap: 0.25,
            min_cluster: 2,
            similarity: LineSimilarity::default(),
            max_spread: 0.06,
            max_residual: 0.05,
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
    options: IepfOptions,
}

impl Iepf {
    /// Iepf with `options`, validated ([`IepfOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{Iepf, IepfOptions};
    /// let e = Iepf::new(IepfOptions { t: 0.02, ..Default::default() }).unwrap();
    /// assert_eq!(e.options().t, 0.02);
    /// assert!(Iepf::new(IepfOptions { t: 0.0, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: IepfOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(Iepf { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::Iepf::default().options().t, 0.05);
    /// ```
    pub fn options(&self) -> &IepfOptions {
        &self.options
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
                        let d = line.distance(x[i], y[i]);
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

/// Step 1 (clusters): cuts `valid` at gaps wider than `max_gap`, sets aside runs
/// of fewer than `min_cluster` points and joins consecutive surviving runs whose
/// facing ends are within `max_gap` or only `1..=max_skipped` readings apart (the
/// readings between were set aside or invalid: clutter in front of one wall).
/// Fills `members` (reading indices in scan order) and `groups` (ranges of
/// `members`).
pub(crate) fn clusters(
    scan: &Scan,
    valid: &[usize],
    max_gap: f64,
    max_skipped: usize,
    min_cluster: usize,
    members: &mut Vec<usize>,
    groups: &mut Vec<(usize, usize)>,
) {
    let (x, y) = (scan.x(), scan.y());
    let gap = |p: usize, q: usize| {
        let d = crate::post::dist(x[q] - x[p], y[q] - y[p]);
        d.is_nan() || d > max_gap
    };
    members.clear();
    groups.clear();
    let mut start = 0;
    for k in 1..=valid.len() {
        if k < valid.len() && !gap(valid[k - 1], valid[k]) {
            continue;
        }
        let run = &valid[start..k];
        start = k;
        if run.len() < min_cluster.max(1) {
            continue;
        }
        let join = members
            .last()
            .is_some_and(|&l| !gap(l, run[0]) || bridged(l, run[0], max_skipped));
        members.extend_from_slice(run);
        match groups.last_mut() {
            Some(last) if join => last.1 = members.len(),
            _ => groups.push((members.len() - run.len(), members.len())),
        }
    }
}

/// Whether readings `l < f` are separated by at least one and at most
/// `max_skipped` readings (SPEC §2.3's k_d): a gap left by set-aside clutter.
fn bridged(l: usize, f: usize, max_skipped: usize) -> bool {
    l + 1 < f && f - l - 1 <= max_skipped
}

/// Drops candidates of fewer than `min_points`, then merges consecutive candidates
/// whose TLS lines are similar and whose facing ends are shared, within `max_gap`
/// or only `1..=max_skipped` readings apart, refitting the merged line (SMSM's
/// step 4, app. B). With `max_spread` finite, close neighbours also merge when
/// every point of their union is within `max_spread` of the union's TLS line (the
/// merge test of split-and-merge; app. B similarity in (α, r) is blind to the
/// collinearity of short pieces far from the foot of their normal).
pub(crate) fn merge_similar(
    scan: &Scan,
    cands: &mut Cands,
    min_points: usize,
    max_gap: f64,
    max_skipped: usize,
    similarity: &LineSimilarity,
    max_spread: f64,
) {
    for s in cands.sets_mut() {
        if s.len() < min_points {
            s.clear();
        }
    }
    cands.compact();
    let (x, y) = (scan.x(), scan.y());
    let dist = |i: usize, j: usize| crate::post::dist(x[j] - x[i], y[j] - y[i]);
    let sets = cands.sets_mut();
    let mut w = 0;
    // Sums of the last kept segment, updated as pieces join it.
    let mut prev_acc = Acc::default();
    for r in 0..sets.len() {
        let cur_acc = Acc::of(scan, &sets[r]);
        if w > 0 {
            let (prev, cur) = (&sets[w - 1], &sets[r]);
            let (l, f) = (prev[prev.len() - 1], cur[0]);
            let close = l == f || (l < f && (dist(l, f) <= max_gap || bridged(l, f, max_skipped)));
            let cur = &cur[usize::from(l == f)..];
            let mut union = prev_acc;
            for &i in cur {
                union.add(x[i], y[i]);
            }
            let merge = close
                && (match (prev_acc.nf(), cur_acc.nf()) {
                    (Some(a), Some(b)) => similarity.are_similar(&a.line(), &b.line()),
                    _ => false,
                } || (max_spread.is_finite()
                    && union.nf().is_some_and(|u| {
                        cur.iter()
                            .chain(prev.iter())
                            .all(|&i| u.distance(x[i], y[i]) <= max_spread)
                    })));
            if merge {
                let (left, right) = sets.split_at_mut(r);
                let (dst, src) = (&mut left[w - 1], &right[0]);
                let skip = usize::from(dst.last() == src.first());
                dst.extend_from_slice(&src[skip..]);
                prev_acc = union;
                continue;
            }
        }
        sets.swap(w, r);
        w += 1;
        prev_acc = cur_acc;
    }
    for set in &mut sets[w..] {
        set.clear();
    }
    cands.compact();
}

/// Removes from every candidate the points farther than `max_residual` from its
/// TLS line, refitting after each pass (at most 3 passes: the line moves little
/// once the gross outliers are gone).
pub(crate) fn reject_outliers(scan: &Scan, cands: &mut Cands, max_residual: f64) {
    if max_residual.is_nan() || max_residual == f64::INFINITY {
        return;
    }
    let (x, y) = (scan.x(), scan.y());
    for s in cands.sets_mut() {
        for _ in 0..3 {
            let Some(line) = Acc::of(scan, s).nf() else {
                break;
            };
            let n = s.len();
            s.retain(|&i| line.distance(x[i], y[i]) <= max_residual);
            if s.len() == n || s.len() < 2 {
                break;
            }
        }
    }
}

/// Scratch of IEPF and RLF: splitter, cluster members, cluster ranges.
pub(crate) type Scratch = (SplitScratch, Vec<usize>, Vec<(usize, usize)>);

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

pub(crate) fn extract_split(
    scan: &Scan,
    o: &IepfOptions,
    reference: Reference,
    key: &'static std::thread::LocalKey<RefCell<Scratch>>,
    out: &mut LineMap,
) {
    with_scratch(key, |(s, members, groups)| {
        s.cands.clear();
        clusters(
            scan,
            scan.valid_indices(),
            o.max_gap,
            o.post.sld.max_skipped,
            o.min_cluster,
            members,
            groups,
        );
        for &(a, b) in groups.iter() {
            split_run(scan, &members[a..b], o.t, reference, s);
        }
        merge_similar(
            scan,
            &mut s.cands,
            o.post.min_points.max(2),
            o.max_gap,
            o.post.sld.max_skipped,
            &o.similarity,
            o.max_spread,
        );
        reject_outliers(scan, &mut s.cands, o.max_residual);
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
