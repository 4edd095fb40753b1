//! The `glm-sim` command-line tool: simulate the benchmark or any world, and render
//! worlds as SVG (SPEC §3; docs/simulator.md).
//!
//! Every error prints one line on stderr and exits with code 2.
use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use glm_fit::Point2;
use glm_io::{DatFormat, DatShotReader};
use glm_sim::{BENCHMARK_SEED, Laser, Trajectory, Truth, World};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use svg::{SvgOptions, SvgScan};

mod serve;
mod svg;

#[derive(Parser)]
#[command(
    name = "glm-sim",
    version,
    about = "2D robot and laser simulator with ground truth (thesis app. C)"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

/// The output options `benchmark` and `run` share.
#[derive(clap::Args)]
struct SimOutput {
    /// Output directory (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Random seed.
    #[arg(long, default_value_t = BENCHMARK_SEED)]
    seed: u64,
    /// Scan drawn in world.svg (default: the middle scan).
    #[arg(long)]
    scan: Option<usize>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Simulate the embedded benchmark world: writes DIR/scans.dat, DIR/truth.json, DIR/world.svg.
    Benchmark {
        #[command(flatten)]
        output: SimOutput,
    },
    /// Simulate any world and trajectory: writes DIR/scans.dat, DIR/truth.json, DIR/world.svg.
    Run {
        /// World file (JSON: {"walls": [{"label", "x0", "y0", "x1", "y1", "name"?}]}).
        #[arg(long)]
        world: PathBuf,
        /// Trajectory file (JSON: start + path or macro).
        #[arg(long)]
        trajectory: PathBuf,
        /// Laser file (JSON: the laser object of truth.json); default: the thesis laser.
        #[arg(long)]
        laser: Option<PathBuf>,
        #[command(flatten)]
        output: SimOutput,
    },
    /// Render a world (and optionally the trajectory and one scan of a run) as SVG.
    Render {
        /// World file.
        #[arg(long)]
        world: PathBuf,
        /// truth.json of a run: draws its trajectory.
        #[arg(long)]
        truth: Option<PathBuf>,
        /// Draw scan K (0-based) of the run, read from scans.dat beside truth.json.
        #[arg(long, requires = "truth")]
        scan: Option<usize>,
        /// Output SVG file.
        #[arg(long)]
        out: PathBuf,
    },
    /// The graphical editor: a local web server (one page + a JSON API), see docs/simulator.md.
    Serve {
        /// Port (0: any free port; the address is printed on stdout).
        #[arg(long, default_value_t = 8718)]
        port: u16,
        /// Address to bind; keep the default loopback unless you mean to expose it.
        #[arg(long, default_value = "127.0.0.1")]
        bind: std::net::IpAddr,
        /// World file to open in the editor.
        #[arg(long)]
        world: Option<PathBuf>,
        /// Open the page in the desktop's browser.
        #[arg(long)]
        open: bool,
    },
}

fn main() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_writer(std::io::stderr)
        .init();
    // Ctrl-C and SIGTERM: remove the temporary files of the outputs being written.
    let _ = ctrlc::set_handler(|| {
        glm_io::remove_temporary_files();
        eprintln!("glm-sim: interrupted");
        std::process::exit(130);
    });
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            std::process::exit(code);
        }
    };
    if let Err(e) = run(cli) {
        let msg = format!("{e:#}").replace('\n', " ");
        eprintln!("glm-sim: error: {msg}");
        std::process::exit(2);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Cmd::Benchmark { output } => {
            let b = glm_sim::benchmark();
            simulate_to_dir(&b.world, &b.trajectory, &b.laser, &output, "benchmark")
        }
        Cmd::Run {
            world,
            trajectory,
            laser,
            output,
        } => {
            let w = read_json(&world, World::from_json)?;
            let t = read_json(&trajectory, Trajectory::from_json)?;
            let l = match laser {
                Some(p) => read_json(&p, Laser::from_json)?,
                None => Laser::default(),
            };
            simulate_to_dir(&w, &t, &l, &output, "run")
        }
        Cmd::Render {
            world,
            truth,
            scan,
            out,
        } => render(&world, truth.as_deref(), scan, &out),
        Cmd::Serve {
            port,
            bind,
            world,
            open,
        } => serve::serve(serve::ServeOptions {
            addr: std::net::SocketAddr::new(bind, port),
            world: world.map(|p| p.display().to_string()),
            open,
        }),
    }
}

fn read_text(path: &Path) -> Result<String> {
    fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// Reads `path` and parses it with `parse` (a `from_json`); errors name the file.
fn read_json<T, E>(path: &Path, parse: impl FnOnce(&str) -> Result<T, E>) -> Result<T>
where
    E: std::error::Error + Send + Sync + 'static,
{
    let text = read_text(path)?;
    parse(&text).with_context(|| format!("{}", path.display()))
}

/// Writes `bytes` to `path` atomically (temporary file in the same directory, then a
/// rename).
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    glm_io::write_file_atomic(path, bytes)?;
    tracing::info!("wrote {}", path.display());
    Ok(())
}

fn simulate_to_dir(
    world: &World,
    trajectory: &Trajectory,
    laser: &Laser,
    output: &SimOutput,
    what: &str,
) -> Result<()> {
    let (out, seed, scan) = (output.out.as_path(), output.seed, output.scan);
    laser.validate()?;
    fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} scans ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("simulating {what}"));
    let started = Instant::now();
    let mut shown = false;
    let mut rng = glm_fit::rng_from_seed(seed);
    let scans = glm_sim::simulate_with_rng(world, trajectory, laser, &mut rng, |done, total| {
        if !shown && started.elapsed() > Duration::from_secs(1) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    let sim = glm_sim::Simulation {
        seed,
        laser: *laser,
        scans,
    };
    tracing::info!("{} scans simulated", sim.scans.len());

    // All three files or none: each is written to a temporary file, and only when all
    // three are complete are they renamed into place.
    let names = ["scans.dat", "truth.json", "world.svg"];
    for name in names {
        let p = out.join(name);
        if fs::symlink_metadata(&p).is_ok_and(|m| !m.is_file()) {
            bail!("{}: exists and is not a regular file", p.display());
        }
    }
    let mut files = names
        .iter()
        .map(|n| glm_io::AtomicFile::create(&out.join(n)))
        .collect::<Result<Vec<_>, _>>()?;
    let format = DatFormat::default();
    for s in &sim.scans {
        glm_io::write_dat_shot(&mut files[0], &s.pose, &s.angles, &s.ranges, &format)?;
    }
    let truth = Truth::new(world, &sim);
    std::io::Write::write_all(&mut files[1], truth.to_json().as_bytes())
        .with_context(|| out.join(names[1]).display().to_string())?;

    let k = scan.unwrap_or(sim.scans.len() / 2);
    let svg_scan = match sim.scans.get(k) {
        Some(s) => Some(scan_points(&s.pose, &s.angles, &s.ranges, laser.max_range)),
        None if scan.is_some() => bail!("--scan {k}: the run has {} scans", sim.scans.len()),
        None => None,
    };
    let path: Vec<_> = sim.scans.iter().map(|s| s.pose).collect();
    let options = SvgOptions {
        title: format!(
            "glm-sim {what}, seed {seed}: {} scans, scan {k} shown",
            sim.scans.len()
        ),
        ..SvgOptions::default()
    };
    let svg = svg::render_svg(world, &path, svg_scan.as_ref(), &options);
    std::io::Write::write_all(&mut files[2], svg.as_bytes())
        .with_context(|| out.join(names[2]).display().to_string())?;
    for f in files {
        f.commit()?;
    }
    println!(
        "glm-sim: wrote {} scans (seed {seed}) to {}: {}",
        sim.scans.len(),
        out.display(),
        names.join(", ")
    );
    Ok(())
}

fn scan_points(pose: &glm_fit::Pose2, angles: &[f64], ranges: &[f64], max_range: f64) -> SvgScan {
    let points = angles
        .iter()
        .zip(ranges)
        .filter(|(_, r)| **r < max_range)
        .map(|(a, r)| pose * &Point2::new(r * a.cos(), r * a.sin()))
        .collect();
    SvgScan {
        pose: *pose,
        points,
    }
}

fn render(world: &Path, truth: Option<&Path>, scan: Option<usize>, out: &Path) -> Result<()> {
    let w = read_json(world, World::from_json)?;
    let mut path = Vec::new();
    let mut svg_scan = None;
    let mut title = format!("{}", world.display());
    if let Some(tp) = truth {
        let t = read_json(tp, Truth::from_json)?;
        t.laser
            .validate()
            .with_context(|| format!("{}", tp.display()))?;
        path = t.scans.iter().map(|s| s.pose.pose()).collect();
        title = format!("{title}: {} scans, seed {}", t.scans.len(), t.seed);
        if let Some(k) = scan {
            if k >= t.scans.len() {
                bail!("--scan {k}: {} has {} scans", tp.display(), t.scans.len());
            }
            let dat_path = tp.with_file_name("scans.dat");
            let file = fs::File::open(&dat_path)
                .with_context(|| format!("cannot read {}", dat_path.display()))?;
            let reader = DatShotReader::new(std::io::BufReader::new(file), t.laser.beam_count())?;
            let mut found = None;
            for (i, shot) in reader.enumerate() {
                let shot = shot.with_context(|| format!("{}", dat_path.display()))?;
                if i == k {
                    found = Some(shot);
                    break;
                }
            }
            let shot = found.with_context(|| {
                format!("{} has fewer than {} shots", dat_path.display(), k + 1)
            })?;
            // Draw from the true pose of truth.json (full precision).
            svg_scan = Some(scan_points(
                &t.scans[k].pose.pose(),
                &shot.angles,
                &shot.ranges,
                t.laser.max_range,
            ));
            title = format!("{title}, scan {k} shown");
        }
    }
    let options = SvgOptions {
        title,
        ..SvgOptions::default()
    };
    let svg = svg::render_svg(&w, &path, svg_scan.as_ref(), &options);
    write_atomic(out, svg.as_bytes())
}
