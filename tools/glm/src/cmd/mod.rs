//! One module per subcommand, plus the options every reader shares. A new subcommand
//! is a new file here and one arm in `main.rs`.
use clap::Args;
use glm_io::{FlaserStep, ReadOptions};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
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
            o.dat.range_max = Some(m);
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
    progress_of(ctx, what, None)
}

/// Whether progress is drawn at all (not `--quiet`, stderr a terminal): a caller may
/// then spend a first pass on counting the scans.
pub fn shows_progress(ctx: &Ctx) -> bool {
    use std::io::IsTerminal;
    !ctx.quiet && std::io::stderr().is_terminal()
}

/// A progress bar of `total` scans with the time left, or a counter when the total
/// is unknown.
pub fn progress_of(ctx: &Ctx, what: &str, total: Option<u64>) -> ProgressBar {
    if ctx.quiet {
        return ProgressBar::hidden();
    }
    let (bar, template) = match total {
        Some(n) => (
            ProgressBar::new(n),
            format!("{what}: [{{bar:30}}] {{pos}}/{{len}} scans ({{per_sec}}, {{eta}} left)"),
        ),
        None => (
            ProgressBar::new_spinner(),
            format!("{{spinner}} {what}: {{pos}} scans ({{per_sec}}, {{elapsed}})"),
        ),
    };
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// Whether `path` names an MCAP file (by its extension, any case).
pub fn is_mcap(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}

/// Writes `value` as pretty JSON to `path` atomically (a temporary file renamed at the
/// end, so a failure leaves any earlier file whole).
pub fn write_json_atomic(path: &Path, value: &impl serde::Serialize) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut f = glm_io::AtomicFile::create(path)?;
    let text = serde_json::to_string_pretty(value)?;
    f.write_all(text.as_bytes()).map_err(|e| f.error(e))?;
    f.commit()?;
    Ok(())
}

/// Refuses an output path that writing would destroy: one of the `inputs` (the same
/// file, also through a hard or symbolic link; a file inside an input bag directory),
/// a symbolic link, or anything but a regular file (a directory unless `dir_ok`, a
/// device, a FIFO, a socket). A path that does not exist yet is fine.
pub fn check_output(flag: &str, out: &Path, inputs: &[&Path], dir_ok: bool) -> anyhow::Result<()> {
    let Ok(meta) = std::fs::symlink_metadata(out) else {
        return Ok(());
    };
    let ty = meta.file_type();
    let kind = if ty.is_symlink() {
        Some("a symbolic link (give the path it points to, or another one)")
    } else if ty.is_dir() && !dir_ok {
        Some("a directory")
    } else if !ty.is_file() && !ty.is_dir() {
        Some("not a regular file (a device, FIFO or socket)")
    } else {
        None
    };
    if let Some(kind) = kind {
        anyhow::bail!(
            "{flag} {}: {kind}; glm writes regular files only",
            out.display()
        );
    }
    for input in inputs {
        let mut same = same_file(out, input);
        if !same && input.is_dir() {
            same = std::fs::read_dir(input)
                .is_ok_and(|entries| entries.flatten().any(|e| same_file(out, &e.path())));
        }
        if same {
            anyhow::bail!(
                "{flag} {}: is the input {}; choose another output",
                out.display(),
                input.display()
            );
        }
    }
    Ok(())
}

/// Whether two paths name one file (after following links).
fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        (ma.dev(), ma.ino()) == (mb.dev(), mb.ino())
    }
    #[cfg(not(unix))]
    {
        let _ = (ma, mb);
        matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
    }
}
