//! `glm-eval real`: line quality of every extractor on real logs (every CARMEN log and
//! ROS 2 bag in the data folder, or `--log FILE`): repeatability between consecutive
//! scans in the world frame of the reference poses, explained readings, RMS residual,
//! lines per scan, median segment length, median and max time, and the number of map
//! lines that break an invariant. Rows go to `results.json` under `"real"`
//! (docs/formats.md), a table to real.md and to the `real` section of report.md and
//! report.html, and one figure per log to real-LOG.svg.
use crate::names::ExtractorName;
use anyhow::{Context, Result, bail};
use clap::Args;
use glm_eval::ResultsFile;
use glm_eval::real::{RealAccumulator, RealRow, RepeatOptions, real_table, world_segments};
use glm_eval::report::{replace_marked, write_atomic};
use glm_extract::{Extractor, LineMap, Scan};
use glm_fit::{Pose2, Segment, scan_rng};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `glm-eval real`.
#[derive(Args, Debug)]
pub struct RealArgs {
    /// Output directory (results.json, real.md, real-LOG.svg; report.md and
    /// report.html get their `real` section when present).
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval")]
    out: PathBuf,
    /// A log to evaluate (repeatable); default: every CARMEN log (carmen/*.log[.gz])
    /// and ROS 2 bag (a folder with metadata.yaml) in --data.
    #[arg(long, value_name = "FILE")]
    log: Vec<PathBuf>,
    /// Folder of the shared data.
    #[arg(long, value_name = "DIR", default_value = "../shared/data")]
    data: PathBuf,
    /// Comma-separated registry names (default: every registered extractor).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    methods: Option<Vec<ExtractorName>>,
    /// Only the first N scans of each log.
    #[arg(long, value_name = "N")]
    scans: Option<usize>,
    /// Extractor seed (per scan: scan_rng(seed, method, index)).
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// The scan drawn in each log's figure (default: the middle one).
    #[arg(long, value_name = "K")]
    figure_scan: Option<usize>,
}

/// The logs in the data folder: CARMEN logs, then bags.
pub(crate) fn default_logs(data: &Path) -> Vec<PathBuf> {
    let list = |dir: PathBuf| -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
            .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        v.sort();
        v
    };
    let mut logs: Vec<PathBuf> = list(data.join("carmen"))
        .into_iter()
        .filter(|p| {
            p.file_name()
                .and_then(|s| s.to_str())
                .is_some_and(|s| s.ends_with(".log") || s.ends_with(".log.gz"))
        })
        .collect();
    for d in list(data.to_path_buf()) {
        if d.join("metadata.yaml").is_file() {
            logs.push(d);
        }
    }
    logs
}

pub(crate) fn log_name(path: &Path) -> String {
    let f = path.file_name().and_then(|s| s.to_str()).unwrap_or("log");
    f.trim_end_matches(".gz")
        .trim_end_matches(".log")
        .to_string()
}

/// The scans of a log and their world poses (all of them, or none).
pub(crate) fn read_log(path: &Path, take: usize) -> Result<(Vec<Scan>, Option<Vec<Pose2>>)> {
    let reader = glm_io::open_log(path, &Default::default())
        .with_context(|| format!("opening {}", path.display()))?;
    let mut scans = Vec::new();
    let mut poses = Vec::new();
    for s in reader.take(take) {
        let s = s.with_context(|| format!("reading {}", path.display()))?;
        if let Some(p) = s.pose {
            poses.push(p);
        }
        scans.push(s.scan);
    }
    if scans.is_empty() {
        bail!("{}: no scans", path.display());
    }
    let poses = (poses.len() == scans.len()).then_some(poses);
    Ok((scans, poses))
}

/// One method over one log: the row, and the maps (for the figure).
fn run_method(
    ex: &dyn Extractor,
    log: &str,
    name: &str,
    scans: &[Scan],
    poses: Option<&[Pose2]>,
    seed: u64,
) -> (RealRow, Vec<LineMap>) {
    let mut acc = RealAccumulator::new(RepeatOptions::default());
    let mut maps = Vec::with_capacity(scans.len());
    let mut map = LineMap::new();
    for (k, scan) in scans.iter().enumerate() {
        let mut rng = scan_rng(seed, ex.name(), k);
        let t = Instant::now();
        ex.extract_into(scan, &mut rng, &mut map);
        let us = t.elapsed().as_secs_f64() * 1e6;
        acc.add(scan, &map, poses.map(|p| &p[k]), us, &ex.gates_for(scan));
        maps.push(map.clone());
    }
    (acc.finish(log, name, seed), maps)
}

/// The figure of one log: scan `k`'s points and lines (sensor frame), and the lines of
/// 20 consecutive scans from `k` in the world frame.
fn figure(
    title: &str,
    scans: &[Scan],
    maps: &[LineMap],
    poses: Option<&[Pose2]>,
    k: usize,
) -> String {
    const W: f64 = 480.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"8\" y=\"16\">{}</text>\n",
        2.0 * W + 30.0,
        W + 30.0,
        glm_eval::report::escape(title)
    );
    let panel = |svg: &mut String,
                 x0: f64,
                 caption: &str,
                 pts: &[(f64, f64)],
                 segs: &[(f64, f64, f64, f64)]| {
        let all = pts
            .iter()
            .copied()
            .chain(segs.iter().flat_map(|s| [(s.0, s.1), (s.2, s.3)]));
        let (mut lo, mut hi) = (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for (x, y) in all {
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        if !lo.0.is_finite() {
            return;
        }
        let span = (hi.0 - lo.0).max(hi.1 - lo.1).max(1e-3) * 1.05;
        let s = (W - 20.0) / span;
        let (cx, cy) = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
        let tx = |x: f64| x0 + W / 2.0 + (x - cx) * s;
        let ty = |y: f64| 30.0 + W / 2.0 - (y - cy) * s;
        svg.push_str(&format!(
            "<text x=\"{}\" y=\"{}\">{}</text>\n<rect x=\"{x0}\" y=\"24\" width=\"{W}\" height=\"{W}\" fill=\"none\" stroke=\"#ccc\"/>\n",
            x0 + 4.0,
            W + 26.0,
            glm_eval::report::escape(caption)
        ));
        for &(x, y) in pts {
            svg.push_str(&format!(
                "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"1.2\" fill=\"#888\"/>\n",
                tx(x),
                ty(y)
            ));
        }
        for &(ax, ay, bx, by) in segs {
            svg.push_str(&format!(
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#c00\" stroke-width=\"1.5\"/>\n",
                tx(ax),
                ty(ay),
                tx(bx),
                ty(by)
            ));
        }
    };
    let scan = &scans[k];
    let pts: Vec<(f64, f64)> = scan
        .valid_indices()
        .iter()
        .map(|&i| (scan.x()[i], scan.y()[i]))
        .collect();
    let segs: Vec<_> = maps[k]
        .segments()
        .map(|(a, b)| (a.x, a.y, b.x, b.y))
        .collect();
    panel(
        &mut svg,
        10.0,
        &format!(
            "scan {k}: {} points, {} lines (sensor frame)",
            pts.len(),
            segs.len()
        ),
        &pts,
        &segs,
    );
    if let Some(poses) = poses {
        let end = (k + 20).min(maps.len());
        let world: Vec<Segment> = (k..end)
            .flat_map(|j| world_segments(&maps[j], &poses[j]))
            .collect();
        let segs: Vec<_> = world
            .iter()
            .map(|s| (s.start().x, s.start().y, s.end().x, s.end().y))
            .collect();
        panel(
            &mut svg,
            W + 20.0,
            &format!(
                "lines of scans {k}–{} (world frame, reference poses)",
                end - 1
            ),
            &[],
            &segs,
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Puts `body` between the `real` markers of the report at `path`, adding them before
/// `anchor` (or at the end) the first time. A missing report is left alone.
fn update_report(path: &Path, body: &str, anchor: Option<&str>) -> Result<()> {
    let Ok(doc) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let doc = match replace_marked(&doc, "real", body) {
        Ok(d) => d,
        Err(_) => {
            let block =
                format!("\n<!-- glm-eval:real:begin -->\n{body}<!-- glm-eval:real:end -->\n");
            match anchor.and_then(|a| doc.rfind(a)) {
                Some(at) => format!("{}{block}{}", &doc[..at], &doc[at..]),
                None => format!("{doc}{block}"),
            }
        }
    };
    write_atomic(path, &doc)?;
    Ok(())
}

/// The Markdown section of the `"real"` rows.
pub fn section_markdown(rows: &[RealRow]) -> String {
    format!(
        "## Real logs\n\n{}\nRepeatability: the share of scan i+1's segments of length ≥ 0.3 m that \
         have a segment in scan i (world frame, reference poses) with |Δα| ≤ 2°, the scan-i segment's \
         midpoint within 5 cm of the other's line, and overlapping projections. Explained: supporting points / valid \
         readings. Times: one extraction at a time. Violations: map lines that break an invariant \
         (glm_extract::check_map). Generated by `glm-eval real`.\n",
        real_table(rows).to_markdown()
    )
}

/// `glm-eval real`.
pub fn run(args: &RealArgs) -> Result<()> {
    let names: Vec<&'static str> = match &args.methods {
        Some(m) => m.iter().map(|n| n.0).collect(),
        None => glm_extract::names().to_vec(),
    };
    let extractors = names
        .iter()
        .map(|n| glm_extract::extractor(n).with_context(|| format!("extractor {n}")))
        .collect::<Result<Vec<_>>>()?;
    let logs = if args.log.is_empty() {
        default_logs(&args.data)
    } else {
        args.log.clone()
    };
    if logs.is_empty() {
        bail!(
            "no logs: give --log FILE or a --data folder with carmen/ or a bag ({} has none)",
            args.data.display()
        );
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {:?}", args.out))?;
    let mut rows = Vec::new();
    for path in &logs {
        let name = log_name(path);
        let (scans, poses) = read_log(path, args.scans.unwrap_or(usize::MAX))?;
        let mut fig_maps = None;
        for (ex, n) in extractors.iter().zip(&names) {
            let (row, maps) =
                run_method(ex.as_ref(), &name, n, &scans, poses.as_deref(), args.seed);
            tracing::info!(
                "{name} {n}: repeatability {:?}, explained {:.3}, {} violations",
                row.repeatability,
                row.explained,
                row.violations
            );
            println!(
                "{:<24} {:<20} rep {:>6} expl {:.3} rms {:>5.1} mm  lines {:>5.1}  med {:>5.2} m  {:>6.0} µs (max {:>6.0})  viol {}",
                row.log,
                row.method,
                row.repeatability.map_or("—".into(), |r| format!("{r:.3}")),
                row.explained,
                row.rms_residual_mm,
                row.lines_per_scan,
                row.median_length_m,
                row.median_us,
                row.max_us,
                row.violations
            );
            if *n == "wsac-ge" || fig_maps.is_none() {
                fig_maps = Some((n.to_string(), maps));
            }
            rows.push(row);
        }
        if let Some((method, maps)) = fig_maps {
            let k = args
                .figure_scan
                .unwrap_or(scans.len() / 2)
                .min(scans.len() - 1);
            let svg = figure(
                &format!("{name} — {method}"),
                &scans,
                &maps,
                poses.as_deref(),
                k,
            );
            write_atomic(&args.out.join(format!("real-{name}.svg")), &svg)?;
        }
    }
    let results_path = args.out.join("results.json");
    let mut file = match std::fs::read_to_string(&results_path) {
        Ok(t) => ResultsFile::from_json(&t).with_context(|| format!("parsing {results_path:?}"))?,
        Err(_) => ResultsFile::default(),
    };
    file.put_real_rows(&rows);
    write_atomic(&results_path, &file.to_json()?)?;
    let md = section_markdown(&file.real);
    write_atomic(&args.out.join("real.md"), &md)?;
    update_report(&args.out.join("report.md"), &md, None)?;
    let html = format!(
        "<h2>Real logs</h2>\n{}\n<p>See real.md for the definitions; figures real-LOG.svg.</p>\n",
        real_table(&file.real).to_html()
    );
    update_report(&args.out.join("report.html"), &html, Some("</body>"))?;
    Ok(())
}
