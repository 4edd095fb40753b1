//! `glm map FILE [--matcher glm] [--svg map.svg] [--out trajectory.json|map.mcap]
//! [--lines map.json] [--grid map.pgm] [--no-loops]`: registration of every scan of a
//! log into a trajectory and global maps. By default a pose graph over keyframes with
//! loop closure (glm-slam's `GraphSlam`) and a fused line map with covariances
//! (`FusedLineMap`); `--no-loops` gives the registration chain alone (`Mapper`, SPEC
//! §5). With `--out map.mcap` the scans, their lines, the estimated poses and frames
//! and the global line map go to an MCAP file with Foxglove schemas.
use super::{Ctx, ReadArgs, progress};
use anyhow::bail;
use clap::Args;
use glm_fit::Point2;
use glm_io::{FoxgloveMcapWriter, SvgFigure, SvgStyle};
use glm_slam::{Mapper, MapperOptions, MotionModel};
use serde::Serialize;
use std::path::PathBuf;

/// Arguments of `glm map`.
#[derive(Args, Debug)]
pub struct MapArgs {
    /// The log (file, or ROS 2 bag directory).
    pub file: PathBuf,
    /// Scan matcher: icp, tangent, pca-lorentz, glm, or lines+<any> for large motions
    /// without odometry.
    #[arg(long, default_value = "glm")]
    pub matcher: String,
    /// Line extractor for the GLMs (default wsac-ge).
    #[arg(long, short)]
    pub method: Option<String>,
    /// Ignore the log's odometry (use a constant-velocity guess).
    #[arg(long)]
    pub no_odometry: bool,
    /// Draw the map: points grey, lines black, trajectory orange.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write the trajectory as JSON, or with a .mcap name everything as Foxglove MCAP
    /// (scans, lines, estimated poses and frames, global line map).
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Seed of the random extractors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The registration chain only: no pose graph, no loop closure.
    #[arg(long)]
    pub no_loops: bool,
    /// Refine the keyframe poses and the map lines jointly (the lines as landmarks,
    /// glm-slam's `refine_with_lines`): the trajectory, map and grid written are the
    /// joint solution's. Best where the graph's poses are roughly right (the
    /// simulator: ATE 0.10 → 0.007 m; intel 0.22 → 0.20 m); off by default because on
    /// aces, metres off along corridors, it made the trajectory worse.
    #[arg(long)]
    pub joint: bool,
    /// Write the fused global line map (world frame, covariance, observation
    /// count, spurious flag) as JSON.
    #[arg(long, value_name = "FILE.json")]
    pub lines: Option<PathBuf>,
    /// Write an occupancy grid for ROS map_server: FILE.pgm and FILE.yaml.
    #[arg(long, value_name = "FILE.pgm")]
    pub grid: Option<PathBuf>,
    /// Cell size of the occupancy grid (metres).
    #[arg(long, value_name = "M", default_value_t = 0.05)]
    pub grid_resolution: f64,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Serialize)]
struct PoseOut {
    index: usize,
    timestamp: Option<f64>,
    x: f64,
    y: f64,
    theta: f64,
    accepted: bool,
}

#[derive(Serialize)]
struct TrajectoryOut<'a> {
    source: String,
    matcher: &'a str,
    extractor: &'a str,
    scans: usize,
    failures: usize,
    global_lines: usize,
    poses: Vec<PoseOut>,
}

/// Runs `glm map`.
pub fn run(ctx: &Ctx, args: &MapArgs) -> anyhow::Result<()> {
    for (flag, out) in [
        ("--out", &args.out),
        ("--svg", &args.svg),
        ("--lines", &args.lines),
        ("--grid", &args.grid),
    ] {
        if let Some(out) = out {
            super::check_output(flag, out, &[&args.file], false)?;
        }
    }
    if !args.no_loops {
        return super::map_graph::run(ctx, args);
    }
    if args.lines.is_some() || args.grid.is_some() || args.joint {
        bail!("--lines, --grid and --joint need the pose graph (drop --no-loops)");
    }
    let matcher = glm_slam::matcher(&args.matcher)?;
    let method = args.method.as_deref().unwrap_or("wsac-ge");
    // No fallback: mapping with another extractor than the one asked for would
    // hide a typo (the error lists the registry's names).
    let extractor = glm_extract::extractor(method)?;
    let reader = glm_io::open_log(&args.file, &args.read.options()?)?;
    let opts = MapperOptions {
        motion_model: MotionModel::ConstantVelocity,
        ..MapperOptions::default()
    };
    let mut mapper = Mapper::new(matcher, opts)?;
    let mut mcap = match &args.out {
        Some(p) if super::is_mcap(p) => Some(FoxgloveMcapWriter::create(p)?),
        _ => None,
    };
    let bar = progress(ctx, "mapping");
    let mut poses = Vec::new();
    let mut align_ms = 0.0;
    for s in reader {
        let s = s?;
        let mut rng = glm_fit::scan_rng(args.seed, extractor.name(), s.index);
        let lines = extractor.extract(&s.scan, &mut rng);
        let odom = if args.no_odometry { None } else { s.odometry };
        let step = mapper.add(&s.scan, &lines, odom);
        align_ms += step.align_seconds * 1e3;
        if let Some(w) = mcap.as_mut() {
            w.write_scan(&s, Some(&lines), Some(step.world_from_scan))?;
        }
        poses.push(PoseOut {
            index: s.index,
            timestamp: s.timestamp,
            x: step.world_from_scan.x(),
            y: step.world_from_scan.y(),
            theta: step.world_from_scan.theta(),
            accepted: step.accepted,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    if poses.is_empty() {
        bail!("{}: no scans", args.file.display());
    }
    if let Some(path) = &args.svg {
        let mut fig = SvgFigure::new(SvgStyle::default())?;
        fig.title(&format!(
            "{} · {} scans · {}",
            args.file.display(),
            poses.len(),
            mapper.matcher_name()
        ));
        fig.points(mapper.points().iter().copied(), "#9a9a9a");
        let segs: Vec<(Point2, Point2)> = mapper
            .confirmed_lines()
            .map(|l| (l.segment.start(), l.segment.end()))
            .collect();
        fig.segments(segs, Some("#000000"));
        fig.trajectory(mapper.trajectory(), "#ff7f0e");
        fig.write(path)?;
    }
    if let Some(mut w) = mcap {
        w.write_world_lines(
            mapper
                .confirmed_lines()
                .map(|l| (l.segment.start(), l.segment.end())),
        )?;
        w.finish()?;
    } else if let Some(path) = &args.out {
        let doc = TrajectoryOut {
            source: args.file.display().to_string(),
            matcher: mapper.matcher_name(),
            extractor: extractor.name(),
            scans: poses.len(),
            failures: mapper.failures(),
            global_lines: mapper.lines().len(),
            poses,
        };
        super::write_json_atomic(path, &doc)?;
    }
    if !ctx.quiet {
        let n = mapper.trajectory().len();
        println!(
            "{n} scans, {} failures, {} global lines, {} map points, {:.2} ms per alignment ({})",
            mapper.failures(),
            mapper.lines().len(),
            mapper.points().len(),
            align_ms / (n.saturating_sub(1)).max(1) as f64,
            mapper.matcher_name()
        );
    }
    Ok(())
}
