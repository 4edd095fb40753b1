//! The "+ Clus." step of Nguyen et al. 2005 (SPEC §2.4) as a wrapper over any
//! extractor: lines whose parameters are similar (app. B) are merged and refitted
//! by TLS on their joint support.
//!
//! Beyond the bare parameter test, two lines only merge when their segments, projected
//! onto the merged line, are at most `max_gap` apart: collinear walls on both sides of
//! a door stay two lines. Merging repeats until no pair qualifies.
use crate::post::{moments_of, with_scratch};
use crate::{Extractor, LineMap, OptionsError, Scan};
use glm_fit::{GlmRng, Line, LineSimilarity, Segment};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;

/// Options of [`Clus`].
///
/// ```
/// let o = glm_extract::ClusOptions::default();
/// assert_eq!(o.max_gap, 0.5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClusOptions {
    /// When two lines are similar. Default [`LineSimilarity::default`] (3°, 5 cm,
    /// a ≥ 0.5).
    pub similarity: LineSimilarity,
    /// Largest gap between the two segments along the merged line, metres. Default
    /// 0.5 m (`f64::INFINITY` merges on parameters alone, as Nguyen et al.).
    pub max_gap: f64,
    /// σ of the sensor's point noise for the merged covariance, metres. Default
    /// 0.02 m.
    pub sigma: f64,
}

impl Default for ClusOptions {
    fn default() -> Self {
        ClusOptions {
            similarity: LineSimilarity::default(),
            max_gap: 0.5,
            sigma: 0.02,
        }
    }
}

/// An extractor followed by the clustering step (registry names `lt+clus`,
/// `ht+clus`, `em+clus`, `ransac+clus`).
///
/// ```
/// use glm_extract::{Clus, Extractor, Iepf, Scan};
/// use glm_fit::Point2;
/// let pts: Vec<_> = (0..40).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// let e = Clus::new(Iepf::default(), Default::default()).unwrap();
/// assert_eq!(e.name(), "iepf+clus");
/// assert_eq!(e.extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0)).len(), 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Clus<E> {
    inner: E,
    options: ClusOptions,
    name: String,
}

impl<E: Extractor> Clus<E> {
    /// Wraps `inner` with validated `options` ([`ClusOptions::validate`]); the name
    /// is the inner name followed by `+clus`.
    ///
    /// ```
    /// use glm_extract::{Clus, ClusOptions, Extractor, LineTracking};
    /// let e = Clus::new(LineTracking::default(), ClusOptions::default()).unwrap();
    /// assert_eq!((e.name(), e.options().max_gap), ("lt+clus", 0.5));
    /// let bad = ClusOptions { max_gap: f64::NAN, ..Default::default() };
    /// assert!(Clus::new(LineTracking::default(), bad).is_err());
    /// ```
    pub fn new(inner: E, options: ClusOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        let name = format!("{}+clus", inner.name());
        Ok(Clus {
            inner,
            options,
            name,
        })
    }

    /// The wrapped extractor.
    ///
    /// ```
    /// use glm_extract::{Clus, Extractor, HoughExtractor};
    /// assert_eq!(Clus::<HoughExtractor>::default().inner().name(), "ht");
    /// ```
    pub fn inner(&self) -> &E {
        &self.inner
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::Clus::<glm_extract::Iepf>::default().options().max_gap, 0.5);
    /// ```
    pub fn options(&self) -> &ClusOptions {
        &self.options
    }
}

impl<E: Extractor + Default> Default for Clus<E> {
    /// The default inner extractor with the default options.
    fn default() -> Self {
        let inner = E::default();
        let name = format!("{}+clus", inner.name());
        Clus {
            inner,
            options: ClusOptions::default(),
            name,
        }
    }
}

#[derive(Debug, Default)]
struct Scratch {
    map: LineMap,
    sets: Vec<Vec<usize>>,
    lines: Vec<(Line, f64, f64)>, // line, extent along it (min, max)
    orig: Vec<Option<usize>>,     // the inner line, while unmerged
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// Line and extent (min, max coordinate along the line) of a support.
fn fit_extent(scan: &Scan, set: &[usize]) -> Option<(Line, f64, f64)> {
    let line = moments_of(scan, set).line().ok()?;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &i in set {
        let t = line.coordinate(&scan.point(i));
        lo = lo.min(t);
        hi = hi.max(t);
    }
    Some((line, lo, hi))
}

impl<E: Extractor> Extractor for Clus<E> {
    fn name(&self) -> &str {
        &self.name
    }

    fn extract_into(&self, scan: &Scan, rng: &mut GlmRng, out: &mut LineMap) {
        let o = &self.options;
        with_scratch(&SCRATCH, |s| {
            self.inner.extract_into(scan, rng, &mut s.map);
            let n = s.map.len();
            while s.sets.len() < n {
                s.sets.push(Vec::new());
            }
            // Grow every buffer to the largest capacity (they are swapped around).
            let cap = s.sets.iter().map(Vec::capacity).max().unwrap_or(0);
            for set in &mut s.sets {
                set.clear();
                set.reserve_exact(cap);
            }
            s.lines.clear();
            s.orig.clear();
            for k in 0..n {
                s.orig.push(Some(k));
                s.sets[k].clear();
                s.sets[k].extend_from_slice(s.map.support(k));
                let l = s.map.lines()[k];
                let (a, b) = (
                    l.line.coordinate(&l.segment.start()),
                    l.line.coordinate(&l.segment.end()),
                );
                s.lines.push((l.line, a.min(b), a.max(b)));
            }
            let mut alive = n;
            // Greedy agglomeration: merge the most similar qualifying pair until none.
            loop {
                let mut best: Option<(usize, usize, f64)> = None;
                for i in 0..alive {
                    for j in i + 1..alive {
                        let (li, lj) = (&s.lines[i], &s.lines[j]);
                        let a = o.similarity.similarity(&li.0, &lj.0);
                        if a < o.similarity.min_similarity || best.is_some_and(|b| b.2 >= a) {
                            continue;
                        }
                        // Gap along line i between the two extents (j's endpoints
                        // projected onto i).
                        let pj0 = lj.0.point_at(lj.1);
                        let pj1 = lj.0.point_at(lj.2);
                        let (u, v) = (li.0.coordinate(&pj0), li.0.coordinate(&pj1));
                        let gap = (u.min(v) - li.2).max(li.1 - u.max(v)).max(0.0);
                        if gap <= o.max_gap {
                            best = Some((i, j, a));
                        }
                    }
                }
                let Some((i, j, _)) = best else { break };
                let (left, right) = s.sets.split_at_mut(j);
                left[i].append(&mut right[0]);
                left[i].sort_unstable();
                left[i].dedup();
                match fit_extent(scan, &s.sets[i]) {
                    Some(fe) => s.lines[i] = fe,
                    None => break,
                }
                s.orig[i] = None;
                alive -= 1;
                s.sets.swap(j, alive);
                s.lines.swap(j, alive);
                s.orig.swap(j, alive);
            }
            out.clear();
            for k in 0..alive {
                let set = &s.sets[k];
                if let Some(q) = s.orig[k] {
                    let l = s.map.lines()[q];
                    let _ = out.push_with_segment(
                        scan,
                        l.line,
                        l.covariance,
                        set.iter().copied(),
                        l.segment,
                    );
                    continue;
                }
                let m = moments_of(scan, set);
                let Ok(line) = m.line() else { continue };
                let cov = m.covariance_unit(&line) * (o.sigma * o.sigma);
                // The segment spans the projections of the end supporting points (in
                // scan order; across the seam of a 360° scan, of the points on either
                // side of the widest gap), as for every map line.
                let (ka, kb, _) = crate::wsac::piece_ends(scan, set);
                let seg = Segment::new(line, scan.point(set[ka]), scan.point(set[kb]));
                let _ = out.push_with_segment(scan, line, cov, set.iter().copied(), seg);
            }
            out.finish(scan);
        });
    }
}
