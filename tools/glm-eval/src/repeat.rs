//! `glm-eval repeat`: why WSAC's and WSAC-GE's segments do not repeat on real logs,
//! and what their reporting gates trade between repeatability and explained readings
//! (docs/algorithms.md, "Causes of unrepeated segments" and "Gates: repeatability
//! against explained").
//!
//! Split: the tuning pairs are (i, i+1) with i even, the tuning scans the even ones;
//! `--split report` gives the odd pairs and scans (held out).
//!
//! - causes: every unrepeated segment of the later scan of each pair gets one
//!   [`Cause`] ([`glm_eval::real_causes`]), per log and method and per length bin;
//! - `--sweep`: a grid over the reporting gates (minimum length, minimum points, the
//!   largest σ_α) for both methods; repeatability and explained per log, and which
//!   settings meet issue 13's targets.
use crate::real::{default_logs, log_name, read_log};
use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use glm_eval::real::{RepeatOptions, map_stats, repeatability, world_segments};
use glm_eval::real_causes::{Cause, CauseCounts, classify_pair};
use glm_eval::report::{Table, write_atomic};
use glm_extract::{Extractor, LineMap, Scan, Wsac, WsacCommon, WsacGe, WsacGeOptions, WsacOptions};
use glm_fit::{Pose2, scan_rng};
use rayon::prelude::*;
use serde::Serialize;
use std::path::PathBuf;

/// Which pairs and scans are scored.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    /// Pairs (i, i+1) with i even; even scans.
    Tuning,
    /// Pairs with i odd; odd scans (held out).
    Report,
}

impl Split {
    fn parity(self) -> usize {
        match self {
            Split::Tuning => 0,
            Split::Report => 1,
        }
    }
}

/// Arguments of `glm-eval repeat`.
#[derive(Args, Debug)]
pub struct RepeatArgs {
    /// Output directory (repeat.md, repeat.json).
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval/repeat")]
    out: PathBuf,
    /// Logs (repeatable); default: every posed CARMEN log in --data.
    #[arg(long, value_name = "FILE")]
    log: Vec<PathBuf>,
    /// Folder of the shared data.
    #[arg(long, value_name = "DIR", default_value = "../shared/data")]
    data: PathBuf,
    /// Only the first N scans of each log.
    #[arg(long, value_name = "N")]
    scans: Option<usize>,
    /// Extractor seed (per scan: scan_rng(seed, method, index)).
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// The pairs scored.
    #[arg(long, value_enum, default_value = "tuning")]
    split: Split,
    /// Also sweep the reporting gates.
    #[arg(long)]
    sweep: bool,
    /// Band (m) around a segment in which readings of the earlier scan see it.
    #[arg(long, value_name = "M", default_value_t = 0.03)]
    near: f64,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Grow reported segments over the free in-band readings next to their ends
    /// (`WsacCommon::grow_ends`, off by default).
    #[arg(long)]
    grow: bool,
}

/// The logs with reference poses: (name, scans, poses).
type Log = (String, Vec<Scan>, Vec<Pose2>);

/// The gates a sweep point sets on both methods (`None`: the method's default).
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
struct GateSet {
    min_length: Option<f64>,
    min_points: Option<usize>,
    max_alpha_std_deg: Option<f64>,
}

impl GateSet {
    const DEFAULT: GateSet = GateSet {
        min_length: None,
        min_points: None,
        max_alpha_std_deg: None,
    };

    fn apply(&self, c: &mut WsacCommon) {
        if let Some(l) = self.min_length {
            c.min_segment_length = l;
        }
        if let Some(p) = self.min_points {
            c.min_segment_points = p;
        }
        if let Some(a) = self.max_alpha_std_deg {
            c.max_alpha_std = a.to_radians();
        }
    }

    fn label(&self) -> String {
        let f = |v: Option<String>| v.unwrap_or_else(|| "def".into());
        format!(
            "len {} / pts {} / σα {}",
            f(self.min_length.map(|v| format!("{v:.2}"))),
            f(self.min_points.map(|v| v.to_string())),
            f(self.max_alpha_std_deg.map(|v| format!("{v}°")))
        )
    }

    fn extractors(&self, grow_ends: bool) -> Result<Vec<(&'static str, Box<dyn Extractor>)>> {
        let mut ge = WsacGeOptions::default();
        self.apply(&mut ge.common);
        ge.common.grow_ends = grow_ends;
        let mut w = WsacOptions::default();
        self.apply(&mut w.common);
        w.common.grow_ends = grow_ends;
        Ok(vec![
            ("wsac-ge", Box::new(WsacGe::new(ge)?) as Box<dyn Extractor>),
            ("wsac", Box::new(Wsac::new(w)?)),
        ])
    }
}

fn grid() -> Vec<GateSet> {
    let mut v = vec![GateSet::DEFAULT];
    for min_length in [None, Some(0.2), Some(0.3), Some(0.45), Some(0.6), Some(1.0)] {
        for min_points in [None, Some(8), Some(12)] {
            for max_alpha_std_deg in [None, Some(2.0), Some(1.0), Some(0.5)] {
                let g = GateSet {
                    min_length,
                    min_points,
                    max_alpha_std_deg,
                };
                if g != GateSet::DEFAULT {
                    v.push(g);
                }
            }
        }
    }
    v
}

/// Every map of a log, extracted one scan at a time.
fn maps_of(ex: &dyn Extractor, scans: &[Scan], seed: u64) -> Vec<LineMap> {
    scans
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let mut m = LineMap::new();
            ex.extract_into(s, &mut scan_rng(seed, ex.name(), k), &mut m);
            m
        })
        .collect()
}

fn causes(log: &Log, maps: &[LineMap], split: Split, near: f64) -> CauseCounts {
    let (_, scans, poses) = log;
    let o = RepeatOptions::default();
    let mut c = CauseCounts::default();
    for i in (split.parity()..scans.len().saturating_sub(1)).step_by(2) {
        c.add(&classify_pair(
            (&scans[i], &maps[i], &poses[i]),
            (&scans[i + 1], &maps[i + 1], &poses[i + 1]),
            &o,
            near,
        ));
    }
    c
}

/// Repeatability over the split's pairs and explained over its scans.
fn split_figures(log: &Log, maps: &[LineMap], split: Split) -> (f64, f64) {
    let (_, scans, poses) = log;
    let o = RepeatOptions::default();
    let (mut r, mut c, mut sup, mut val) = (0, 0, 0, 0);
    for i in (split.parity()..scans.len()).step_by(2) {
        let st = map_stats(&scans[i], &maps[i]);
        sup += st.supporting;
        val += st.valid;
        if i + 1 < scans.len() {
            let (a, b) = repeatability(
                &world_segments(&maps[i], &poses[i]),
                &world_segments(&maps[i + 1], &poses[i + 1]),
                &o,
            );
            r += a;
            c += b;
        }
    }
    (r as f64 / c.max(1) as f64, sup as f64 / val.max(1) as f64)
}

/// kam3k's figures (issue 13): best repeatability (example.launch) and node
/// defaults, per log name; WSAC-GE's target is above the first, WSAC's at least
/// the second.
fn kam3k(log: &str) -> Option<(f64, f64)> {
    match log {
        "csail-corrected" => Some((0.638, 0.569)),
        "intel-corrected" => Some((0.663, 0.638)),
        "aces-corrected" => Some((0.589, 0.539)),
        _ => None,
    }
}

#[derive(Debug, Clone, Serialize)]
struct SweepRow {
    gates: GateSet,
    /// (log, method, repeatability, explained).
    figures: Vec<(String, String, f64, f64)>,
}

/// `glm-eval repeat`: writes repeat.md and repeat.json, returns the Markdown.
pub fn run(args: &RepeatArgs) -> Result<String> {
    let paths = if args.log.is_empty() {
        default_logs(&args.data)
    } else {
        args.log.clone()
    };
    let mut logs: Vec<Log> = Vec::new();
    for p in &paths {
        let (scans, poses) = read_log(p, args.scans.unwrap_or(usize::MAX))?;
        if let Some(poses) = poses
            && kam3k(&log_name(p)).is_some()
        {
            logs.push((log_name(p), scans, poses));
        }
    }
    if logs.is_empty() {
        bail!(
            "no posed log among csail / intel / aces in {}",
            args.data.display()
        );
    }
    let (_, pool) = crate::thread_pool(args.threads)?;
    let defaults = GateSet::DEFAULT.extractors(args.grow)?;
    // Causes under the default gates.
    let jobs: Vec<(usize, usize)> = (0..logs.len())
        .flat_map(|l| (0..defaults.len()).map(move |m| (l, m)))
        .collect();
    let counted: Vec<(usize, usize, CauseCounts)> = pool.install(|| {
        jobs.par_iter()
            .map(|&(l, m)| {
                let maps = maps_of(defaults[m].1.as_ref(), &logs[l].1, args.seed);
                (l, m, causes(&logs[l], &maps, args.split, args.near))
            })
            .collect()
    });
    let mut md = format!(
        "Generated by `{} -- repeat{}{}` (seed {}; {} pairs: (i, i+1) with i {}).\n\n",
        crate::MAIN_COMMAND,
        if args.split == Split::Report {
            " --split report"
        } else {
            ""
        },
        match (args.sweep, args.grow) {
            (true, true) => " --sweep --grow",
            (true, false) => " --sweep",
            (false, true) => " --grow",
            _ => "",
        },
        args.seed,
        if args.split == Split::Tuning {
            "tuning"
        } else {
            "held-out"
        },
        if args.split == Split::Tuning {
            "even"
        } else {
            "odd"
        },
    );
    md.push_str(&causes_table(&logs, &defaults, &counted).to_markdown());
    md.push('\n');
    md.push_str(&length_table(&defaults, &counted).to_markdown());
    let mut json = serde_json::json!({ "causes": counted.iter().map(|(l, m, c)| {
        serde_json::json!({"log": logs[*l].0, "method": defaults[*m].0, "counts": c})
    }).collect::<Vec<_>>() });
    if args.sweep {
        let g = grid();
        let bar = indicatif::ProgressBar::new(g.len() as u64);
        let rows: Vec<SweepRow> = pool.install(|| {
            g.par_iter()
                .map(|gs| {
                    let exs = gs.extractors(args.grow)?;
                    let mut figures = Vec::new();
                    for log in &logs {
                        for (name, ex) in &exs {
                            let maps = maps_of(ex.as_ref(), &log.1, args.seed);
                            let (r, e) = split_figures(log, &maps, args.split);
                            figures.push((log.0.clone(), name.to_string(), r, e));
                        }
                    }
                    bar.inc(1);
                    Ok(SweepRow {
                        gates: *gs,
                        figures,
                    })
                })
                .collect::<Result<Vec<_>>>()
        })?;
        bar.finish_and_clear();
        md.push('\n');
        md.push_str(&sweep_markdown(&rows));
        json["sweep"] = serde_json::to_value(&rows)?;
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {:?}", args.out))?;
    write_atomic(&args.out.join("repeat.md"), &md)?;
    write_atomic(
        &args.out.join("repeat.json"),
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    Ok(md)
}

fn pct(a: usize, b: usize) -> String {
    format!("{:.1}", 100.0 * a as f64 / b.max(1) as f64)
}

fn causes_table(
    logs: &[Log],
    exs: &[(&'static str, Box<dyn Extractor>)],
    counted: &[(usize, usize, CauseCounts)],
) -> Table {
    let mut headers: Vec<String> = [
        "log",
        "method",
        "counted",
        "repeatability",
        "corrected poses",
        "unrepeated",
    ]
    .map(String::from)
    .to_vec();
    headers.extend(Cause::ALL.iter().map(|c| format!("{} [%]", c.label())));
    headers.push("mean correction [mrad / mm]".into());
    headers.push("pairs corrected > 1° or 5 cm [%]".into());
    headers.push("not extracted: free readings < 5 / 5–9 / ≥ 10".into());
    let rows = counted
        .iter()
        .map(|(l, m, c)| {
            let un = c.counted - c.repeated;
            let mut r = vec![
                logs[*l].0.clone(),
                exs[*m].0.to_string(),
                c.counted.to_string(),
                format!("{:.3}", c.repeated as f64 / c.counted.max(1) as f64),
                format!(
                    "{:.3}",
                    c.repeated_corrected as f64 / c.counted.max(1) as f64
                ),
                un.to_string(),
            ];
            r.extend(Cause::ALL.iter().map(|&k| pct(c.of(k), un)));
            r.push(format!(
                "{:.1} / {:.1}",
                1e3 * c.correction_sum.0 / c.pairs.max(1) as f64,
                1e3 * c.correction_sum.1 / c.pairs.max(1) as f64
            ));
            r.push(pct(c.large_corrections, c.pairs));
            let f = c.not_extracted_free;
            r.push(format!("{} / {} / {}", f[0], f[1], f[2]));
            r
        })
        .collect();
    Table {
        caption: "Unrepeated segments by cause (share of the unrepeated, %), default gates".into(),
        headers,
        rows,
    }
}

fn length_table(
    exs: &[(&'static str, Box<dyn Extractor>)],
    counted: &[(usize, usize, CauseCounts)],
) -> Table {
    let bins = ["0.3–0.6 m", "0.6–1 m", "1–3 m", "≥ 3 m"];
    let mut rows = Vec::new();
    for (m, (name, _)) in exs.iter().enumerate() {
        let mut all = CauseCounts::default();
        for (_, mm, c) in counted {
            if *mm == m {
                all.add(c);
            }
        }
        let mut r = vec![name.to_string(), "counted".into()];
        r.extend((0..4).map(|b| all.counted_by_length[b].to_string()));
        rows.push(r);
        for (k, cause) in Cause::ALL.iter().enumerate() {
            let mut r = vec![name.to_string(), cause.label().to_string()];
            r.extend((0..4).map(|b| pct(all.by_length[k][b], all.counted_by_length[b])));
            rows.push(r);
        }
    }
    let mut headers = vec!["method".to_string(), "cause".into()];
    headers.extend(bins.iter().map(|s| format!("{s} [% of counted]")));
    Table {
        caption: "Unrepeated segments by cause and length of the later segment (all logs; % of the counted segments of that length)".into(),
        headers,
        rows,
    }
}

fn sweep_markdown(rows: &[SweepRow]) -> String {
    let mut logs: Vec<String> = Vec::new();
    for f in rows.first().map(|r| r.figures.as_slice()).unwrap_or(&[]) {
        if !logs.contains(&f.0) {
            logs.push(f.0.clone());
        }
    }
    let mut md = String::new();
    for method in ["wsac-ge", "wsac"] {
        let mut headers = vec!["gates (length m / points / σ_α)".to_string()];
        for l in &logs {
            headers.push(format!("{l} rep / expl"));
        }
        headers.extend(["mean rep", "min expl", "targets"].map(String::from));
        let mut body = Vec::new();
        for r in rows {
            let figs: Vec<&(String, String, f64, f64)> =
                r.figures.iter().filter(|f| f.1 == method).collect();
            let mut row = vec![r.gates.label()];
            let mut meets = true;
            for f in &figs {
                row.push(format!("{:.3} / {:.3}", f.2, f.3));
                let (best, node) = kam3k(&f.0).unwrap_or((0.0, 0.0));
                meets &= match method {
                    "wsac-ge" => f.2 > best && f.3 >= 0.65,
                    _ => f.2 >= node,
                };
            }
            let mean = figs.iter().map(|f| f.2).sum::<f64>() / figs.len().max(1) as f64;
            let min_e = figs.iter().map(|f| f.3).fold(f64::INFINITY, f64::min);
            row.push(format!("{mean:.3}"));
            row.push(format!("{min_e:.3}"));
            row.push(if meets { "met" } else { "—" }.into());
            body.push((mean, min_e, row));
        }
        // The frontier: no other setting has both a higher mean repeatability and a
        // higher smallest explained.
        let frontier: Vec<bool> = body
            .iter()
            .map(|a| {
                !body
                    .iter()
                    .any(|b| (b.0 >= a.0 && b.1 > a.1) || (b.0 > a.0 && b.1 >= a.1))
            })
            .collect();
        let rows_out = body
            .into_iter()
            .zip(frontier)
            .map(|((_, _, mut row), f)| {
                if f {
                    row[0] = format!("**{}**", row[0]);
                }
                row
            })
            .collect();
        let t = Table {
            caption: format!(
                "{method}: repeatability / explained over the split per gate setting (bold: on the frontier of mean repeatability against the smallest explained; targets: {})",
                if method == "wsac-ge" {
                    "above kam3k's best on every log, explained ≥ 0.65"
                } else {
                    "at least kam3k's node defaults on every log"
                }
            ),
            headers,
            rows: rows_out,
        };
        md.push_str(&t.to_markdown());
        md.push('\n');
    }
    md
}
