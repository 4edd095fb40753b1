//! `glm-eval slam`: scan matching and global map building on the simulated benchmark
//! and on the real CARMEN logs (SPEC §5; thesis §5.2, figs. 5.7–5.8).
//!
//! - Simulated benchmark (glm-sim, noisy odometry): the [`glm_slam::Mapper`] chain
//!   from the odometry guess; ATE and RPE against the true poses.
//! - Every CARMEN log in `../shared/data/carmen` (or `--log FILE`): the chain without
//!   odometry (constant-velocity guess; the corrected logs' odometry slot holds the
//!   reference pose, so it is never used); RPE of every consecutive pair against the
//!   logs' corrected poses. A pair *succeeds* when its RPE is below 0.10 m and 2°.
//! - The FLASER beam step of even beam counts (180, 360): the same run with
//!   180°/n and with 180°/(n−1); the slope of estimated against reference rotations
//!   between consecutive scans settles which is right (a wrong step scales every
//!   bearing, hence every rotation, by n/(n−1)).
//! - One SVG per dataset and matcher (points grey, lines black, trajectory), and the
//!   rows appended to `results.json` under `"slam"` (docs/formats.md).
use crate::report::write_atomic;
use anyhow::{Context, Result, bail};
use clap::Args;
use glm_extract::{Extractor, LineMap, Scan, extractor};
use glm_fit::{Point2, Pose2, rng_from_seed};
use glm_io::{CarmenOptions, CarmenReader, FlaserStep, SvgFigure};
use glm_slam::{
    MATCHER_NAMES, Mapper, MapperOptions, MotionModel, PoseError, ate, matcher, mean_std, relative,
};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `glm-eval slam`.
#[derive(Args, Debug, Clone)]
pub struct SlamArgs {
    /// Comma-separated matcher names (default: every registered matcher).
    #[arg(long, value_name = "M,…", value_delimiter = ',')]
    pub matcher: Option<Vec<String>>,
    /// One CARMEN log instead of every available dataset.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// Output directory (results.json, slam-*.svg).
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval")]
    pub out: PathBuf,
    /// Line extractor (glm-extract registry name) for the GLMs.
    #[arg(long, value_name = "NAME", default_value = "wsac-ge")]
    pub extractor: String,
    /// Use only the first N scans of each dataset.
    #[arg(long, value_name = "N")]
    pub scans: Option<usize>,
    /// Skip the FLASER beam-step comparison.
    #[arg(long)]
    pub no_beam_step: bool,
    /// Data folder (default: `<workspace>/../shared/data`).
    #[arg(long, value_name = "DIR")]
    pub data: Option<PathBuf>,
    /// Seed of the simulation.
    #[arg(long, value_name = "N", default_value_t = glm_sim::BENCHMARK_SEED)]
    pub seed: u64,
}

/// One row of `"slam"` in results.json.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct SlamRow {
    /// Dataset name (`benchmark`, `intel-corrected`, …; a beam-step variant adds
    /// ` step=180/(n-1)` or ` step=180/n`).
    pub dataset: String,
    /// Matcher registry name.
    pub matcher: String,
    /// Guess of each registration: `odometry` or `constant-velocity`.
    pub guess: String,
    /// Scans registered.
    pub scans: usize,
    /// Mean RPE translation over the successful pairs, metres.
    pub rpe_trans_mean_m: f64,
    /// Standard deviation of the same, metres.
    pub rpe_trans_std_m: f64,
    /// Mean RPE rotation over the successful pairs, degrees.
    pub rpe_rot_mean_deg: f64,
    /// Standard deviation of the same, degrees.
    pub rpe_rot_std_deg: f64,
    /// Mean RPE translation over all pairs, metres.
    pub rpe_all_trans_mean_m: f64,
    /// Mean RPE rotation over all pairs, degrees.
    pub rpe_all_rot_mean_deg: f64,
    /// ATE after the best rigid alignment, metres (simulated data only).
    pub ate_m: Option<f64>,
    /// Mean time per alignment, ms.
    pub mean_ms: f64,
    /// Largest time of one alignment, ms.
    pub max_ms: f64,
    /// Mean time of the line extraction per scan, ms (not included in `mean_ms`).
    pub extract_mean_ms: f64,
    /// Pairs whose alignment failed (error or too few inliers: the guess was used).
    pub failures: usize,
    /// Pairs with RPE < 0.10 m and < 2°, over all pairs.
    pub success_rate: f64,
    /// Least-squares slope (through the origin) of estimated against reference
    /// rotation between consecutive scans, over the successful pairs (1 when the
    /// beam step is right; a step wrong by a factor k gives about k).
    pub rotation_slope: f64,
}

/// A dataset ready for mapping: scans with their lines and poses.
struct Prepared {
    name: String,
    scans: Vec<(Scan, LineMap)>,
    truth: Vec<Pose2>,
    odometry: Option<Vec<Pose2>>,
    extract_mean_ms: f64,
}

fn data_dir(args: &SlamArgs) -> PathBuf {
    args.data
        .clone()
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"))
}

fn prepare(
    name: &str,
    scans: Vec<Scan>,
    truth: Vec<Pose2>,
    odometry: Option<Vec<Pose2>>,
    ex: &dyn Extractor,
) -> Result<Prepared> {
    let pb = bar(scans.len() as u64, &format!("{name}: lines"));
    let mut out = Vec::with_capacity(scans.len());
    let mut total = 0.0;
    for (i, s) in scans.into_iter().enumerate() {
        let mut rng = rng_from_seed(i as u64);
        let t0 = Instant::now();
        let lines = ex.extract(&s, &mut rng);
        total += t0.elapsed().as_secs_f64();
        out.push((s, lines));
        pb.inc(1);
    }
    pb.finish_and_clear();
    let n = out.len().max(1) as f64;
    Ok(Prepared {
        name: name.to_string(),
        scans: out,
        truth,
        odometry,
        extract_mean_ms: 1e3 * total / n,
    })
}

fn bar(len: u64, msg: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{msg:30} {bar:40} {pos}/{len} {eta}") {
        pb.set_style(style);
    }
    pb.set_message(msg.to_string());
    pb
}

fn simulated(args: &SlamArgs, ex: &dyn Extractor) -> Result<Prepared> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, args.seed)
        .context("simulating the benchmark")?;
    let take = args.scans.unwrap_or(usize::MAX);
    let mut scans = Vec::new();
    let mut truth = Vec::new();
    let mut odom = Vec::new();
    for s in sim.scans.iter().take(take) {
        scans.push(Scan::from_sim(s, &sim.laser).context("simulated scan")?);
        truth.push(s.pose);
        odom.push(s.odometry);
    }
    prepare("benchmark", scans, truth, Some(odom), ex)
}

fn carmen(
    path: &Path,
    step: FlaserStep,
    name: &str,
    args: &SlamArgs,
    ex: &dyn Extractor,
) -> Result<Prepared> {
    let opts = CarmenOptions {
        step,
        ..CarmenOptions::default()
    };
    let reader = CarmenReader::open(path, opts).with_context(|| format!("opening {path:?}"))?;
    let take = args.scans.unwrap_or(usize::MAX);
    let mut scans = Vec::new();
    let mut truth = Vec::new();
    for rec in reader.scans().take(take) {
        let rec = rec.with_context(|| format!("reading {path:?}"))?;
        let Some(pose) = rec.pose else {
            bail!("{path:?}: scan {} has no reference pose", rec.index);
        };
        scans.push(rec.scan);
        truth.push(pose);
    }
    if scans.len() < 2 {
        bail!("{path:?}: fewer than two scans");
    }
    prepare(name, scans, truth, None, ex)
}

/// A pair *succeeds* when its RPE is below 0.10 m and 2° (the module docs).
fn succeeded(e: &PoseError) -> bool {
    e.translation < 0.10 && e.rotation < 2f64.to_radians()
}

/// Runs one matcher over a prepared dataset; returns the row and the mapper.
fn run_one(d: &Prepared, matcher_name: &str) -> Result<(SlamRow, Mapper)> {
    let m = matcher(matcher_name)?;
    let opts = MapperOptions {
        motion_model: MotionModel::ConstantVelocity,
        ..MapperOptions::default()
    };
    let mut mapper = Mapper::new(m, opts);
    let pb = bar(
        d.scans.len() as u64,
        &format!("{} {}", d.name, matcher_name),
    );
    let mut times = Vec::with_capacity(d.scans.len());
    for (i, (scan, lines)) in d.scans.iter().enumerate() {
        let odom = d.odometry.as_ref().map(|o| o[i]);
        let step = mapper.add(scan, lines, odom);
        if i > 0 {
            times.push(step.align_seconds * 1e3);
        }
        pb.inc(1);
    }
    pb.finish_and_clear();
    let traj = mapper.trajectory();
    let mut errors = Vec::new();
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for i in 1..traj.len() {
        let est = relative(&traj[i - 1], &traj[i]);
        let tru = relative(&d.truth[i - 1], &d.truth[i]);
        let e = PoseError::between(&est, &tru);
        if succeeded(&e) {
            sxy += est.theta() * tru.theta();
            sxx += tru.theta() * tru.theta();
        }
        errors.push(e);
    }
    let ok: Vec<&PoseError> = errors.iter().filter(|e| succeeded(e)).collect();
    let (tm, ts) = mean_std(ok.iter().map(|e| e.translation));
    let (rm, rs) = mean_std(ok.iter().map(|e| e.rotation.to_degrees()));
    let (atm, _) = mean_std(errors.iter().map(|e| e.translation));
    let (arm, _) = mean_std(errors.iter().map(|e| e.rotation.to_degrees()));
    let (mean_ms, _) = mean_std(times.iter().copied());
    let row = SlamRow {
        dataset: d.name.clone(),
        matcher: matcher_name.to_string(),
        guess: if d.odometry.is_some() {
            "odometry".into()
        } else {
            "constant-velocity".into()
        },
        scans: traj.len(),
        rpe_trans_mean_m: tm,
        rpe_trans_std_m: ts,
        rpe_rot_mean_deg: rm,
        rpe_rot_std_deg: rs,
        rpe_all_trans_mean_m: atm,
        rpe_all_rot_mean_deg: arm,
        ate_m: if d.odometry.is_some() {
            ate(traj, &d.truth)
        } else {
            None
        },
        mean_ms,
        max_ms: times.iter().copied().fold(0.0, f64::max),
        extract_mean_ms: d.extract_mean_ms,
        failures: mapper.failures(),
        success_rate: ok.len() as f64 / errors.len().max(1) as f64,
        rotation_slope: if sxx > 0.0 { sxy / sxx } else { f64::NAN },
    };
    Ok((row, mapper))
}

/// The SVG of a map: points grey, lines black, trajectory orange (thesis fig. 5.7/5.8).
pub fn map_figure(mapper: &Mapper, title: &str) -> String {
    let mut fig = SvgFigure::default();
    fig.title(title);
    fig.points(mapper.points().iter().copied(), "#9a9a9a");
    let segs: Vec<(Point2, Point2)> = mapper
        .confirmed_lines()
        .map(|l| (l.segment.start(), l.segment.end()))
        .collect();
    fig.segments(segs, Some("#000000"));
    fig.trajectory(mapper.trajectory(), "#ff7f0e");
    if let Some(p) = mapper.trajectory().last() {
        fig.pose(*p, "#d62728");
    }
    fig.render()
}

fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Appends (replacing rows with the same dataset and matcher) to `results.json`.
fn append_results(path: &Path, rows: &[SlamRow]) -> Result<()> {
    let mut doc: serde_json::Value = match std::fs::read_to_string(path) {
        Ok(t) => serde_json::from_str(&t).with_context(|| format!("parsing {path:?}"))?,
        Err(_) => serde_json::json!({}),
    };
    let obj = doc
        .as_object_mut()
        .context("results.json is not a JSON object")?;
    let mut existing: Vec<serde_json::Value> = obj
        .get("slam")
        .and_then(|v| v.as_array().cloned())
        .unwrap_or_default();
    for r in rows {
        existing.retain(|v| {
            v.get("dataset").and_then(|d| d.as_str()) != Some(&r.dataset)
                || v.get("matcher").and_then(|d| d.as_str()) != Some(&r.matcher)
        });
        existing.push(serde_json::to_value(r)?);
    }
    obj.insert("slam".into(), serde_json::Value::Array(existing));
    write_atomic(path, &serde_json::to_string_pretty(&doc)?)
}

fn log_name(path: &Path) -> String {
    let f = path.file_name().and_then(|s| s.to_str()).unwrap_or("log");
    f.trim_end_matches(".gz")
        .trim_end_matches(".log")
        .to_string()
}

/// `glm-eval slam`.
pub fn run(args: &SlamArgs) -> Result<()> {
    let matchers: Vec<String> = match &args.matcher {
        Some(m) => m.clone(),
        None => MATCHER_NAMES.iter().map(|s| s.to_string()).collect(),
    };
    for m in &matchers {
        matcher(m)?;
    }
    // One extractor for every dataset, made before any log is read: a mistyped name
    // is refused (the error lists the registry) rather than replaced by another.
    let ex = extractor(&args.extractor).context("--extractor")?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {:?}", args.out))?;
    let mut logs: Vec<PathBuf> = Vec::new();
    let mut datasets: Vec<Prepared> = Vec::new();
    match &args.log {
        Some(p) => logs.push(p.clone()),
        None => {
            datasets.push(simulated(args, ex.as_ref())?);
            let dir = data_dir(args).join("carmen");
            match std::fs::read_dir(&dir) {
                Ok(rd) => {
                    let mut v: Vec<PathBuf> = rd
                        .filter_map(|e| e.ok().map(|e| e.path()))
                        .filter(|p| {
                            p.file_name()
                                .and_then(|s| s.to_str())
                                .is_some_and(|s| s.ends_with(".log") || s.ends_with(".log.gz"))
                        })
                        .collect();
                    v.sort();
                    logs.extend(v);
                }
                Err(_) => tracing::warn!("no CARMEN logs: {dir:?} is absent"),
            }
        }
    }
    let mut rows = Vec::new();
    let emit = |d: &Prepared, m: &str, rows: &mut Vec<SlamRow>| -> Result<()> {
        let (row, mapper) = run_one(d, m)?;
        tracing::info!(
            "{} {}: success {:.1} %, RPE {:.4} m {:.3}°, {:.2} ms, failures {}",
            row.dataset,
            row.matcher,
            100.0 * row.success_rate,
            row.rpe_trans_mean_m,
            row.rpe_rot_mean_deg,
            row.mean_ms,
            row.failures
        );
        let svg = map_figure(&mapper, &format!("{} — {}", row.dataset, row.matcher));
        write_atomic(
            &args
                .out
                .join(format!("slam-{}-{}.svg", slug(&row.dataset), slug(m))),
            &svg,
        )?;
        rows.push(row);
        Ok(())
    };
    for d in &datasets {
        for m in &matchers {
            emit(d, m, &mut rows)?;
        }
    }
    for path in &logs {
        let name = log_name(path);
        let d = carmen(path, FlaserStep::Auto, &name, args, ex.as_ref())?;
        let beams = d.scans.first().map(|s| s.0.len()).unwrap_or(0);
        for m in &matchers {
            emit(&d, m, &mut rows)?;
        }
        if !args.no_beam_step && beams % 2 == 0 {
            // Auto is 180°/n for even counts: compare with 180°/(n−1) on the first
            // matcher (the best combination when given first).
            drop(d);
            let alt = carmen(
                path,
                FlaserStep::FovOverNMinus1,
                &format!("{name} step=180/(n-1)"),
                args,
                ex.as_ref(),
            )?;
            emit(&alt, &matchers[0], &mut rows)?;
        }
    }
    append_results(&args.out.join("results.json"), &rows)?;
    // A plain summary for the terminal.
    println!(
        "{:<36} {:<18} {:>6} {:>8} {:>9} {:>8} {:>8} {:>7} {:>5} {:>8}",
        "dataset", "matcher", "scans", "success", "RPE m", "RPE °", "ATE m", "ms", "fail", "slope"
    );
    for r in &rows {
        println!(
            "{:<36} {:<18} {:>6} {:>7.1}% {:>9.4} {:>8.3} {:>8} {:>7.2} {:>5} {:>8.5}",
            r.dataset,
            r.matcher,
            r.scans,
            100.0 * r.success_rate,
            r.rpe_trans_mean_m,
            r.rpe_rot_mean_deg,
            r.ate_m
                .map(|a| format!("{a:.4}"))
                .unwrap_or_else(|| "—".into()),
            r.mean_ms,
            r.failures,
            r.rotation_slope
        );
    }
    Ok(())
}
