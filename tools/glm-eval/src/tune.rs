//! `glm-eval tune`: the fair-comparison procedure of SPEC §4 — a small grid sweep of
//! each method's distance threshold on a *tuning* seed distinct from the benchmark
//! seed, optimising F1 (rounded to 3 decimals), then mean |Δr|.
use anyhow::{Context, Result, bail};
use clap::Args;
use glm_eval::report::write_atomic;
use glm_eval::report::{Table, display_name};
use glm_eval::{Dataset, MethodResult, dataset_from_simulation, run_method};
use glm_extract::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// Arguments of `glm-eval tune`.
#[derive(Args, Debug, Clone)]
pub struct TuneArgs {
    /// Output directory for tune.md and tune.json.
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval/tune")]
    pub out: PathBuf,
    /// Tuning seed; must differ from the benchmark seed.
    #[arg(long, value_name = "N", default_value_t = 1001)]
    pub seed: u64,
    /// Use only the first N scans.
    #[arg(long, value_name = "N")]
    pub scans: Option<usize>,
    /// Comma-separated methods to tune (default: every tunable method).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub methods: Option<Vec<crate::names::TunableMethod>>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

/// A tunable method: its parameter's name, default, grid, and a builder.
struct Knob {
    method: &'static str,
    parameter: &'static str,
    default: f64,
    grid: &'static [f64],
    build: fn(f64) -> Result<Box<dyn Extractor>>,
}

const T_GRID: &[f64] = &[0.03, 0.04, 0.05, 0.06, 0.08];

fn boxed<E: Extractor + 'static>(e: E) -> Result<Box<dyn Extractor>> {
    Ok(Box::new(e))
}

fn knobs() -> Vec<Knob> {
    vec![
        Knob {
            method: "lt",
            parameter: "LtOptions.t [m]",
            default: LtOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(LineTracking::new(LtOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "lt+clus",
            parameter: "LtOptions.t [m]",
            default: LtOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Clus::new(
                    LineTracking::new(LtOptions {
                        t,
                        ..Default::default()
                    })?,
                    Default::default(),
                )?)
            },
        },
        Knob {
            method: "iepf",
            parameter: "IepfOptions.t [m]",
            default: IepfOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Iepf::new(IepfOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "rlf",
            parameter: "IepfOptions.t [m]",
            default: IepfOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Rlf::new(IepfOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "smsm",
            parameter: "SmsmOptions.t [m]",
            default: SmsmOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Smsm::new(SmsmOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "ht",
            parameter: "HoughOptions.t [m]",
            default: HoughOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(HoughExtractor::new(HoughOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "ht+clus",
            parameter: "HoughOptions.t [m]",
            default: HoughOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Clus::new(
                    HoughExtractor::new(HoughOptions {
                        t,
                        ..Default::default()
                    })?,
                    Default::default(),
                )?)
            },
        },
        Knob {
            method: "em",
            parameter: "EmOptions.t [m]",
            default: EmOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(EmExtractor::new(EmOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "em+clus",
            parameter: "EmOptions.t [m]",
            default: EmOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Clus::new(
                    EmExtractor::new(EmOptions {
                        t,
                        ..Default::default()
                    })?,
                    Default::default(),
                )?)
            },
        },
        Knob {
            method: "ransac",
            parameter: "RansacOptions.t [m]",
            default: RansacOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(SequentialRansac::new(RansacOptions {
                    t,
                    ..Default::default()
                })?)
            },
        },
        Knob {
            method: "ransac+clus",
            parameter: "RansacOptions.t [m]",
            default: RansacOptions::default().t,
            grid: T_GRID,
            build: |t| {
                boxed(Clus::new(
                    SequentialRansac::new(RansacOptions {
                        t,
                        ..Default::default()
                    })?,
                    Default::default(),
                )?)
            },
        },
        Knob {
            method: "wsac",
            parameter: "WsacOptions.band [m]",
            default: WsacOptions::default().band,
            grid: &[0.04, 0.05, 0.06, 0.08, 0.10],
            build: |t| {
                Ok(Box::new(
                    Wsac::new(WsacOptions {
                        band: t,
                        ..Default::default()
                    })
                    .map_err(|e| anyhow::anyhow!("{e}"))?,
                ))
            },
        },
        Knob {
            method: "wsac-ge",
            parameter: "WsacGeOptions.sigma [m]",
            default: WsacGeOptions::default().common.sigma,
            grid: &[0.01, 0.015, 0.02, 0.025, 0.03],
            build: |t| {
                Ok(Box::new(
                    WsacGe::new(WsacGeOptions {
                        common: glm_extract::WsacCommon {
                            sigma: t,
                            ..WsacGeOptions::default().common
                        },
                        ..Default::default()
                    })
                    .map_err(|e| anyhow::anyhow!("{e}"))?,
                ))
            },
        },
    ]
}

/// The methods with a knob, in knob order.
pub fn tunable_methods() -> Vec<&'static str> {
    knobs().iter().map(|k| k.method).collect()
}

/// A tuned method: (method, parameter, chosen value, extractor).
pub type Tuned = (String, String, f64, Box<dyn Extractor>);

/// One method of `tune.json` (docs/formats.md). Fields are in alphabetical order, the
/// order the file has always had.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuneEntry {
    /// The value chosen.
    pub chosen: f64,
    /// The registry default of the parameter.
    pub default: f64,
    /// Registry name of the method.
    pub method: String,
    /// The parameter swept, with its unit.
    pub parameter: String,
    /// The scores at every grid value, in grid order.
    pub sweep: Vec<SweepPoint>,
}

/// The scores of one grid value of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepPoint {
    /// Assertiveness (precision).
    pub assertiveness: f64,
    /// F1 of assertiveness and recall.
    pub f1: f64,
    /// Mean |Δr| (mm); `null` without a correspondence.
    pub mean_abs_dr_mm: Option<f64>,
    /// Recall.
    pub recall: f64,
    /// The parameter value.
    pub value: f64,
}

/// The extractors a `tune.json` chose: (method, parameter, value, extractor) for every
/// entry whose method has a knob.
pub fn tuned_extractors(tune_json: &str) -> Result<Vec<Tuned>> {
    let entries: Vec<TuneEntry> = serde_json::from_str(tune_json).context("tune.json")?;
    let all = knobs();
    let mut out = Vec::new();
    for e in entries {
        let k = all
            .iter()
            .find(|k| k.method == e.method)
            .with_context(|| format!("tune.json: no knob for {:?}", e.method))?;
        out.push((
            e.method,
            k.parameter.to_string(),
            e.chosen,
            (k.build)(e.chosen)?,
        ));
    }
    Ok(out)
}

/// The criterion: F1 rounded to 3 decimals (higher first), then mean |Δr| (lower).
fn better(a: &MethodResult, b: &MethodResult) -> bool {
    let fa = (a.f1 * 1000.0).round();
    let fb = (b.f1 * 1000.0).round();
    if fa != fb {
        return fa > fb;
    }
    a.mean_abs_dr_mm.unwrap_or(f64::INFINITY) < b.mean_abs_dr_mm.unwrap_or(f64::INFINITY)
}

/// Runs the sweep; writes tune.md and tune.json to `args.out` and returns the Markdown.
pub fn run(args: &TuneArgs) -> Result<String> {
    if args.seed == glm_sim::BENCHMARK_SEED {
        bail!(
            "the tuning seed must differ from the benchmark seed {}",
            glm_sim::BENCHMARK_SEED
        );
    }
    let b = glm_sim::benchmark();
    let sim =
        glm_sim::simulate(&b.world, &b.trajectory, &b.laser, args.seed).context("simulation")?;
    let mut data: Dataset = dataset_from_simulation(
        "benchmark",
        &b.world,
        &sim,
        Default::default(),
        Default::default(),
    )?;
    if let Some(n) = args.scans {
        data.truncate(n);
    }
    let (_, pool) = crate::thread_pool(args.threads)?;
    let all = knobs();
    let selected: Vec<&Knob> = match &args.methods {
        Some(m) => m
            .iter()
            .map(|n| {
                all.iter()
                    .find(|k| k.method == n.0)
                    .with_context(|| format!("no tuning knob for method {:?}", n.0))
            })
            .collect::<Result<_>>()?,
        None => all.iter().collect(),
    };
    let bar = indicatif::ProgressBar::new(selected.iter().map(|k| k.grid.len() as u64).sum());
    let mut rows = Vec::new();
    let mut json = Vec::new();
    for k in selected {
        let mut best: Option<(f64, MethodResult)> = None;
        let mut at_default: Option<MethodResult> = None;
        let mut sweep = Vec::new();
        for &v in k.grid {
            bar.set_message(format!("{} {}", k.method, v));
            let e = (k.build)(v)?;
            let r = pool
                .install(|| run_method(e.as_ref(), &data, args.seed, &|| {}))
                .result;
            bar.inc(1);
            sweep.push(SweepPoint {
                assertiveness: r.assertiveness,
                f1: r.f1,
                mean_abs_dr_mm: r.mean_abs_dr_mm,
                recall: r.recall,
                value: v,
            });
            if (v - k.default).abs() < 1e-12 {
                at_default = Some(r.clone());
            }
            if best.as_ref().is_none_or(|(_, b)| better(&r, b)) {
                best = Some((v, r));
            }
        }
        let Some((v, r)) = best else { continue };
        let f =
            |m: &Option<MethodResult>| m.as_ref().map_or("—".into(), |m| format!("{:.3}", m.f1));
        rows.push(vec![
            display_name(k.method),
            k.parameter.to_string(),
            format!("{:?}", k.grid),
            format!("{}", k.default),
            format!("{v}"),
            f(&at_default),
            format!("{:.3}", r.f1),
            r.mean_abs_dr_mm.map_or("—".into(), |x| format!("{x:.2}")),
        ]);
        json.push(TuneEntry {
            chosen: v,
            default: k.default,
            method: k.method.to_string(),
            parameter: k.parameter.to_string(),
            sweep,
        });
    }
    bar.finish_and_clear();
    let table = Table {
        caption: format!(
            "Tuning sweep on seed {} ({} scans of the benchmark trajectory; not the benchmark seed {})",
            args.seed,
            data.cases().len(),
            glm_sim::BENCHMARK_SEED
        ),
        headers: [
            "method",
            "parameter",
            "grid",
            "default",
            "chosen",
            "F1 at default",
            "F1 at chosen",
            "mean abs Δr at chosen [mm]",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    };
    let md = format!(
        "Procedure (SPEC §4 \"Fair comparison\"): every method's distance threshold is swept \
         over the same small grid (multiples of the sensor σ_r = 2 cm) on a tuning seed, \
         scoring with the benchmark's rule; the value with the best F1 (3 decimals), then \
         the smallest mean abs Δr, is chosen. Generated by `{} -- tune --seed {}`.\n\n{}",
        crate::MAIN_COMMAND,
        args.seed,
        table.to_markdown()
    );
    std::fs::create_dir_all(&args.out)?;
    write_atomic(&args.out.join("tune.md"), &md)?;
    write_atomic(
        &args.out.join("tune.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    Ok(md)
}
