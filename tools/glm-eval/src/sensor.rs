//! `glm-eval sensor`: the protocol that picks the default sensor model of WSAC and
//! WSAC-GE ([`glm_extract::SensorModel`], and whether reported pieces keep the fit
//! they share, `WsacCommon::own_piece_fits`) over the simulator and the public logs
//! together, on tuning data only (docs/algorithms.md, "Sensor model"):
//!
//! - simulator: the benchmark world and trajectory simulated with a tuning seed
//!   (default 1001; never the benchmark seed), scored as the main job;
//! - logs: every CARMEN log and bag in the data folder; explained readings over the
//!   even scans, repeatability over the pairs (i, i+1) with i even. The odd scans and
//!   pairs are held out and only reported.
//!
//! A candidate is admissible when, on the tuning data, WSAC-GE's simulator precision
//! is ≥ 99 % and its mean |Δr| ≤ 4.5 mm, and it explains ≥ 0.65 of the valid readings
//! of every log — each bound relaxed to the fixed model's figure where that misses
//! it, so that today's defaults are always a candidate. Among the admissible ones
//! the best is chosen by: mean WSAC-GE tuning repeatability over the posed logs,
//! rounded to 2 decimals (higher), then mean tuning explained over every log
//! (higher), then simulator |Δr| (lower), then grid order (the fixed model first).
//! The sensor model is the sensor's, so WSAC gets the same.
use crate::real::{default_logs, log_name, read_log};
use anyhow::{Context, Result, bail};
use clap::Args;
use glm_eval::real::{RepeatOptions, map_stats, repeatability, world_segments};
use glm_eval::report::{Table, write_atomic};
use glm_eval::{Dataset, dataset_from_simulation, run_method};
use glm_extract::{
    Extractor, LineMap, Scan, SensorModel, Wsac, WsacGe, WsacGeOptions, WsacOptions,
};
use glm_fit::{Pose2, scan_rng};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `glm-eval sensor`.
#[derive(Args, Debug)]
pub struct SensorArgs {
    /// Output directory (sensor.md, sensor.json).
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval/sensor")]
    out: PathBuf,
    /// Folder of the shared data.
    #[arg(long, value_name = "DIR", default_value = "../shared/data")]
    data: PathBuf,
    /// Simulator tuning seed; must differ from the benchmark seed.
    #[arg(long, value_name = "N", default_value_t = 1001)]
    sim_seed: u64,
    /// Extractor seed on the logs (per scan: scan_rng(seed, method, index)).
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// Only the first N scans of each log (the protocol's 1000 keeps the long
    /// freiburg log from weighing on time; its figures still count once) and of
    /// the simulation (the protocol: all of it).
    #[arg(long, value_name = "N", default_value_t = 1000)]
    scans: usize,
    /// Only the first N scans of the simulation (quick checks).
    #[arg(long, value_name = "N")]
    sim_scans: Option<usize>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

/// One point of the grid.
#[derive(Debug, Clone, Copy, Serialize)]
struct Candidate {
    sensor: SensorModel,
    own_piece_fits: bool,
}

impl Candidate {
    fn label(&self) -> String {
        let fits = if self.own_piece_fits { "own" } else { "shared" };
        match self.sensor {
            SensorModel::Fixed => format!("fixed σ 0.02, {fits} fits"),
            SensorModel::RangeScaled {
                sigma0,
                per_metre,
                gap_beams,
            } => format!("σ₀ {sigma0} + {per_metre}·ρ̃, gap {gap_beams} beams, {fits} fits"),
        }
    }

    fn wsac_ge(&self) -> Result<WsacGe> {
        let mut o = WsacGeOptions::default();
        o.common.sensor = self.sensor;
        o.common.own_piece_fits = self.own_piece_fits;
        Ok(WsacGe::new(o)?)
    }

    fn wsac(&self) -> Result<Wsac> {
        let mut o = WsacOptions::default();
        o.common.sensor = self.sensor;
        o.common.own_piece_fits = self.own_piece_fits;
        Ok(Wsac::new(o)?)
    }
}

/// The grid: the fixed model, then σ₀ × k × gap beams; each with shared and own
/// piece fits.
fn grid() -> Vec<Candidate> {
    let mut models = vec![SensorModel::Fixed];
    for sigma0 in [0.01, 0.02] {
        for per_metre in [0.0, 0.002, 0.004] {
            for gap_beams in [0.0, 5.0] {
                models.push(SensorModel::RangeScaled {
                    sigma0,
                    per_metre,
                    gap_beams,
                });
            }
        }
    }
    [false, true]
        .iter()
        .flat_map(|&own| {
            models.iter().map(move |&sensor| Candidate {
                sensor,
                own_piece_fits: own,
            })
        })
        .collect()
}

/// One method on one log, split into tuning (even) and held-out (odd) figures.
#[derive(Debug, Clone, Default, Serialize)]
struct Split {
    /// Repeatability over pairs (i, i+1), i even / i odd.
    repeat_tuning: Option<f64>,
    repeat_held_out: Option<f64>,
    /// Explained over even / odd scans.
    explained_tuning: f64,
    explained_held_out: f64,
}

fn split_figures(ex: &dyn Extractor, scans: &[Scan], poses: Option<&[Pose2]>, seed: u64) -> Split {
    let o = RepeatOptions::default();
    let mut map = LineMap::new();
    let mut prev: Option<Vec<glm_fit::Segment>> = None;
    // [tuning, held out]: (repeated, counted), (supporting, valid).
    let mut rep = [(0usize, 0usize); 2];
    let mut expl = [(0usize, 0usize); 2];
    for (k, scan) in scans.iter().enumerate() {
        ex.extract_into(scan, &mut scan_rng(seed, ex.name(), k), &mut map);
        let st = map_stats(scan, &map);
        let e = &mut expl[k % 2];
        e.0 += st.supporting;
        e.1 += st.valid;
        if let Some(p) = poses {
            let now = world_segments(&map, &p[k]);
            if let Some(before) = &prev {
                // The pair (k − 1, k): tuning when k − 1 is even.
                let (r, c) = repeatability(before, &now, &o);
                let s = &mut rep[(k + 1) % 2];
                s.0 += r;
                s.1 += c;
            }
            prev = Some(now);
        }
    }
    let ratio = |(a, b): (usize, usize)| (b > 0).then(|| a as f64 / b as f64);
    Split {
        repeat_tuning: ratio(rep[0]),
        repeat_held_out: ratio(rep[1]),
        explained_tuning: ratio(expl[0]).unwrap_or(0.0),
        explained_held_out: ratio(expl[1]).unwrap_or(0.0),
    }
}

/// A candidate's figures: the simulator tuning seed, then per log.
#[derive(Debug, Clone, Serialize)]
struct Scored {
    candidate: Candidate,
    label: String,
    /// WSAC-GE on the simulator tuning seed: precision (assertiveness), mean |Δr| mm.
    sim_precision: f64,
    sim_abs_dr_mm: Option<f64>,
    /// WSAC's.
    sim_precision_wsac: f64,
    sim_abs_dr_mm_wsac: Option<f64>,
    /// (log, WSAC-GE, WSAC).
    logs: Vec<(String, Split, Split)>,
    admissible: bool,
    /// Mean WSAC-GE tuning repeatability over the posed logs.
    objective: f64,
    /// Mean WSAC-GE tuning explained over every log.
    explained: f64,
}

/// A log: its name, scans and reference poses (all or none).
type Log = (String, Vec<Scan>, Option<Vec<Pose2>>);

fn score(c: &Candidate, sim: &Dataset, logs: &[Log], args: &SensorArgs) -> Result<Scored> {
    let ge = c.wsac_ge()?;
    let w = c.wsac()?;
    let r_ge = run_method(&ge, sim, args.sim_seed, &|| {}).result;
    let r_w = run_method(&w, sim, args.sim_seed, &|| {}).result;
    let per_log: Vec<(String, Split, Split)> = logs
        .iter()
        .map(|(name, scans, poses)| {
            (
                name.clone(),
                split_figures(&ge, scans, poses.as_deref(), args.seed),
                split_figures(&w, scans, poses.as_deref(), args.seed),
            )
        })
        .collect();
    let posed: Vec<&Split> = per_log
        .iter()
        .filter(|l| l.1.repeat_tuning.is_some())
        .map(|l| &l.1)
        .collect();
    let objective =
        posed.iter().filter_map(|s| s.repeat_tuning).sum::<f64>() / posed.len().max(1) as f64;
    let explained =
        per_log.iter().map(|l| l.1.explained_tuning).sum::<f64>() / per_log.len().max(1) as f64;
    Ok(Scored {
        candidate: *c,
        label: c.label(),
        sim_precision: r_ge.assertiveness,
        sim_abs_dr_mm: r_ge.mean_abs_dr_mm,
        sim_precision_wsac: r_w.assertiveness,
        sim_abs_dr_mm_wsac: r_w.mean_abs_dr_mm,
        logs: per_log,
        admissible: false,
        objective,
        explained,
    })
}

/// The admissibility of every candidate against the bounds, relaxed to the fixed
/// model's figures (`scored[0]`) where those miss them.
fn mark_admissible(scored: &mut [Scored]) {
    let Some(fixed) = scored.first().cloned() else {
        return;
    };
    let min_precision = fixed.sim_precision.min(0.99);
    let max_dr = fixed.sim_abs_dr_mm.unwrap_or(f64::INFINITY).max(4.5);
    for s in scored.iter_mut() {
        s.admissible = s.sim_precision >= min_precision
            && s.sim_abs_dr_mm.is_some_and(|d| d <= max_dr)
            && s.logs
                .iter()
                .zip(&fixed.logs)
                .all(|(l, f)| l.1.explained_tuning >= f.1.explained_tuning.min(0.65));
    }
}

/// Whether `a` beats `b` by the protocol's order (module docs).
fn better(a: &Scored, b: &Scored) -> bool {
    let (ra, rb) = ((a.objective * 100.0).round(), (b.objective * 100.0).round());
    if ra != rb {
        return ra > rb;
    }
    if a.explained != b.explained {
        return a.explained > b.explained;
    }
    a.sim_abs_dr_mm.unwrap_or(f64::INFINITY) < b.sim_abs_dr_mm.unwrap_or(f64::INFINITY)
}

/// `glm-eval sensor`: runs the grid, writes sensor.md and sensor.json, returns the
/// Markdown.
pub fn run(args: &SensorArgs) -> Result<String> {
    if args.sim_seed == glm_sim::BENCHMARK_SEED {
        bail!(
            "the simulator tuning seed must differ from the benchmark seed {}",
            glm_sim::BENCHMARK_SEED
        );
    }
    let take = args.scans;
    let b = glm_sim::benchmark();
    let simulation = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, args.sim_seed)
        .context("simulation")?;
    let mut sim = dataset_from_simulation(
        "benchmark",
        &b.world,
        &simulation,
        Default::default(),
        Default::default(),
    )?;
    if let Some(n) = args.sim_scans {
        sim.truncate(n);
    }
    let paths = default_logs(&args.data);
    if paths.is_empty() {
        bail!(
            "no logs in {} (carmen/*.log[.gz] or a bag)",
            args.data.display()
        );
    }
    let logs = paths
        .iter()
        .map(|p| {
            let (scans, poses) = read_log(p, take)?;
            Ok((log_name(p), scans, poses))
        })
        .collect::<Result<Vec<_>>>()?;
    let (_, pool) = crate::thread_pool(args.threads)?;
    let cands = grid();
    let bar = indicatif::ProgressBar::new(cands.len() as u64);
    let mut scored: Vec<Scored> = pool.install(|| {
        cands
            .par_iter()
            .map(|c| {
                let s = score(c, &sim, &logs, args);
                bar.inc(1);
                s
            })
            .collect::<Result<Vec<_>>>()
    })?;
    bar.finish_and_clear();
    mark_admissible(&mut scored);
    let chosen = scored
        .iter()
        .enumerate()
        .filter(|(_, s)| s.admissible)
        .fold(None::<(usize, &Scored)>, |best, (i, s)| match best {
            Some((_, b)) if !better(s, b) => best,
            _ => Some((i, s)),
        })
        .map(|(i, _)| i);
    let md = markdown(&scored, chosen, args, sim.cases().len());
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {:?}", args.out))?;
    write_atomic(&args.out.join("sensor.md"), &md)?;
    let json = serde_json::json!({ "chosen": chosen, "candidates": scored });
    write_atomic(
        &args.out.join("sensor.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    Ok(md)
}

fn markdown(
    scored: &[Scored],
    chosen: Option<usize>,
    args: &SensorArgs,
    sim_scans: usize,
) -> String {
    let f3 = |v: Option<f64>| v.map_or("—".into(), |v| format!("{v:.3}"));
    let names: Vec<&str> = scored
        .first()
        .map(|s| s.logs.iter().map(|l| l.0.as_str()).collect())
        .unwrap_or_default();
    let mut headers = vec![
        "candidate".to_string(),
        "sim precision".into(),
        "sim |Δr| [mm]".into(),
    ];
    for n in &names {
        headers.push(format!("{n} rep / expl (tuning)"));
    }
    headers.push("mean rep".into());
    headers.push("mean expl".into());
    headers.push("admissible".into());
    let rows = scored
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut r = vec![
                if Some(i) == chosen {
                    format!("**{}** (chosen)", s.label)
                } else {
                    s.label.clone()
                },
                format!("{:.3}", s.sim_precision),
                s.sim_abs_dr_mm.map_or("—".into(), |d| format!("{d:.2}")),
            ];
            for l in &s.logs {
                r.push(format!(
                    "{} / {:.3}",
                    f3(l.1.repeat_tuning),
                    l.1.explained_tuning
                ));
            }
            r.push(format!("{:.4}", s.objective));
            r.push(format!("{:.4}", s.explained));
            r.push(if s.admissible { "yes" } else { "no" }.into());
            r
        })
        .collect();
    let tuning = Table {
        caption: format!(
            "WSAC-GE per candidate on tuning data (simulator seed {}, {sim_scans} scans; even scans / pairs of each log)",
            args.sim_seed
        ),
        headers,
        rows,
    };
    let mut md = format!(
        "Protocol (docs/algorithms.md, \"Sensor model\"): a candidate is admissible when WSAC-GE keeps \
         precision ≥ 0.99 and mean |Δr| ≤ 4.5 mm on simulator seed {} and explains ≥ 0.65 of the valid readings \
         of every log's even scans (each bound relaxed to the fixed model's figure where that misses it); the \
         admissible candidate with the best mean WSAC-GE repeatability over the pairs (i, i+1), i even, of the \
         posed logs (2 decimals) wins, then the best mean explained, then the smallest |Δr|, then grid order. \
         Generated by `{} -- sensor`.\n\n{}",
        args.sim_seed,
        crate::MAIN_COMMAND,
        tuning.to_markdown()
    );
    let fixed = scored.first();
    let pick = chosen.map(|i| &scored[i]);
    for (what, s) in [("fixed model (index 0)", fixed), ("chosen", pick)] {
        let Some(s) = s else { continue };
        let rows = s
            .logs
            .iter()
            .flat_map(|(n, ge, w)| {
                [("wsac-ge", ge), ("wsac", w)].map(|(m, x)| {
                    vec![
                        n.clone(),
                        m.to_string(),
                        f3(x.repeat_tuning),
                        f3(x.repeat_held_out),
                        format!("{:.3}", x.explained_tuning),
                        format!("{:.3}", x.explained_held_out),
                    ]
                })
            })
            .collect();
        let t = Table {
            caption: format!(
                "{what}: {} — tuning and held-out figures (WSAC on the simulator: precision {:.3}, |Δr| {} mm)",
                s.label,
                s.sim_precision_wsac,
                s.sim_abs_dr_mm_wsac
                    .map_or("—".into(), |d| format!("{d:.2}"))
            ),
            headers: [
                "log",
                "method",
                "rep tuning",
                "rep held out",
                "expl tuning",
                "expl held out",
            ]
            .map(String::from)
            .to_vec(),
            rows,
        };
        md.push_str(&format!("\n{}", t.to_markdown()));
    }
    if chosen.is_none() {
        md.push_str("\nNo candidate is admissible: the defaults stay as they are.\n");
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scored(precision: f64, dr: f64, explained: &[f64], objective: f64) -> Scored {
        let split = |e: f64| Split {
            explained_tuning: e,
            ..Split::default()
        };
        Scored {
            candidate: Candidate {
                sensor: SensorModel::Fixed,
                own_piece_fits: false,
            },
            label: String::new(),
            sim_precision: precision,
            sim_abs_dr_mm: Some(dr),
            sim_precision_wsac: precision,
            sim_abs_dr_mm_wsac: Some(dr),
            logs: explained
                .iter()
                .map(|&e| ("log".to_string(), split(e), split(e)))
                .collect(),
            admissible: false,
            objective,
            explained: explained.iter().sum::<f64>() / explained.len() as f64,
        }
    }

    #[test]
    fn bounds_relax_to_the_fixed_model_only_where_it_misses_them() {
        // The fixed model misses |Δr| ≤ 4.5 (4.6) and explains 0.62 of the second log.
        let mut s = vec![
            scored(0.992, 4.6, &[0.66, 0.62], 0.54),
            scored(0.995, 4.55, &[0.70, 0.63], 0.55),
            scored(0.995, 4.7, &[0.70, 0.63], 0.60),
            scored(0.995, 4.4, &[0.64, 0.70], 0.60),
            scored(0.989, 4.4, &[0.70, 0.70], 0.60),
        ];
        mark_admissible(&mut s);
        let a: Vec<bool> = s.iter().map(|s| s.admissible).collect();
        assert_eq!(a, [true, true, false, false, false]);
    }

    #[test]
    fn repeatability_at_two_decimals_then_explained_then_dr() {
        let a = scored(0.99, 4.0, &[0.70], 0.544);
        let b = scored(0.99, 4.0, &[0.68], 0.541);
        assert!(better(&a, &b) && !better(&b, &a));
        let c = scored(0.99, 4.0, &[0.60], 0.556);
        assert!(better(&c, &a));
        let d = scored(0.99, 3.9, &[0.70], 0.543);
        assert!(better(&d, &a));
        // The grid covers the fixed model and both fit choices.
        let g = grid();
        assert_eq!(g[0].sensor, SensorModel::Fixed);
        assert!(g.iter().any(|c| c.sensor == SensorModel::TUNED));
        assert!(g.iter().any(|c| c.own_piece_fits));
    }
}
