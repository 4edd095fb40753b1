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
//!   bearing, hence every rotation, by n/(n−1)); run with
//!   [`glm_slam::DEFAULT_MATCHER`].
//! - `--pairs FILE.csv`: every pair of every run (estimated and reference relative
//!   pose, error, chosen hypothesis, fitness, degenerate flag, time).
//! - One SVG per dataset and matcher (points grey, lines black, trajectory), and the
//!   rows appended to `results.json` under `"slam"` (docs/formats.md).
use crate::names::{ExtractorName, MatcherName};
use anyhow::{Context, Result, bail};
use clap::Args;
use glm_eval::ResultsFile;
use glm_eval::report::write_atomic;
use glm_eval::slam::{SlamDataset, SlamPair, SlamRow, map_figure, run_matcher_with};
use glm_extract::{Extractor, Scan, extractor};
use glm_fit::Pose2;
use glm_io::{CarmenOptions, CarmenReader, FlaserStep};
use glm_slam::{DEFAULT_MATCHER, MATCHER_NAMES, Mapper, MapperOptions, MotionModel};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};

/// Arguments of `glm-eval slam`.
#[derive(Args, Debug, Clone)]
pub struct SlamArgs {
    /// Comma-separated matcher names (default: every registered matcher).
    #[arg(long, value_name = "M,…", value_delimiter = ',')]
    pub matcher: Option<Vec<MatcherName>>,
    /// One CARMEN log instead of every available dataset.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// Output directory (results.json, slam-*.svg).
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval")]
    pub out: PathBuf,
    /// Line extractor (glm-extract registry name) for the GLMs.
    #[arg(long, value_name = "NAME", default_value = "wsac-ge")]
    pub extractor: ExtractorName,
    /// Use only the first N scans of each dataset.
    #[arg(long, value_name = "N")]
    pub scans: Option<usize>,
    /// Skip the FLASER beam-step comparison.
    #[arg(long)]
    pub no_beam_step: bool,
    /// Data folder (default: `<workspace>/../shared/data`).
    #[arg(long, value_name = "DIR")]
    pub data: Option<PathBuf>,
    /// Write every pair (dataset, matcher, index, estimated and reference relative
    /// pose, error, chosen hypothesis, fitness, degenerate flag, time) to this CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub pairs: Option<PathBuf>,
    /// Shift of the line extractor's per-scan seeds (0: scan i draws from seed i).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub extractor_seed: u64,
    /// Seed of the simulation.
    #[arg(long, value_name = "N", default_value_t = glm_sim::BENCHMARK_SEED)]
    pub seed: u64,
    /// Skip the pose-graph runs (loop closure, fused line map, slam-global.json).
    #[arg(long)]
    pub no_loops: bool,
    /// A held-out simulated log, `WORLD.json,TRAJECTORY.json` (glm-sim files; e.g.
    /// fixtures/slam): mapped without odometry, like the real logs, and scored
    /// against the simulator's true poses; repeatable. The dataset is named after
    /// the trajectory file.
    #[arg(long, value_name = "WORLD,TRAJECTORY")]
    pub sim: Vec<String>,
    /// Scans in the Mapper's local submap, the previous scan included (1: the
    /// previous scan alone; default: `SubmapOptions::default`).
    #[arg(long, value_name = "N")]
    pub submap_scans: Option<usize>,
    /// Spacing of the submap's earlier scans, metres (default: `SubmapOptions`).
    #[arg(long, value_name = "M")]
    pub submap_spacing: Option<f64>,
    /// Voxel of the submap's earlier points, metres (0: every point; default:
    /// `SubmapOptions`).
    #[arg(long, value_name = "M")]
    pub submap_voxel: Option<f64>,
    /// What the submap is used for, a comma-separated subset of `refine`, `fitness`,
    /// `search`, `hypothesis` (`none`: nothing; default: `SubmapOptions`).
    #[arg(long, value_name = "USE,…", value_delimiter = ',')]
    pub submap_use: Option<Vec<String>>,
}

/// The Mapper options of `glm-eval slam` (constant velocity, the `--submap-*`
/// arguments over the defaults).
fn mapper_options(args: &SlamArgs) -> Result<MapperOptions> {
    let mut o = MapperOptions {
        motion_model: MotionModel::ConstantVelocity,
        ..MapperOptions::default()
    };
    let s = &mut o.hypotheses.submap;
    if let Some(k) = args.submap_scans {
        s.scans = k;
    }
    if let Some(m) = args.submap_spacing {
        s.spacing = m;
    }
    if let Some(m) = args.submap_voxel {
        s.voxel = m;
    }
    if let Some(uses) = &args.submap_use {
        (s.refine, s.fitness, s.search, s.hypothesis) = (false, false, false, false);
        for u in uses {
            match u.as_str() {
                "refine" => s.refine = true,
                "fitness" => s.fitness = true,
                "search" => s.search = true,
                "hypothesis" => s.hypothesis = true,
                "none" => {}
                other => bail!(
                    "--submap-use {other:?}: expected refine, fitness, search, hypothesis or none"
                ),
            }
        }
    }
    o.validate().context("--submap-*")?;
    Ok(o)
}

/// A held-out simulated log (`--sim WORLD,TRAJECTORY`) without odometry.
fn held_out(spec: &str, args: &SlamArgs, ex: &dyn Extractor) -> Result<SlamDataset> {
    let Some((w, t)) = spec.split_once(',') else {
        bail!("--sim {spec:?}: expected WORLD.json,TRAJECTORY.json");
    };
    let read = |p: &str| std::fs::read_to_string(p).with_context(|| format!("reading {p:?}"));
    let world = glm_sim::World::from_json(&read(w)?).with_context(|| format!("{w:?}"))?;
    let traj = glm_sim::Trajectory::from_json(&read(t)?).with_context(|| format!("{t:?}"))?;
    let laser = glm_sim::benchmark().laser;
    let sim = glm_sim::simulate(&world, &traj, &laser, args.seed)
        .with_context(|| format!("simulating {spec:?}"))?;
    let take = args.scans.unwrap_or(usize::MAX);
    let mut scans = Vec::new();
    let mut truth = Vec::new();
    for s in sim.scans.iter().take(take) {
        scans.push(glm_eval::scan_from_sim(s, &sim.laser).context("simulated scan")?);
        truth.push(s.pose);
    }
    let name = Path::new(t)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("sim");
    Ok(prepare(
        &format!("sim-{name}"),
        scans,
        truth,
        None,
        ex,
        args.extractor_seed,
    ))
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
    seed: u64,
) -> SlamDataset {
    let pb = bar(scans.len() as u64, &format!("{name}: lines"));
    let d = SlamDataset::prepare_seeded(name, scans, truth, odometry, ex, seed, &|| pb.inc(1));
    pb.finish_and_clear();
    d
}

fn bar(len: u64, msg: &str) -> ProgressBar {
    let pb = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{msg:30} {bar:40} {pos}/{len} {eta}") {
        pb.set_style(style);
    }
    pb.set_message(msg.to_string());
    pb
}

fn simulated(args: &SlamArgs, ex: &dyn Extractor) -> Result<SlamDataset> {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, args.seed)
        .context("simulating the benchmark")?;
    let take = args.scans.unwrap_or(usize::MAX);
    let mut scans = Vec::new();
    let mut truth = Vec::new();
    let mut odom = Vec::new();
    for s in sim.scans.iter().take(take) {
        scans.push(glm_eval::scan_from_sim(s, &sim.laser).context("simulated scan")?);
        truth.push(s.pose);
        odom.push(s.odometry);
    }
    Ok(prepare(
        "benchmark",
        scans,
        truth,
        Some(odom),
        ex,
        args.extractor_seed,
    ))
}

fn carmen(
    path: &Path,
    step: FlaserStep,
    name: &str,
    args: &SlamArgs,
    ex: &dyn Extractor,
) -> Result<SlamDataset> {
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
    Ok(prepare(name, scans, truth, None, ex, args.extractor_seed))
}

/// Runs one matcher over a prepared dataset, with a progress bar.
fn run_one(
    d: &SlamDataset,
    matcher_name: &str,
    args: &SlamArgs,
) -> Result<(SlamRow, Mapper, Vec<SlamPair>)> {
    let pb = bar(
        d.scans.len() as u64,
        &format!("{} {}", d.name, matcher_name),
    );
    let out = run_matcher_with(d, matcher_name, mapper_options(args)?, &|| pb.inc(1))?;
    pb.finish_and_clear();
    Ok(out)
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
    let mut file = match std::fs::read_to_string(path) {
        Ok(t) => ResultsFile::from_json(&t).with_context(|| format!("parsing {path:?}"))?,
        Err(_) => ResultsFile::default(),
    };
    file.put_slam_rows(rows);
    write_atomic(path, &file.to_json()?)?;
    Ok(())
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
        Some(m) => m.iter().map(|n| n.0.to_string()).collect(),
        None => MATCHER_NAMES.iter().map(|s| s.to_string()).collect(),
    };
    // One extractor for every dataset, made before any log is read: a mistyped name
    // is refused (the error lists the registry) rather than replaced by another.
    let ex = extractor(args.extractor.0).context("--extractor")?;
    // Refuse bad --submap-* values before any log is read.
    mapper_options(args)?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {:?}", args.out))?;
    let mut logs: Vec<PathBuf> = Vec::new();
    let mut datasets: Vec<SlamDataset> = Vec::new();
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
    for spec in &args.sim {
        datasets.push(held_out(spec, args, ex.as_ref())?);
    }
    let mut rows = Vec::new();
    let csv = std::cell::RefCell::new(format!("dataset,matcher,{}\n", SlamPair::CSV_HEADER));
    let emit = |d: &SlamDataset, m: &str, rows: &mut Vec<SlamRow>| -> Result<()> {
        let (row, mapper, pairs) = run_one(d, m, args)?;
        if args.pairs.is_some() {
            let mut c = csv.borrow_mut();
            for p in &pairs {
                c.push_str(&format!("{},{},{}\n", d.name, m, p.csv()));
            }
        }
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
    let mut global = Vec::new();
    for d in &datasets {
        for m in &matchers {
            emit(d, m, &mut rows)?;
        }
        if !args.no_loops && d.name == "benchmark" {
            let walls = glm_eval::walls_of(&glm_sim::benchmark().world)?;
            global.push(crate::slam_global::run(d, Some(&walls), &args.out)?);
        }
    }
    for path in &logs {
        let name = log_name(path);
        let d = carmen(path, FlaserStep::Auto, &name, args, ex.as_ref())?;
        let beams = d.scans.first().map(|s| s.0.len()).unwrap_or(0);
        for m in &matchers {
            emit(&d, m, &mut rows)?;
        }
        if !args.no_loops {
            global.push(crate::slam_global::run(&d, None, &args.out)?);
        }
        if !args.no_beam_step && beams % 2 == 0 {
            // Auto is 180°/n for even counts: compare with 180°/(n−1) on the
            // default matcher (its failures would otherwise decide the verdict).
            drop(d);
            let alt = carmen(
                path,
                FlaserStep::FovOverNMinus1,
                &format!("{name} step=180/(n-1)"),
                args,
                ex.as_ref(),
            )?;
            emit(&alt, DEFAULT_MATCHER, &mut rows)?;
        }
    }
    append_results(&args.out.join("results.json"), &rows)?;
    if !global.is_empty() {
        crate::slam_global::write(&args.out, &global)?;
    }
    if let Some(p) = &args.pairs {
        write_atomic(p, &csv.borrow()).with_context(|| format!("writing {p:?}"))?;
    }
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
    crate::slam_global::print(&global);
    Ok(())
}
