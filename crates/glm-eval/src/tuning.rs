//! The tuning protocol of the main job (SPEC §4 "Fair comparison") and its file,
//! `fixtures/tuned.json` ([`TunedFile`]).
//!
//! Every registered method has exactly [`PARAMETERS_PER_METHOD`] main parameters
//! ([`knobs`]), each with a grid of [`GRID_POINTS`] physical values that contains its
//! default, so every method gets the same budget of
//! [`EVALUATIONS_PER_SEED`] evaluations on each tuning seed ([`TUNING_SEEDS`], never a
//! reported seed). An evaluation runs the method over the benchmark trajectory
//! simulated with that seed; the objective is the mean F1 over the tuning seeds
//! rounded to 3 decimals, then the smaller mean |Δr| ([`better`]). A parameter whose
//! optimum lies on its grid's edge has that grid extended once, one step further
//! ([`beyond_edge`]), and the new points of the extended grid are evaluated too: the
//! same rule for every method, so a method whose optimum is at an edge gets up to 9
//! more evaluations per seed.
//!
//! The main parameters, per method:
//! - LT, LT + Clus., IEPF, RLF: the line distance threshold `t` and the neighbour gap
//!   `max_gap` (where a segment or cluster breaks).
//! - SMSM: `t` and the split-and-merge threshold `t_m`.
//! - HT, HT + Clus.: `t` and the accumulator's `min_votes`.
//! - EM, EM + Clus.: `t` and the noise `sigma` of the mixture.
//! - RANSAC, RANSAC + Clus.: `t` and the smallest reported line `post.min_points`.
//! - WSAC (both configurations): the gathering band `band` (t) and the noise `σ` of
//!   the Tukey weights.
//! - WSAC-GE (both configurations and the ablations): `σ` and n_t (`max_failures`,
//!   the iterations without an accepted change that end the search).
use crate::{Dataset, MethodResult, run_method};
use glm_extract::*;
use serde::{Deserialize, Serialize};

/// The tuning seeds (the seeds the WSAC-GE defaults were chosen on; the reported seeds
/// start at the benchmark seed 7).
pub const TUNING_SEEDS: [u64; 3] = [99, 2024, 12345];

/// Main parameters tuned per method.
pub const PARAMETERS_PER_METHOD: usize = 2;

/// Values in each parameter's grid.
pub const GRID_POINTS: usize = 4;

/// Evaluations per method and tuning seed (the full grid).
pub const EVALUATIONS_PER_SEED: usize = 16;

/// `fixtures/tuned.json`: what `glm-eval tune` chose for every method.
///
/// ```
/// let t: glm_eval::TunedFile = serde_json::from_str(glm_eval::TUNED_JSON).unwrap();
/// assert!(t.methods.iter().any(|m| m.method == "wsac-ge"));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TunedFile {
    /// The protocol in one sentence.
    pub protocol: String,
    /// The tuning seeds (never reported).
    pub tuning_seeds: Vec<u64>,
    /// Scans per tuning seed.
    pub scans: usize,
    /// Evaluations per method and seed.
    pub evaluations_per_seed: usize,
    /// One entry per tuned method, in registry order.
    pub methods: Vec<TunedMethod>,
}

/// One method's tuning result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TunedMethod {
    /// Registry name.
    pub method: String,
    /// The parameters, in [`knobs`] order.
    pub parameters: Vec<TunedParameter>,
    /// Mean F1 over the tuning seeds at the defaults.
    pub f1_default: f64,
    /// Mean F1 over the tuning seeds at the chosen values.
    pub f1_chosen: f64,
    /// Mean |Δr| (mm) over the tuning seeds at the chosen values.
    pub mean_abs_dr_mm_chosen: Option<f64>,
}

/// One tuned parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TunedParameter {
    /// Options field with its unit, e.g. `LtOptions.t [m]`.
    pub name: String,
    /// The registry default.
    pub default: f64,
    /// The grid swept.
    pub grid: Vec<f64>,
    /// The value chosen.
    pub chosen: f64,
}

/// The tuned values committed in the repository (`fixtures/tuned.json`), the main
/// job's default.
pub const TUNED_JSON: &str = include_str!("../../../fixtures/tuned.json");

impl TunedFile {
    /// Parses `tuned.json` text.
    pub fn from_json(text: &str) -> Result<TunedFile, crate::EvalError> {
        serde_json::from_str(text).map_err(|e| crate::EvalError::Json(e.to_string()))
    }

    /// Pretty JSON text (ends with a newline).
    pub fn to_json(&self) -> Result<String, crate::EvalError> {
        let mut s = serde_json::to_string_pretty(self)
            .map_err(|e| crate::EvalError::Json(e.to_string()))?;
        s.push('\n');
        Ok(s)
    }

    /// The entry of `method`, if tuned.
    pub fn method(&self, method: &str) -> Option<&TunedMethod> {
        self.methods.iter().find(|m| m.method == method)
    }

    /// The Markdown of the tuned values as the report prints them (docs/results.md,
    /// section "Tuned parameters"): one row per method.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Protocol: {} Tuning seeds {} ({} scans each); {} evaluations per method and \
             seed. Values from fixtures/tuned.json.\n\n",
            self.protocol,
            self.tuning_seeds
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            self.scans,
            self.evaluations_per_seed
        );
        s += "| method | parameter | grid | default | chosen | F1 at default | F1 at chosen | mean abs Δr at chosen [mm] |\n";
        s += "|---|---|---|---|---|---|---|---|\n";
        for m in &self.methods {
            for (k, p) in m.parameters.iter().enumerate() {
                let (f0, f1, dr) = if k == 0 {
                    (
                        format!("{:.3}", m.f1_default),
                        format!("{:.3}", m.f1_chosen),
                        m.mean_abs_dr_mm_chosen
                            .map_or("—".into(), |v| format!("{v:.2}")),
                    )
                } else {
                    (String::new(), String::new(), String::new())
                };
                s += &format!(
                    "| `{}` | {} | {:?} | {} | {} | {f0} | {f1} | {dr} |\n",
                    m.method, p.name, p.grid, p.default, p.chosen
                );
            }
        }
        s
    }
}

/// Why a method could not be built from tuned values.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// No knobs for this method.
    #[error("no tuning knobs for method {0:?}")]
    NoKnobs(String),
    /// The tuned entry does not list the knobs' parameters.
    #[error("{method}: tuned parameters {found:?} are not the knobs {expected:?}")]
    Parameters {
        /// The method.
        method: String,
        /// The parameters in the file.
        found: Vec<String>,
        /// The knobs' parameters.
        expected: Vec<String>,
    },
    /// The options are invalid.
    #[error("{method}: {source}")]
    Options {
        /// The method.
        method: String,
        /// Why.
        source: OptionsError,
    },
}

type Build = Box<dyn Fn(&[f64]) -> Result<Box<dyn Extractor>, OptionsError> + Send + Sync>;

/// One method's main parameters: (name with unit, default, grid) each, and a builder
/// from their values (in that order).
pub struct Knobs {
    /// Registry name.
    pub method: &'static str,
    /// (name with unit, default, grid), [`PARAMETERS_PER_METHOD`] of them.
    pub parameters: Vec<(&'static str, f64, Vec<f64>)>,
    build: Build,
}

impl Knobs {
    /// The extractor with parameter values `values` (knob order), named as the
    /// registry names it.
    pub fn build(&self, values: &[f64]) -> Result<Box<dyn Extractor>, TuneError> {
        (self.build)(values).map_err(|source| TuneError::Options {
            method: self.method.to_string(),
            source,
        })
    }

    /// Every grid point, in row-major order (the first parameter slowest).
    pub fn grid(&self) -> Vec<Vec<f64>> {
        let grids: Vec<Vec<f64>> = self.parameters.iter().map(|p| p.2.clone()).collect();
        product(&grids)
    }

    /// The defaults, in knob order.
    pub fn defaults(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.1).collect()
    }
}

fn boxed<E: Extractor + 'static>(e: E) -> Box<dyn Extractor> {
    Box::new(e)
}

const T: [f64; 4] = [0.03, 0.04, 0.05, 0.08];
const GAP: [f64; 4] = [0.15, 0.25, 0.35, 0.5];
const SIGMA: [f64; 4] = [0.01, 0.015, 0.02, 0.025];

fn knob(
    method: &'static str,
    parameters: [(&'static str, f64, &[f64]); 2],
    build: impl Fn(&[f64]) -> Result<Box<dyn Extractor>, OptionsError> + Send + Sync + 'static,
) -> Knobs {
    Knobs {
        method,
        parameters: parameters
            .iter()
            .map(|(n, d, g)| (*n, *d, g.to_vec()))
            .collect(),
        build: Box::new(build),
    }
}

fn lt(v: &[f64]) -> Result<LineTracking, OptionsError> {
    LineTracking::new(LtOptions {
        t: v[0],
        max_gap: v[1],
        ..Default::default()
    })
}

fn iepf(v: &[f64]) -> IepfOptions {
    IepfOptions {
        t: v[0],
        max_gap: v[1],
        ..Default::default()
    }
}

fn ht(v: &[f64]) -> Result<HoughExtractor, OptionsError> {
    HoughExtractor::new(HoughOptions {
        t: v[0],
        min_votes: v[1].round() as u32,
        ..Default::default()
    })
}

fn em(v: &[f64]) -> Result<EmExtractor, OptionsError> {
    EmExtractor::new(EmOptions {
        t: v[0],
        sigma: v[1],
        ..Default::default()
    })
}

fn ransac(v: &[f64]) -> Result<SequentialRansac, OptionsError> {
    let d = RansacOptions::default();
    SequentialRansac::new(RansacOptions {
        t: v[0],
        post: PostOptions {
            min_points: v[1].round() as usize,
            ..d.post
        },
        ..d
    })
}

fn wsac(name: &'static str, base: fn() -> WsacOptions) -> Knobs {
    let d = base();
    knob(
        name,
        [
            ("WsacOptions.band [m]", d.band, &[0.04, 0.05, 0.06, 0.08]),
            ("WsacCommon.sigma [m]", d.common.sigma, &SIGMA),
        ],
        move |v| {
            let d = base();
            Ok(boxed(Wsac::named(
                name,
                WsacOptions {
                    band: v[0],
                    common: WsacCommon {
                        sigma: v[1],
                        ..d.common
                    },
                    ..d
                },
            )?))
        },
    )
}

fn wsac_ge(name: &'static str, base: fn() -> WsacGeOptions) -> Knobs {
    let d = base();
    knob(
        name,
        [
            ("WsacCommon.sigma [m]", d.common.sigma, &SIGMA),
            (
                "WsacGeOptions.max_failures (n_t)",
                d.max_failures as f64,
                &[25.0, 50.0, 75.0, 100.0],
            ),
        ],
        move |v| {
            let d = base();
            Ok(boxed(WsacGe::named(
                name,
                WsacGeOptions {
                    max_failures: v[1].round() as usize,
                    common: WsacCommon {
                        sigma: v[0],
                        ..d.common
                    },
                    ..d
                },
            )?))
        },
    )
}

/// The knobs of every registered method, in registry order (module docs).
///
/// ```
/// let k = glm_eval::knobs();
/// assert_eq!(k.len(), glm_extract::names().len());
/// for m in &k {
///     assert_eq!(m.grid().len(), glm_eval::EVALUATIONS_PER_SEED, "{}", m.method);
///     // The defaults lie on the grid and build the registry's extractor.
///     assert!(m.grid().contains(&m.defaults()), "{}", m.method);
///     assert_eq!(m.build(&m.defaults()).unwrap().name(), m.method);
/// }
/// ```
pub fn knobs() -> Vec<Knobs> {
    let lt_d = LtOptions::default();
    let ie_d = IepfOptions::default();
    let sm_d = SmsmOptions::default();
    let ht_d = HoughOptions::default();
    let em_d = EmOptions::default();
    let ra_d = RansacOptions::default();
    let t_gap = |t: f64, g: f64, prefix: &'static [&'static str; 2]| {
        [(prefix[0], t, &T[..]), (prefix[1], g, &GAP[..])]
    };
    let lt_names = &["LtOptions.t [m]", "LtOptions.max_gap [m]"];
    let ie_names = &["IepfOptions.t [m]", "IepfOptions.max_gap [m]"];
    let ht_p = [
        ("HoughOptions.t [m]", ht_d.t, &T[..]),
        (
            "HoughOptions.min_votes [beams]",
            ht_d.min_votes as f64,
            &[5.0, 8.0, 12.0, 16.0][..],
        ),
    ];
    let em_p = [
        ("EmOptions.t [m]", em_d.t, &T[..]),
        (
            "EmOptions.sigma [m]",
            em_d.sigma,
            &[0.01, 0.015, 0.02, 0.03][..],
        ),
    ];
    let ra_p = [
        ("RansacOptions.t [m]", ra_d.t, &T[..]),
        (
            "RansacOptions.post.min_points [points]",
            ra_d.post.min_points as f64,
            &[3.0, 5.0, 8.0, 12.0][..],
        ),
    ];
    let clus = ClusOptions::default;
    vec![
        knob("lt", t_gap(lt_d.t, lt_d.max_gap, lt_names), |v| {
            Ok(boxed(lt(v)?))
        }),
        knob("lt+clus", t_gap(lt_d.t, lt_d.max_gap, lt_names), move |v| {
            Ok(boxed(Clus::new(lt(v)?, clus())?))
        }),
        knob("iepf", t_gap(ie_d.t, ie_d.max_gap, ie_names), |v| {
            Ok(boxed(Iepf::new(iepf(v))?))
        }),
        knob("rlf", t_gap(ie_d.t, ie_d.max_gap, ie_names), |v| {
            Ok(boxed(Rlf::new(iepf(v))?))
        }),
        knob(
            "smsm",
            [
                ("SmsmOptions.t [m]", sm_d.t, &T[..]),
                ("SmsmOptions.t_m [m]", sm_d.t_m, &[0.1, 0.2, 0.3, 0.4][..]),
            ],
            |v| {
                Ok(boxed(Smsm::new(SmsmOptions {
                    t: v[0],
                    t_m: v[1],
                    ..Default::default()
                })?))
            },
        ),
        knob("ht", ht_p, |v| Ok(boxed(ht(v)?))),
        knob("ht+clus", ht_p, move |v| {
            Ok(boxed(Clus::new(ht(v)?, clus())?))
        }),
        knob("em", em_p, |v| Ok(boxed(em(v)?))),
        knob("em+clus", em_p, move |v| {
            Ok(boxed(Clus::new(em(v)?, clus())?))
        }),
        knob("ransac", ra_p, |v| Ok(boxed(ransac(v)?))),
        knob("ransac+clus", ra_p, move |v| {
            Ok(boxed(Clus::new(ransac(v)?, clus())?))
        }),
        wsac("wsac", WsacOptions::default),
        wsac("wsac/thesis", WsacOptions::thesis),
        wsac_ge("wsac-ge", WsacGeOptions::default),
        wsac_ge("wsac-ge/thesis", WsacGeOptions::thesis),
        wsac_ge("wsac-ge/window", || WsacGeOptions {
            hypotheses: Hypotheses::window(),
            ..Default::default()
        }),
        wsac_ge("wsac-ge/no-penalty", || WsacGeOptions {
            penalty: false,
            ..Default::default()
        }),
        wsac_ge("wsac-ge/no-similar", || WsacGeOptions {
            reject_similar: false,
            ..Default::default()
        }),
    ]
}

/// The extractor `tuned` describes (its method with the chosen values).
pub fn tuned_extractor(tuned: &TunedMethod) -> Result<Box<dyn Extractor>, TuneError> {
    let all = knobs();
    let k = all
        .iter()
        .find(|k| k.method == tuned.method)
        .ok_or_else(|| TuneError::NoKnobs(tuned.method.clone()))?;
    let expected: Vec<String> = k.parameters.iter().map(|p| p.0.to_string()).collect();
    let found: Vec<String> = tuned.parameters.iter().map(|p| p.name.clone()).collect();
    if expected != found {
        return Err(TuneError::Parameters {
            method: tuned.method.clone(),
            found,
            expected,
        });
    }
    let values: Vec<f64> = tuned.parameters.iter().map(|p| p.chosen).collect();
    k.build(&values)
}

/// The objective of one grid point over the tuning seeds: mean F1 and mean |Δr| (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Objective {
    /// Mean F1 over the seeds.
    pub f1: f64,
    /// Mean |Δr| (mm) over the seeds where it is defined.
    pub mean_abs_dr_mm: Option<f64>,
}

impl Objective {
    /// The objective of `runs` (one per tuning seed).
    pub fn of(runs: &[MethodResult]) -> Objective {
        let n = runs.len().max(1) as f64;
        let dr: Vec<f64> = runs.iter().filter_map(|r| r.mean_abs_dr_mm).collect();
        Objective {
            f1: runs.iter().map(|r| r.f1).sum::<f64>() / n,
            mean_abs_dr_mm: (!dr.is_empty()).then(|| dr.iter().sum::<f64>() / dr.len() as f64),
        }
    }
}

/// The criterion: F1 rounded to 3 decimals (higher first), then mean |Δr| (lower).
///
/// ```
/// use glm_eval::{Objective, better};
/// let a = Objective { f1: 0.9001, mean_abs_dr_mm: Some(4.0) };
/// let b = Objective { f1: 0.9004, mean_abs_dr_mm: Some(5.0) };
/// assert!(better(&a, &b)); // same F1 to 3 decimals, smaller |Δr|
/// assert!(!better(&Objective { f1: 0.8, ..a }, &b));
/// ```
pub fn better(a: &Objective, b: &Objective) -> bool {
    let fa = (a.f1 * 1000.0).round();
    let fb = (b.f1 * 1000.0).round();
    if fa != fb {
        return fa > fb;
    }
    a.mean_abs_dr_mm.unwrap_or(f64::INFINITY) < b.mean_abs_dr_mm.unwrap_or(f64::INFINITY)
}

/// Sweeps `knobs`'s grid over `tuning` (one dataset per tuning seed, with its seed)
/// on the current rayon pool; `tick` is called after each evaluation of one grid point
/// on one seed. Returns the method's [`TunedMethod`].
pub fn tune_method(
    knobs: &Knobs,
    tuning: &[(u64, Dataset)],
    tick: &(dyn Fn() + Sync),
) -> Result<TunedMethod, TuneError> {
    let eval = |values: &[f64]| -> Result<Objective, TuneError> {
        let e = knobs.build(values)?;
        let runs: Vec<MethodResult> = tuning
            .iter()
            .map(|(seed, data)| {
                let r = run_method(e.as_ref(), data, *seed, &|| {}).result;
                tick();
                r
            })
            .collect();
        Ok(Objective::of(&runs))
    };
    let defaults = knobs.defaults();
    let mut at_default = None;
    let mut best: Option<(Vec<f64>, Objective)> = None;
    let mut consider =
        |values: Vec<f64>, o: Objective, best: &mut Option<(Vec<f64>, Objective)>| {
            if values == defaults {
                at_default = Some(o);
            }
            if best.as_ref().is_none_or(|(_, b)| better(&o, b)) {
                *best = Some((values, o));
            }
        };
    for values in knobs.grid() {
        let o = eval(&values)?;
        consider(values, o, &mut best);
    }
    // A grid whose optimum lies on its edge is extended once in that direction: every
    // new point of the extended grid is evaluated (values the options reject are
    // skipped).
    let mut grids: Vec<Vec<f64>> = knobs.parameters.iter().map(|p| p.2.clone()).collect();
    if let Some((chosen, _)) = &best {
        let chosen = chosen.clone();
        let mut extended = false;
        for (g, &c) in grids.iter_mut().zip(&chosen) {
            if let Some(v) = beyond_edge(g, c) {
                if c == g[0] {
                    g.insert(0, v);
                } else {
                    g.push(v);
                }
                extended = true;
            }
        }
        if extended {
            let base = knobs.grid();
            for values in product(&grids) {
                if base.contains(&values) {
                    continue;
                }
                match eval(&values) {
                    Ok(o) => consider(values, o, &mut best),
                    Err(TuneError::Options { .. }) => continue,
                    Err(e) => return Err(e),
                }
            }
        }
    }
    let (chosen, o) = best.ok_or_else(|| TuneError::NoKnobs(knobs.method.to_string()))?;
    let at_default = match at_default {
        Some(o) => o,
        None => eval(&defaults)?,
    };
    Ok(TunedMethod {
        method: knobs.method.to_string(),
        parameters: knobs
            .parameters
            .iter()
            .zip(&chosen)
            .zip(grids)
            .map(|(((name, default, _), &c), grid)| TunedParameter {
                name: name.to_string(),
                default: *default,
                grid,
                chosen: c,
            })
            .collect(),
        f1_default: at_default.f1,
        f1_chosen: o.f1,
        mean_abs_dr_mm_chosen: o.mean_abs_dr_mm,
    })
}

/// The value one step beyond `grid`'s edge when `chosen` is its first or last value
/// (the step between the edge and its neighbour, rounded to 1e-6), if positive;
/// `None` when `chosen` is interior.
///
/// ```
/// use glm_eval::beyond_edge;
/// assert_eq!(beyond_edge(&[25.0, 50.0, 75.0, 100.0], 100.0), Some(125.0));
/// assert_eq!(beyond_edge(&[0.01, 0.015, 0.02, 0.025], 0.01), Some(0.005));
/// assert_eq!(beyond_edge(&[0.01, 0.015, 0.02, 0.025], 0.02), None);
/// assert_eq!(beyond_edge(&[0.1, 0.2, 0.3, 0.4], 0.1), None); // not positive
/// ```
pub fn beyond_edge(grid: &[f64], chosen: f64) -> Option<f64> {
    let n = grid.len();
    if n < 2 {
        return None;
    }
    let v = if chosen == grid[n - 1] {
        2.0 * grid[n - 1] - grid[n - 2]
    } else if chosen == grid[0] {
        2.0 * grid[0] - grid[1]
    } else {
        return None;
    };
    let v = (v * 1e6).round() / 1e6;
    (v > 0.0).then_some(v)
}

/// Every point of the product of `grids`, row-major (the first slowest).
fn product(grids: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for g in grids {
        out = out
            .into_iter()
            .flat_map(|p| {
                g.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(*v);
                    q
                })
            })
            .collect();
    }
    out
}
