//! `glm-eval slam`'s pose-graph part: for each dataset, glm-slam's `GraphSlam` with
//! the default matcher and no odometry, with and without loop closure; ATE after
//! SE(2) alignment, loops, the fused map's lines beside the chain's, and on the
//! simulator the fused lines against the true walls. Writes `slam-global.json`, one
//! `slam-global-<dataset>.svg` per dataset, and a marked section of `report.html`.
use anyhow::{Context, Result};
use glm_eval::LabelledWall;
use glm_eval::report::{replace_marked, write_atomic};
use glm_eval::slam::SlamDataset;
use glm_eval::slam_global::{GlobalRow, global_figure, run_global};
use glm_slam::DEFAULT_MATCHER;
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::Path;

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

/// Runs one dataset; writes its figure.
pub fn run(d: &SlamDataset, walls: Option<&[LabelledWall]>, out: &Path) -> Result<GlobalRow> {
    let pb = ProgressBar::new(d.scans.len() as u64);
    if let Ok(style) = ProgressStyle::with_template("{msg:30} {bar:40} {pos}/{len} {eta}") {
        pb.set_style(style);
    }
    pb.set_message(format!("{} pose graph", d.name));
    let (row, run) = run_global(d, DEFAULT_MATCHER, walls, &|| pb.inc(1))?;
    pb.finish_and_clear();
    let fmt = |a: Option<f64>| a.map_or("—".to_string(), |v| format!("{v:.3} m"));
    let svg = global_figure(
        &run,
        &format!(
            "{} — {} keyframes, {} loops; ATE {} (chain {})",
            row.dataset,
            row.keyframes,
            row.loops_accepted,
            fmt(row.ate_loops_m),
            fmt(row.ate_chain_m)
        ),
    );
    write_atomic(
        &out.join(format!("slam-global-{}.svg", slug(&row.dataset))),
        &svg,
    )?;
    tracing::info!(
        "{}: ATE {} (chain {}), loops {}/{}, {} dense edges, {} lines, {:.2} s",
        row.dataset,
        fmt(row.ate_loops_m),
        fmt(row.ate_chain_m),
        row.loops_accepted,
        row.loops_tried,
        row.dense_edges,
        row.map_lines,
        row.seconds
    );
    Ok(row)
}

fn html_section(rows: &[GlobalRow]) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<h2>Pose graph with loop closure (glm-eval slam)</h2>\n<p>No odometry; ATE after \
         SE(2) alignment against the reference poses. Line map: the fused map on the \
         optimised poses, beside the same fusion on the chain's poses.</p>\n<table>\n<tr>\
         <th>dataset</th><th>scans</th><th>keyframes</th><th>ATE chain</th><th>ATE loops</th>\
         <th>loops accepted / rejected / down-weighted</th><th>map lines (confirmed)</th>\
         <th>chain map lines (confirmed)</th><th>s (+ extraction)</th></tr>"
    );
    let m = |a: Option<f64>| a.map_or("—".to_string(), |v| format!("{v:.3} m"));
    for r in rows {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{} / {} / {}</td>\
             <td>{} ({})</td><td>{} ({})</td><td>{:.2} (+{:.2})</td></tr>",
            glm_io::svg_escape(&r.dataset),
            r.scans,
            r.keyframes,
            m(r.ate_chain_m),
            m(r.ate_loops_m),
            r.loops_accepted,
            r.loops_rejected,
            r.loops_down_weighted,
            r.map_lines,
            r.map_lines_confirmed,
            r.chain_map_lines,
            r.chain_map_lines_confirmed,
            r.seconds,
            r.extract_seconds
        );
    }
    h.push_str("</table>\n");
    for r in rows {
        let _ = writeln!(
            h,
            "<p>{}: joint refinement of poses and map lines: ATE {}, {} landmarks, {} \
             observations ({} down-weighted), {:.2} s.</p>",
            glm_io::svg_escape(&r.dataset),
            m(r.ate_joint_m),
            r.joint_landmarks,
            r.joint_observations.0,
            r.joint_observations.1,
            r.joint_seconds
        );
        for (what, acc) in [
            ("joint lines, SE(2)-aligned", &r.lines_joint),
            ("joint lines, first keyframe's frame", &r.lines_joint_first),
        ] {
            let Some(a) = acc else { continue };
            let _ = writeln!(
                h,
                "<p>{}, {what}: {} of {} lines matched to walls; mean |Δr| {:.2} mm, mean \
                 |Δα| {:.3}°; RMS Δr {:.2} mm (predicted σ {:.2} mm), RMS Δα {:.3}° \
                 (predicted {:.3}°); RMS of Δ/σ̂ {:.2} (r), {:.2} (α).</p>",
                glm_io::svg_escape(&r.dataset),
                a.matched,
                a.confirmed,
                a.mean_abs_dr_mm,
                a.mean_abs_da_deg,
                a.rms_dr_mm,
                a.rms_predicted_dr_mm,
                a.rms_da_deg,
                a.rms_predicted_da_deg,
                a.rms_normalised_dr,
                a.rms_normalised_da
            );
        }
        if let Some(a) = &r.lines {
            let _ = writeln!(
                h,
                "<p>{}: {} of {} confirmed lines matched to walls; mean |Δr| {:.2} mm, mean \
                 |Δα| {:.3}°; RMS Δr {:.2} mm (predicted σ {:.2} mm), RMS Δα {:.3}° \
                 (predicted {:.3}°).</p>",
                glm_io::svg_escape(&r.dataset),
                a.matched,
                a.confirmed,
                a.mean_abs_dr_mm,
                a.mean_abs_da_deg,
                a.rms_dr_mm,
                a.rms_predicted_dr_mm,
                a.rms_da_deg,
                a.rms_predicted_da_deg
            );
        }
        let _ = writeln!(
            h,
            "<figure><img src=\"slam-global-{}.svg\" alt=\"{}\" style=\"max-width:100%\"></figure>",
            slug(&r.dataset),
            glm_io::svg_escape(&r.dataset)
        );
    }
    h
}

/// Writes `slam-global.json` and the `slam-global` section of `report.html`
/// (created when absent; the rest of the page is kept).
pub fn write(out: &Path, rows: &[GlobalRow]) -> Result<()> {
    let json = serde_json::to_string_pretty(rows)?;
    write_atomic(&out.join("slam-global.json"), &(json + "\n"))?;
    let path = out.join("report.html");
    let body = html_section(rows);
    let page = match std::fs::read_to_string(&path) {
        Ok(old) => match replace_marked(&old, "slam-global", &body) {
            Ok(p) => p,
            Err(_) => {
                let block = format!(
                    "<!-- glm-eval:slam-global:begin -->\n{body}<!-- glm-eval:slam-global:end -->\n"
                );
                match old.rfind("</body>") {
                    Some(i) => format!("{}{block}{}", &old[..i], &old[i..]),
                    None => old + &block,
                }
            }
        },
        Err(_) => format!(
            "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>glm-eval slam</title></head><body>\n\
             <!-- glm-eval:slam-global:begin -->\n{body}<!-- glm-eval:slam-global:end -->\n</body></html>\n"
        ),
    };
    write_atomic(&path, &page).with_context(|| format!("writing {path:?}"))?;
    Ok(())
}

/// A plain table for the terminal.
pub fn print(rows: &[GlobalRow]) {
    if rows.is_empty() {
        return;
    }
    println!(
        "\n{:<36} {:>6} {:>6} {:>10} {:>10} {:>14} {:>12} {:>12} {:>8}",
        "dataset (pose graph)",
        "scans",
        "kf",
        "ATE chain",
        "ATE loops",
        "loops a/r/d",
        "map lines",
        "chain lines",
        "s"
    );
    let m = |a: Option<f64>| a.map_or("—".to_string(), |v| format!("{v:.4}"));
    for r in rows {
        println!(
            "{:<36} {:>6} {:>6} {:>10} {:>10} {:>14} {:>12} {:>12} {:>8.2}",
            r.dataset,
            r.scans,
            r.keyframes,
            m(r.ate_chain_m),
            m(r.ate_loops_m),
            format!(
                "{}/{}/{}",
                r.loops_accepted, r.loops_rejected, r.loops_down_weighted
            ),
            format!("{} ({})", r.map_lines, r.map_lines_confirmed),
            format!("{} ({})", r.chain_map_lines, r.chain_map_lines_confirmed),
            r.seconds
        );
        println!(
            "  loops wrong (> 0.2 m or 2°): {}; refused: {:?}",
            r.loops_wrong, r.rejections
        );
        println!(
            "  joint poses + lines: ATE {} m, {} landmarks, {} observations ({} down-weighted), {:.2} s",
            m(r.ate_joint_m),
            r.joint_landmarks,
            r.joint_observations.0,
            r.joint_observations.1,
            r.joint_seconds
        );
        for (what, acc) in [
            ("joint lines vs walls", &r.lines_joint),
            ("  in the first keyframe's frame", &r.lines_joint_first),
        ] {
            let Some(a) = acc else { continue };
            println!(
                "  {what}: {} matched of {}; mean |Δr| {:.2} mm, |Δα| {:.3}°; RMS Δr {:.2} mm (σ̂ {:.2}), Δα {:.3}° (σ̂ {:.3}); RMS Δ/σ̂ {:.2} (r), {:.2} (α)",
                a.matched,
                a.confirmed,
                a.mean_abs_dr_mm,
                a.mean_abs_da_deg,
                a.rms_dr_mm,
                a.rms_predicted_dr_mm,
                a.rms_da_deg,
                a.rms_predicted_da_deg,
                a.rms_normalised_dr,
                a.rms_normalised_da
            );
        }
        if let Some(a) = &r.lines {
            println!(
                "  fused lines vs walls: {} matched of {}; mean |Δr| {:.2} mm, |Δα| {:.3}°; RMS Δr {:.2} mm (σ̂ {:.2}), Δα {:.3}° (σ̂ {:.3})",
                a.matched,
                a.confirmed,
                a.mean_abs_dr_mm,
                a.mean_abs_da_deg,
                a.rms_dr_mm,
                a.rms_predicted_dr_mm,
                a.rms_da_deg,
                a.rms_predicted_da_deg
            );
        }
    }
}
