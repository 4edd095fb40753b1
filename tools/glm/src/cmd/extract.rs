//! `glm extract FILE [--method M] [--scan K | --all] [--out lines.json|lines.csv|lines.mcap|bag/]
//! [--svg fig.svg] [--seed N]`.
//!
//! Scan `k` is extracted with the generator `glm_fit::scan_rng(N, method, k)` (the one
//! glm-eval uses), so a scan gives the same map alone (`--scan k`) or within `--all`,
//! serial or parallel.
use super::sink::LinesOut;
use super::values::LineMapFormatArg;
use super::{Ctx, ReadArgs, emit};
use anyhow::bail;
use clap::Args;
use glm_extract::{Extractor, LineMap};
use glm_fit::{Point2, Pose2, scan_rng};
use glm_io::{LogScan, SvgFigure, SvgStyle, map_svg, scan_svg};
use rayon::prelude::*;
use std::path::PathBuf;

/// Arguments of `glm extract`.
#[derive(Args, Debug)]
pub struct ExtractArgs {
    /// The log (file, or ROS 2 bag directory).
    #[arg(required_unless_present = "list")]
    pub file: Option<PathBuf>,
    /// Extractor name (see --list); default wsac-ge.
    #[arg(long, short)]
    pub method: Option<String>,
    /// Extract scan K (0-based); the default is scan 0.
    #[arg(long, value_name = "K", conflicts_with = "all")]
    pub scan: Option<usize>,
    /// Extract every scan.
    #[arg(long)]
    pub all: bool,
    /// Write the line maps here: .json or .csv (tables of lines), .mcap (Foxglove:
    /// scans, lines, poses, frames), a directory `DIR/` (ROS 2 bag: LaserScan on
    /// /scan, MarkerArray LINE_LIST on /lines), or as --out-format says.
    #[arg(long, short, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Output format when the --out name does not say it (json, csv, mcap, rosbag2).
    #[arg(long, value_name = "FMT", value_enum, ignore_case = true)]
    pub out_format: Option<LineMapFormatArg>,
    /// Draw an SVG: the scan in the sensor frame, or with --all the map in the world
    /// frame (needs poses in the log).
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Seed of the random extractors.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// List the extractor names and exit.
    #[arg(long)]
    pub list: bool,
    #[command(flatten)]
    pub read: ReadArgs,
}

fn default_method() -> &'static str {
    let names = glm_extract::names();
    names
        .iter()
        .copied()
        .find(|n| *n == "wsac-ge")
        .unwrap_or(names.first().copied().unwrap_or("iepf"))
}

fn extract_one(e: &dyn Extractor, s: &LogScan, seed: u64) -> LineMap {
    let mut rng = scan_rng(seed, e.name(), s.index);
    e.extract(&s.scan, &mut rng)
}

const BATCH: usize = 64;
/// Points drawn in a map SVG at most (scans are thinned evenly beyond this).
const MAP_SVG_POINTS: usize = 60_000;

/// Runs `glm extract`.
pub fn run(ctx: &Ctx, args: &ExtractArgs) -> anyhow::Result<()> {
    if args.list {
        let mut o = String::new();
        for n in glm_extract::names() {
            outln!(o, "{n}");
        }
        return emit(&o);
    }
    let Some(file) = args.file.as_ref() else {
        bail!("no input file");
    };
    let method = args.method.as_deref().unwrap_or_else(|| default_method());
    let extractor = glm_extract::extractor(method)?;
    let source = file.display().to_string();
    if let Some(out) = &args.out {
        let bag = args.out_format.or_else(|| LineMapFormatArg::from_path(out))
            == Some(LineMapFormatArg::Rosbag2);
        super::check_output("--out", out, &[file], bag)?;
    }
    if let Some(svg) = &args.svg {
        let mut inputs = vec![file.as_path()];
        inputs.extend(args.out.as_deref());
        super::check_output("--svg", svg, &inputs, false)?;
    }
    let mut writer = match &args.out {
        Some(p) => Some(LinesOut::create(
            p,
            args.out_format,
            extractor.name(),
            &source,
        )?),
        None => None,
    };
    let reader = glm_io::open_log(file, &args.read.options()?)?;
    tracing::info!(format = %reader.format(), method, seed = args.seed, "extracting");

    if !args.all {
        let k = args.scan.unwrap_or(0);
        let mut seen = 0;
        let mut found = None;
        for s in reader {
            let s = s?;
            seen += 1;
            if s.index == k {
                found = Some(s);
                break;
            }
        }
        let Some(s) = found else {
            bail!(
                "{}: scan {k} out of range: the log has {seen} scans",
                file.display()
            );
        };
        let map = extract_one(extractor.as_ref(), &s, args.seed);
        if let Some(w) = writer.as_mut() {
            w.write(&s, &map)?;
        }
        if let Some(svg) = &args.svg {
            let mut fig = scan_svg(&s.scan, &map, &SvgStyle::default())?;
            fig.title(&format!(
                "{} · scan {k} · {}: {} lines, {} unassociated points",
                file_name(file),
                extractor.name(),
                map.len(),
                map.unassociated().len()
            ));
            fig.write(svg)?;
        }
        if let Some(w) = writer {
            w.finish()?;
        }
        if !ctx.quiet {
            let mut o = String::new();
            print_scan(&mut o, &s, &map, extractor.name());
            return emit(&o);
        }
        return Ok(());
    }

    // --all: batches read in order, extracted in parallel, written in order. When the
    // bar shows, a first pass counts the scans (reading is cheap next to extracting).
    let total = super::shows_progress(ctx).then(|| {
        glm_io::open_log(file, &args.read.options().unwrap_or_default())
            .map(|r| r.take_while(Result::is_ok).count() as u64)
            .ok()
    });
    let bar = super::progress_of(ctx, "extracting", total.flatten());
    let mut batch: Vec<LogScan> = Vec::with_capacity(BATCH);
    let mut reader = reader.peekable();
    let (mut scans, mut lines) = (0usize, 0usize);
    let mut figure = args.svg.as_ref().map(|_| MapFigure::default());
    loop {
        batch.clear();
        while batch.len() < BATCH {
            match reader.next() {
                Some(s) => batch.push(s?),
                None => break,
            }
        }
        if batch.is_empty() {
            break;
        }
        let maps: Vec<LineMap> = batch
            .par_iter()
            .map(|s| extract_one(extractor.as_ref(), s, args.seed))
            .collect();
        for (s, map) in batch.iter().zip(&maps) {
            if let Some(w) = writer.as_mut() {
                w.write(s, map)?;
            }
            if let Some(f) = figure.as_mut() {
                f.add(s, map);
            }
            lines += map.len();
        }
        scans += batch.len();
        bar.inc(batch.len() as u64);
    }
    bar.finish_and_clear();
    if let (Some(path), Some(f)) = (&args.svg, figure) {
        if f.trajectory.is_empty() {
            bail!(
                "{}: --svg with --all draws the map in the world frame and needs poses, which this log lacks",
                file.display()
            );
        }
        let mut fig = f.into_svg(scans)?;
        fig.title(&format!(
            "{} · {} scans · {}: {lines} lines",
            file_name(file),
            scans,
            extractor.name()
        ));
        fig.write(path)?;
    }
    if let Some(w) = writer {
        w.finish()?;
    }
    if !ctx.quiet {
        let mut o = String::new();
        outln!(
            o,
            "{scans} scans, {lines} lines ({}, seed {}){}",
            extractor.name(),
            args.seed,
            written(&[args.out.as_deref(), args.svg.as_deref()])
        );
        return emit(&o);
    }
    Ok(())
}

/// " → a, b" naming the files written, or nothing.
fn written(paths: &[Option<&std::path::Path>]) -> String {
    let names: Vec<String> = paths
        .iter()
        .flatten()
        .map(|p| p.display().to_string())
        .collect();
    if names.is_empty() {
        String::new()
    } else {
        format!(" → {}", names.join(", "))
    }
}

fn file_name(p: &std::path::Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.display().to_string())
}

fn print_scan(o: &mut String, s: &LogScan, map: &LineMap, method: &str) {
    outln!(
        o,
        "scan {}: {} valid readings, {} lines, {} unassociated points ({method})",
        s.index,
        s.scan.num_valid(),
        map.len(),
        map.unassociated().len()
    );
    outln!(
        o,
        "{:>4} {:>10} {:>10} {:>8} {:>8} {:>8} {:>8} {:>6}",
        "line",
        "radius_m",
        "angle_deg",
        "start_x",
        "start_y",
        "end_x",
        "end_y",
        "points"
    );
    for (k, l) in map.lines().iter().enumerate() {
        let (a, b) = (l.segment.start(), l.segment.end());
        outln!(
            o,
            "{k:>4} {:>10.4} {:>10.3} {:>8.3} {:>8.3} {:>8.3} {:>8.3} {:>6}",
            l.line.r(),
            l.line.alpha().to_degrees(),
            a.x,
            a.y,
            b.x,
            b.y,
            l.n_points()
        );
    }
}

/// World-frame material of a map figure, gathered scan by scan.
#[derive(Default)]
struct MapFigure {
    segments: Vec<(Point2, Point2)>,
    scan_points: Vec<Vec<Point2>>,
    trajectory: Vec<Pose2>,
}

impl MapFigure {
    fn add(&mut self, s: &LogScan, map: &LineMap) {
        let Some(world_from_sensor) = s.pose else {
            return;
        };
        self.trajectory.push(world_from_sensor);
        self.segments.extend(
            map.segments()
                .map(|(a, b)| (world_from_sensor * a, world_from_sensor * b)),
        );
        // Keep every 4th valid point per scan; thinned again at the end if needed.
        self.scan_points.push(
            s.scan
                .valid_points()
                .step_by(4)
                .map(|(_, p)| world_from_sensor * p)
                .collect(),
        );
    }

    fn into_svg(self, _scans: usize) -> Result<SvgFigure, glm_io::OptionError> {
        let total: usize = self.scan_points.iter().map(Vec::len).sum();
        let stride = total.div_ceil(MAP_SVG_POINTS).max(1);
        let points: Vec<Point2> = self
            .scan_points
            .iter()
            .step_by(stride)
            .flatten()
            .copied()
            .collect();
        map_svg(
            &points,
            &self.segments,
            &self.trajectory,
            &SvgStyle::default(),
        )
    }
}
