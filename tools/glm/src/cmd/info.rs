//! `glm info FILE`: format, scans, beams, field of view, time span.
use super::{Ctx, ReadArgs, emit, progress};
use clap::Args;
use std::path::PathBuf;

/// Arguments of `glm info`.
#[derive(Args, Debug)]
pub struct InfoArgs {
    /// The log (file, or ROS 2 bag directory).
    pub file: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
}

#[derive(Default)]
struct Stats {
    scans: usize,
    beams_min: usize,
    beams_max: usize,
    valid: usize,
    readings: usize,
    first_angle: f64,
    last_angle: f64,
    step: f64,
    range_min: f64,
    range_max: f64,
    t_min: Option<f64>,
    t_max: Option<f64>,
    poses: usize,
    odometry: usize,
}

/// Runs `glm info`.
pub fn run(ctx: &Ctx, args: &InfoArgs) -> anyhow::Result<()> {
    let options = args.read.options()?;
    let reader = glm_io::open_log(&args.file, &options)?;
    let format = reader.format();
    let bar = progress(ctx, "reading");
    let mut st = Stats {
        beams_min: usize::MAX,
        ..Default::default()
    };
    for s in reader {
        let s = s?;
        bar.inc(1);
        let n = s.scan.len();
        if st.scans == 0 && n > 0 {
            let g = s.scan.geometry();
            st.first_angle = s.scan.angle(0);
            st.last_angle = s.scan.angle(n - 1);
            st.step = g.angle_increment;
            st.range_min = g.range_min;
            st.range_max = g.range_max;
        }
        st.scans += 1;
        st.beams_min = st.beams_min.min(n);
        st.beams_max = st.beams_max.max(n);
        st.valid += s.scan.num_valid();
        st.readings += n;
        if let Some(t) = s.timestamp.filter(|t| t.is_finite()) {
            st.t_min = Some(st.t_min.map_or(t, |m: f64| m.min(t)));
            st.t_max = Some(st.t_max.map_or(t, |m: f64| m.max(t)));
        }
        st.poses += s.pose.is_some() as usize;
        st.odometry += s.odometry.is_some() as usize;
    }
    bar.finish_and_clear();
    let mut o = String::new();
    outln!(o, "file:          {}", args.file.display());
    outln!(o, "format:        {format}");
    outln!(o, "scans:         {}", st.scans);
    if st.scans == 0 {
        return emit(&o);
    }
    if st.beams_min == st.beams_max {
        outln!(o, "beams:         {}", st.beams_max);
    } else {
        outln!(o, "beams:         {} to {}", st.beams_min, st.beams_max);
    }
    let span = (st.last_angle - st.first_angle).to_degrees();
    outln!(
        o,
        "field of view: {:.2}° to {:.2}° ({:.2}° from first to last beam, step {:.4}°)",
        st.first_angle.to_degrees(),
        st.last_angle.to_degrees(),
        span,
        st.step.to_degrees()
    );
    outln!(o, "range limits:  [{}, {}) m", st.range_min, st.range_max);
    if format == glm_io::LogFormat::Carmen {
        // FLASER records state no limit: say how the no-return range was decided.
        let d = glm_io::carmen_range_decision(&args.file, &options.carmen)?;
        outln!(o, "no-return:     {d}");
    }
    outln!(
        o,
        "valid:         {} of {} readings ({:.1}%)",
        st.valid,
        st.readings,
        100.0 * st.valid as f64 / st.readings.max(1) as f64
    );
    match (st.t_min, st.t_max) {
        (Some(a), Some(b)) => outln!(o, "time span:     {a:.6} to {b:.6} s ({:.3} s)", b - a),
        _ => outln!(o, "time span:     (no timestamps)"),
    }
    outln!(
        o,
        "poses:         {} of {} scans; odometry: {}",
        st.poses,
        st.scans,
        st.odometry
    );
    emit(&o)
}
