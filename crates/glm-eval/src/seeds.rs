//! Figures over several simulation seeds (SPEC §4): the mean and sample standard
//! deviation of every metric of tables 5.4 and 3.1 over the runs of one world with
//! different seeds, and the short-wall counts of table 5.3.
//!
//! # Short walls
//! A *short wall* is a wall of at most [`SHORT_WALL_MAX_LENGTH`]. SPEC §4's visibility
//! rule asks for hits over ≥ 20 cm, which a 20 cm wall practically never offers, so
//! for short walls a scan *sees* the wall when at least [`SHORT_WALL_MIN_READINGS`]
//! case-C readings hit it (the smallest segment the extractors report). The case is
//! *determined* when the total-least-squares line of those readings alone, cut to their
//! extent, corresponds to the wall under SPEC §4's rule (|Δα| ≤ 5°, |Δr| ≤ 10 cm,
//! overlap ≥ 50 %): the readings themselves fix the wall. A method *finds* the wall in
//! a scan when one of its lines corresponds to it. found / seen and found / determined
//! are reported per wall and method, summed over every seed.
use crate::{Dataset, MethodRun, Results};
use glm_fit::{Moments, Segment};
use serde::{Deserialize, Serialize};

/// Walls at most this long (m) are short walls (the benchmark's 20 cm segments).
pub const SHORT_WALL_MAX_LENGTH: f64 = 0.25;

/// Smallest number of case-C readings on a short wall for a scan to see it.
pub const SHORT_WALL_MIN_READINGS: usize = 5;

/// Mean and sample standard deviation (n − 1; 0 for one value) of one metric over
/// the seeds where it is defined.
///
/// ```
/// let s = glm_eval::Spread::of([1.0, 3.0]).unwrap();
/// assert_eq!((s.mean, s.n), (2.0, 2));
/// assert!((s.sd - 2f64.sqrt()).abs() < 1e-12);
/// assert!(glm_eval::Spread::of([]).is_none());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Mean over the seeds.
    pub mean: f64,
    /// Sample standard deviation over the seeds.
    pub sd: f64,
    /// Number of seeds.
    pub n: usize,
}

impl Spread {
    /// The spread of `values`; `None` when there are none.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Spread> {
        let v: Vec<f64> = values.into_iter().collect();
        let n = v.len();
        if n == 0 {
            return None;
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Some(Spread { mean, sd, n })
    }

    /// `mean ± sd` with `digits` decimals (`scale` multiplies both, e.g. 100 for a
    /// percentage); only the mean for a single seed.
    ///
    /// ```
    /// let s = glm_eval::Spread::of([1.0, 3.0]).unwrap();
    /// assert_eq!(s.show(1, 1.0), "2.0 ± 1.4");
    /// assert_eq!(glm_eval::Spread::of([2.0]).unwrap().show(2, 1.0), "2.00");
    /// ```
    pub fn show(&self, digits: usize, scale: f64) -> String {
        if self.n > 1 {
            format!(
                "{:.digits$} ± {:.digits$}",
                self.mean * scale,
                self.sd * scale
            )
        } else {
            format!("{:.digits$}", self.mean * scale)
        }
    }
}

/// One method's metrics over the seeds (the fields of [`crate::MethodResult`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)] // each field is the MethodResult field of the same name
pub struct MethodSpread {
    pub name: String,
    pub mean_ms: Spread,
    pub median_ms: Spread,
    pub max_ms: Spread,
    pub lines_total: Spread,
    pub lines_associated: Spread,
    pub segments_associated: Spread,
    pub assertiveness: Spread,
    pub recall: Spread,
    pub f1: Spread,
    pub mean_abs_dr_mm: Option<Spread>,
    pub mean_abs_da_deg: Option<Spread>,
    pub sigma_dr_cm: Option<Spread>,
    pub sigma_da_deg: Option<Spread>,
}

/// How often one method found a short wall, summed over the seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShortWallFound {
    /// Registry name of the method.
    pub method: String,
    /// Scans that see the wall and in which the method found it.
    pub found_seen: usize,
    /// Determined scans in which the method found it.
    pub found_determined: usize,
}

/// One short wall's cases over the seeds (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShortWall {
    /// The wall's label.
    pub label: u32,
    /// Its length (m).
    pub length_m: f64,
    /// Scans that see it.
    pub seen: usize,
    /// Scans that see it and whose readings determine it.
    pub determined: usize,
    /// Per method, in run order.
    pub methods: Vec<ShortWallFound>,
}

/// The benchmark over several seeds: the `"over_seeds"` object of results.json.
///
/// ```
/// let r = glm_eval::Results { seed: 1, scans: 0, world: "w".into(), methods: vec![] };
/// let o = glm_eval::OverSeeds::from_results(&[r], vec![]);
/// assert_eq!(o.seeds, [1]);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OverSeeds {
    /// The world (as [`Results::world`]).
    pub world: String,
    /// Scans per seed.
    pub scans: usize,
    /// The simulation seeds, in run order.
    pub seeds: Vec<u64>,
    /// Per method, in run order.
    pub methods: Vec<MethodSpread>,
    /// The short walls, by label.
    #[serde(default)]
    pub short_walls: Vec<ShortWall>,
}

impl OverSeeds {
    /// The spreads of the methods of `runs` (one [`Results`] per seed, same methods in
    /// the same order) and the short-wall counts already summed.
    pub fn from_results(runs: &[Results], short_walls: Vec<ShortWall>) -> OverSeeds {
        let first = runs.first();
        let names: Vec<String> = first
            .map(|r| r.methods.iter().map(|m| m.name.clone()).collect())
            .unwrap_or_default();
        let methods = names
            .iter()
            .map(|name| {
                let ms: Vec<&crate::MethodResult> =
                    runs.iter().filter_map(|r| r.method(name)).collect();
                let s = |f: &dyn Fn(&crate::MethodResult) -> f64| {
                    Spread::of(ms.iter().map(|m| f(m))).unwrap_or(Spread {
                        mean: 0.0,
                        sd: 0.0,
                        n: 0,
                    })
                };
                let o = |f: &dyn Fn(&crate::MethodResult) -> Option<f64>| {
                    Spread::of(ms.iter().filter_map(|m| f(m)))
                };
                MethodSpread {
                    name: name.clone(),
                    mean_ms: s(&|m| m.mean_ms),
                    median_ms: s(&|m| m.median_ms),
                    max_ms: s(&|m| m.max_ms),
                    lines_total: s(&|m| m.lines_total as f64),
                    lines_associated: s(&|m| m.lines_associated as f64),
                    segments_associated: s(&|m| m.segments_associated as f64),
                    assertiveness: s(&|m| m.assertiveness),
                    recall: s(&|m| m.recall),
                    f1: s(&|m| m.f1),
                    mean_abs_dr_mm: o(&|m| m.mean_abs_dr_mm),
                    mean_abs_da_deg: o(&|m| m.mean_abs_da_deg),
                    sigma_dr_cm: o(&|m| m.sigma_dr_cm),
                    sigma_da_deg: o(&|m| m.sigma_da_deg),
                }
            })
            .collect();
        OverSeeds {
            world: first.map(|r| r.world.clone()).unwrap_or_default(),
            scans: first.map_or(0, |r| r.scans),
            seeds: runs.iter().map(|r| r.seed).collect(),
            methods,
            short_walls,
        }
    }

    /// The method named `name`, if it ran.
    pub fn method(&self, name: &str) -> Option<&MethodSpread> {
        self.methods.iter().find(|m| m.name == name)
    }
}

/// The short-wall cases of one seed's `data` and the `runs` of its methods (module
/// docs); add the counts of several seeds with [`add_short_walls`].
pub fn short_walls(data: &Dataset, runs: &[MethodRun]) -> Vec<ShortWall> {
    let scorer = data.scorer();
    let mut out: Vec<ShortWall> = scorer
        .walls()
        .iter()
        .filter(|w| w.segment().length() <= SHORT_WALL_MAX_LENGTH)
        .map(|w| ShortWall {
            label: w.label(),
            length_m: w.segment().length(),
            seen: 0,
            determined: 0,
            methods: runs
                .iter()
                .map(|r| ShortWallFound {
                    method: r.result.name.clone(),
                    found_seen: 0,
                    found_determined: 0,
                })
                .collect(),
        })
        .collect();
    out.sort_by_key(|w| w.label);
    if out.is_empty() {
        return out;
    }
    for (i, c) in data.cases().iter().enumerate() {
        let walls = scorer.walls_in_sensor(c.world_from_sensor());
        for sw in &mut out {
            let Some(wall) = walls.iter().find(|w| w.label() == sw.label) else {
                continue;
            };
            let hits: Vec<usize> = c
                .beams()
                .iter()
                .enumerate()
                .filter(|(_, b)| b.case_c && b.hit == Some(sw.label))
                .map(|(k, _)| k)
                .collect();
            if hits.len() < SHORT_WALL_MIN_READINGS {
                continue;
            }
            sw.seen += 1;
            let mut m = Moments::new();
            for &k in &hits {
                let p = c.scan().point(k);
                m.add(p.x, p.y, 1.0);
            }
            let determined = m.line().ok().is_some_and(|line| {
                let first = c.scan().point(hits[0]);
                let last = c.scan().point(hits[hits.len() - 1]);
                let seg = Segment::new(line, first, last);
                scorer
                    .correspond(std::slice::from_ref(wall), &seg)
                    .is_some()
            });
            if determined {
                sw.determined += 1;
            }
            for (f, r) in sw.methods.iter_mut().zip(runs) {
                let found = r
                    .scans
                    .get(i)
                    .is_some_and(|s| s.matches.iter().any(|m| m.label == sw.label));
                if found {
                    f.found_seen += 1;
                    if determined {
                        f.found_determined += 1;
                    }
                }
            }
        }
    }
    out
}

/// Adds the counts of `more` (another seed, same walls and methods) to `total`.
pub fn add_short_walls(total: &mut Vec<ShortWall>, more: Vec<ShortWall>) {
    if total.is_empty() {
        *total = more;
        return;
    }
    for (t, m) in total.iter_mut().zip(more) {
        t.seen += m.seen;
        t.determined += m.determined;
        for (a, b) in t.methods.iter_mut().zip(m.methods) {
            a.found_seen += b.found_seen;
            a.found_determined += b.found_determined;
        }
    }
}
