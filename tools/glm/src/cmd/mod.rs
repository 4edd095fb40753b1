//! One module per subcommand, plus the options every reader shares. A new subcommand
//! is a new file here and one arm in `main.rs`.
use clap::Args;
use glm_io::{FlaserStep, ReadOptions};
use indicatif::{ProgressBar, ProgressStyle};
use values::{AngleUnitArg, ColumnsArg, FormatArg};

/// `writeln!` into a `String` buffer (printed at the end with [`emit`]).
macro_rules! outln {
    ($o:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($arg)*);
    }};
}

pub mod convert;
pub mod extract;
pub mod info;
pub mod map;
pub mod map_graph;
pub mod sink;
pub mod values;

/// What every subcommand gets from the global flags.
pub struct Ctx {
    /// `--quiet`.
    pub quiet: bool,
}

/// Reader options shared by every subcommand that reads a log.
#[derive(Args, Debug, Clone)]
pub struct ReadArgs {
    /// Input format instead of detecting it.
    #[arg(long, value_name = "FORMAT", value_enum, ignore_case = true)]
    pub format: Option<FormatArg>,
    /// LaserScan topic of a ROS 2 bag or MCAP file (default: the only one, or /scan).
    #[arg(long)]
    pub topic: Option<String>,
    /// CARMEN FLASER angular step: auto (fov/(n-1) for odd n, fov/n for even n), n, n-1,
    /// or a step in degrees.
    #[arg(long, value_name = "RULE", default_value = "auto", value_parser = parse_step)]
    pub flaser_step: FlaserStep,
    /// CARMEN FLASER field of view in degrees (first beam at -fov/2).
    #[arg(long, value_name = "DEG", default_value_t = 180.0)]
    pub flaser_fov: f64,
    /// No-return range in metres (CARMEN FLASER, .dat, CSV); readings at or beyond it
    /// are not points.
    #[arg(long, value_name = "M")]
    pub range_max: Option<f64>,
    /// Beams per shot of a .dat file (default: detected from the first shot).
    #[arg(long, value_name = "N")]
    pub dat_beams: Option<usize>,
    /// Unit of CSV angles when the header does not say.
    #[arg(long, value_name = "UNIT", value_enum, default_value_t = AngleUnitArg::Rad)]
    pub angle_unit: AngleUnitArg,
    /// Columns of a header-less CSV.
    #[arg(long, value_name = "COLS", value_enum, default_value_t = ColumnsArg::AngleRange)]
    pub csv_columns: ColumnsArg,
}

/// `--flaser-step` takes a rule name or a number, so it is parsed by hand.
fn parse_step(s: &str) -> Result<FlaserStep, String> {
    match s {
        "auto" => Ok(FlaserStep::Auto),
        "n" => Ok(FlaserStep::FovOverN),
        "n-1" => Ok(FlaserStep::FovOverNMinus1),
        _ => s
            .parse::<f64>()
            .ok()
            .filter(|d| d.is_finite() && *d != 0.0)
            .map(|d| FlaserStep::Radians(d.to_radians()))
            .ok_or_else(|| format!("{s:?} is not auto, n, n-1 or a non-zero step in degrees")),
    }
}

impl ReadArgs {
    /// The glm-io reader options.
    pub fn options(&self) -> anyhow::Result<ReadOptions> {
        let mut o = ReadOptions {
            format: self.format.map(Into::into),
            topic: self.topic.clone(),
            ..Default::default()
        };
        if !(self.flaser_fov.is_finite() && self.flaser_fov > 0.0 && self.flaser_fov <= 360.0) {
            anyhow::bail!("--flaser-fov {} must be in (0, 360]", self.flaser_fov);
        }
        o.carmen.fov = self.flaser_fov.to_radians();
        o.carmen.angle_min = -0.5 * o.carmen.fov;
        o.carmen.step = self.flaser_step;
        if let Some(m) = self.range_max {
            if m.is_nan() || m <= 0.0 {
                anyhow::bail!("--range-max {m} must be positive");
            }
            o.carmen.range_max = Some(m);
            o.dat.range_max = m;
            o.csv.range_max = m;
        }
        o.dat.beams = self.dat_beams;
        o.csv.angle_unit = self.angle_unit.into();
        o.csv.columns = self.csv_columns.into();
        Ok(o)
    }
}

/// Writes `text` to stdout; a closed pipe (`glm info … | head`) is not an error.
pub fn emit(text: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// A progress counter of scans on stderr (hidden with `--quiet` or when stderr is not
/// a terminal).
pub fn progress(ctx: &Ctx, what: &str) -> ProgressBar {
    if ctx.quiet {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    if let Ok(style) = ProgressStyle::with_template(&format!(
        "{{spinner}} {what}: {{pos}} scans ({{per_sec}}, {{elapsed}})"
    )) {
        bar.set_style(style);
    }
    bar
}
