//! `glm map` with the pose graph (the default): keyframes, loop closure, the fused
//! line map and the occupancy grid (glm-slam's `GraphSlam`, `FusedLineMap`,
//! `OccupancyGrid`; outputs by glm-io's `GlobalLineMap` and `RosMap`).
use super::map::MapArgs;
use super::{Ctx, progress};
use anyhow::{Context, bail};
use glm_extract::LineMap;
use glm_io::{FoxgloveMcapWriter, GlobalLineMap, GlobalLineRecord, LogScan, RosMap, SvgStyle};
use glm_slam::{
    FusedLineMap, FusedOptions, GraphSlam, GridOptions, LandmarkOptions, OccupancyGrid,
    SlamOptions, refine_with_lines,
};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

#[derive(Serialize)]
struct PoseOut {
    index: usize,
    timestamp: Option<f64>,
    x: f64,
    y: f64,
    theta: f64,
    accepted: bool,
    keyframe: bool,
}

#[derive(Serialize)]
struct TrajectoryOut<'a> {
    source: String,
    matcher: &'a str,
    extractor: &'a str,
    scans: usize,
    failures: usize,
    keyframes: usize,
    loops_accepted: usize,
    loops_rejected: usize,
    loops_down_weighted: usize,
    dense_edges: usize,
    global_lines: usize,
    poses: Vec<PoseOut>,
}

/// The fused map's lines as records of the output files.
fn records(map: &FusedLineMap) -> Vec<GlobalLineRecord> {
    map.lines()
        .iter()
        .map(|l| {
            let c = l.covariance;
            let (a, b) = (l.segment.start(), l.segment.end());
            GlobalLineRecord {
                radius: l.line.r(),
                angle: l.line.alpha(),
                covariance: [c[(1, 1)], c[(1, 0)], c[(0, 1)], c[(0, 0)]],
                start: [a.x, a.y],
                end: [b.x, b.y],
                observations: l.observations,
                n_points: l.support,
                spurious: l.spurious,
            }
        })
        .collect()
}

/// Runs `glm map` with loop closure.
pub fn run(ctx: &Ctx, args: &MapArgs) -> anyhow::Result<()> {
    let t0 = Instant::now();
    let matcher = glm_slam::matcher(&args.matcher)?;
    let method = args.method.as_deref().unwrap_or("wsac-ge");
    let extractor = glm_extract::extractor(method)?;
    let grid_opts = GridOptions {
        resolution: args.grid_resolution,
        ..GridOptions::default()
    };
    grid_opts.validate().context("--grid-resolution")?;
    let reader = glm_io::open_log(&args.file, &args.read.options()?)?;
    let mut slam = GraphSlam::new(matcher, SlamOptions::default())?;
    let mcap_path = args.out.as_ref().filter(|p| super::is_mcap(p));
    // The MCAP gets the optimised poses, known only at the end.
    let mut kept: Vec<(LogScan, LineMap)> = Vec::new();
    let bar = progress(ctx, "mapping");
    let mut steps = Vec::new();
    // Scans are read in bounded batches whose lines are extracted in parallel (each
    // scan draws from its own seeded RNG, so the result does not depend on the
    // batching); registration stays sequential.
    const BATCH: usize = 64;
    let mut reader = reader.into_iter();
    loop {
        let batch = reader
            .by_ref()
            .take(BATCH)
            .collect::<Result<Vec<LogScan>, _>>()?;
        if batch.is_empty() {
            break;
        }
        let maps: Vec<LineMap> = batch
            .par_iter()
            .map(|s| {
                let mut rng = glm_fit::scan_rng(args.seed, extractor.name(), s.index);
                extractor.extract(&s.scan, &mut rng)
            })
            .collect();
        for (s, lines) in batch.into_iter().zip(maps) {
            let odom = if args.no_odometry { None } else { s.odometry };
            let step = slam.add(&s.scan, &lines, odom);
            steps.push((
                s.index,
                s.timestamp,
                step.chain.accepted,
                step.keyframe.is_some(),
            ));
            if mcap_path.is_some() {
                kept.push((s, lines));
            }
            bar.inc(1);
        }
    }
    bar.finish_and_clear();
    if steps.is_empty() {
        bail!("{}: no scans", args.file.display());
    }
    slam.finish().context("optimising the pose graph")?;
    let (keyframe_poses, fused) = if args.joint {
        let lines: Vec<_> = slam.keyframes().map(|(_, _, _, l)| l).collect();
        let r = refine_with_lines(slam.graph(), &lines, &LandmarkOptions::default())
            .context("refining poses and lines jointly")?;
        (r.poses, r.map)
    } else {
        let mut fused = FusedLineMap::new(FusedOptions::default())?;
        for (_, pose, _, lines) in slam.keyframes() {
            fused.add(&pose, lines);
        }
        (slam.graph().poses().to_vec(), fused)
    };
    let trajectory = slam.trajectory_on(&keyframe_poses);
    let doc = GlobalLineMap::new(
        &args.file.display().to_string(),
        slam.summary().keyframes,
        records(&fused),
    );
    if let Some(path) = &args.lines {
        doc.write_json(path)?;
    }
    if let Some(path) = &args.svg {
        let mut fig = doc.svg(&trajectory, &SvgStyle::default())?;
        fig.title(&format!(
            "{} · {} scans · {} keyframes · {} loops · {}",
            args.file.display(),
            trajectory.len(),
            slam.summary().keyframes,
            slam.summary().loops_accepted,
            slam.matcher_name()
        ));
        fig.write(path)?;
    }
    if let Some(path) = &args.grid {
        let views: Vec<_> = slam
            .keyframes()
            .zip(&keyframe_poses)
            .map(|((_, _, scan, _), pose)| (*pose, scan))
            .collect();
        let grid = OccupancyGrid::render(&views, &grid_opts)
            .context("the occupancy grid is empty or too large")?;
        RosMap {
            width: grid.width,
            height: grid.height,
            resolution: grid.resolution,
            origin: grid.origin,
            cells: &grid.cells,
        }
        .write(path)?;
    }
    let summary = slam.summary();
    if let Some(path) = mcap_path {
        let mut w = FoxgloveMcapWriter::create(path)?;
        for ((s, lines), pose) in kept.iter().zip(&trajectory) {
            w.write_scan(s, Some(lines), Some(*pose))?;
        }
        w.write_world_lines(
            fused
                .confirmed()
                .map(|l| (l.segment.start(), l.segment.end())),
        )?;
        w.finish()?;
    } else if let Some(path) = &args.out {
        let poses = steps
            .iter()
            .zip(&trajectory)
            .map(|(&(index, timestamp, accepted, keyframe), p)| PoseOut {
                index,
                timestamp,
                x: p.x(),
                y: p.y(),
                theta: p.theta(),
                accepted,
                keyframe,
            })
            .collect();
        let out = TrajectoryOut {
            source: args.file.display().to_string(),
            matcher: slam.matcher_name(),
            extractor: extractor.name(),
            scans: trajectory.len(),
            failures: slam.failures(),
            keyframes: summary.keyframes,
            loops_accepted: summary.loops_accepted,
            loops_rejected: summary.loops_rejected,
            loops_down_weighted: summary.loops_down_weighted,
            dense_edges: summary.dense_accepted,
            global_lines: fused.lines().len(),
            poses,
        };
        super::write_json_atomic(path, &out)?;
    }
    if !ctx.quiet {
        let spurious = fused.lines().iter().filter(|l| l.spurious).count();
        println!(
            "{} scans, {} keyframes, {} failures; loops: {} accepted, {} rejected, {} down-weighted; {} dense edges; {} map lines ({} spurious); {:.2} s ({})",
            trajectory.len(),
            summary.keyframes,
            slam.failures(),
            summary.loops_accepted,
            summary.loops_rejected,
            summary.loops_down_weighted,
            summary.dense_accepted,
            fused.lines().len(),
            spurious,
            t0.elapsed().as_secs_f64(),
            slam.matcher_name()
        );
    }
    Ok(())
}
