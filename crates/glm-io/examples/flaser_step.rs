//! Which FLASER angular step fits a log's reference trajectory better?
//!
//! For each pair of consecutive scans, the points of the later scan are placed in the
//! world by its reference pose and compared with the earlier scan's points placed by
//! its pose: the point-to-line distance to the nearest earlier point's local line
//! (through it and its beam neighbour). A wrong step bends every scan a little, so
//! the median distance grows. Prints the median (mm) per step rule.
//!
//! `cargo run --release -p glm-io --example flaser_step -- ../shared/data/carmen/intel-corrected.log.gz`
use glm_fit::Point2;
use glm_io::{FlaserStep, LogFormat, ReadOptions, open_log};
use std::path::{Path, PathBuf};

fn world_points(s: &glm_io::LogScan) -> Vec<Point2> {
    let pose = s.pose.unwrap_or_default();
    s.scan.valid_points().map(|(_, p)| pose * p).collect()
}

fn median_residual(path: &Path, step: FlaserStep) -> Result<(f64, usize), glm_io::ReadError> {
    let mut o = ReadOptions {
        format: Some(LogFormat::Carmen),
        ..Default::default()
    };
    o.carmen.step = step;
    let mut prev: Option<Vec<Point2>> = None;
    let mut res = Vec::new();
    for s in open_log(path, &o)? {
        let pts = world_points(&s?);
        if let Some(a) = &prev {
            for p in &pts {
                let (k, d2) = a
                    .iter()
                    .enumerate()
                    .map(|(k, q)| (k, (q - p).norm_squared()))
                    .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
                if d2 > 0.09 || a.len() < 2 {
                    continue;
                }
                let j = if k + 1 < a.len() { k + 1 } else { k - 1 };
                let t = a[j] - a[k];
                if t.norm() < 1e-6 || t.norm() > 0.3 {
                    continue;
                }
                let n = glm_fit::Vector2::new(-t.y, t.x) / t.norm();
                res.push(((p - a[k]).dot(&n)).abs());
            }
        }
        prev = Some(pts);
    }
    res.sort_by(f64::total_cmp);
    Ok((
        res.get(res.len() / 2).copied().unwrap_or(f64::NAN),
        res.len(),
    ))
}

fn main() -> Result<(), glm_io::ReadError> {
    for arg in std::env::args().skip(1) {
        let path = PathBuf::from(&arg);
        for (name, step) in [
            ("fov/n", FlaserStep::FovOverN),
            ("fov/(n-1)", FlaserStep::FovOverNMinus1),
        ] {
            let (m, n) = median_residual(&path, step)?;
            println!(
                "{arg}: step {name:>9}: median point-to-line {:.2} mm over {n} points",
                1000.0 * m
            );
        }
    }
    Ok(())
}
