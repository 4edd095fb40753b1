//! The `glm-eval` command-line tool: the extraction benchmark of thesis §5.1.1
//! (SPEC §4). With no subcommand it simulates the embedded benchmark world, runs every
//! registered extractor over its scans, scores them against ground truth, prints
//! tables 5.3, 5.4 and 3.1 beside the thesis's and writes results.json, report.md,
//! report.html and SVG figures.
use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};
use glm_eval::report::{self, Figure, RunInfo, write_atomic};
use glm_eval::{Dataset, MethodRun, Results, dataset_from_simulation, extract_case, run_method};
use glm_extract::Extractor;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::time::Instant;

mod names;
mod real;
mod repeat;
mod sensor;
mod slam;
mod slam_global;
mod tune;

/// Seeds of the default run.
const DEFAULT_SEEDS: usize = 5;

/// The first `n` reported seeds: the benchmark seed and the ones after it.
fn default_seeds(n: usize) -> Vec<u64> {
    (0..n as u64).map(|k| glm_sim::BENCHMARK_SEED + k).collect()
}

/// How the README runs this tool (the package is `glm-eval-cli`; the library keeps
/// the name `glm-eval`).
const MAIN_COMMAND: &str = "cargo run --release --bin glm-eval";

/// The worker pool of a run: `threads` workers (default: every core), at least one.
fn thread_pool(threads: Option<usize>) -> Result<(usize, rayon::ThreadPool)> {
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("building the thread pool")?;
    Ok((threads, pool))
}

#[derive(Parser, Debug)]
#[command(
    name = "glm-eval",
    version,
    about = "Score line extractors against simulator ground truth (thesis tables 5.3, 5.4, 3.1)",
    long_about = "With no subcommand: simulate the benchmark world (or --world/--trajectory), \
                  run every registered extractor, score them against ground truth and print \
                  the thesis's tables beside ours; results go to --out (target/glm-eval).",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    bench: BenchArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The extraction benchmark (the same as giving no subcommand).
    Bench(BenchArgs),
    /// The tuning protocol (SPEC §4 "Fair comparison"): a grid over each method's two
    /// main parameters on the tuning seeds; writes fixtures/tuned.json and tune.md.
    Tune(tune::TuneArgs),
    /// Scan matching and global map building (SPEC §5).
    Slam(slam::SlamArgs),
    /// Line quality on real logs: repeatability, explained readings, residuals, time
    /// and invariant violations of every extractor (rows under "real" in results.json).
    Real(real::RealArgs),
    /// The protocol that picks WSAC/WSAC-GE's default sensor model on tuning data of
    /// the simulator and the public logs; writes sensor.md and sensor.json.
    Sensor(sensor::SensorArgs),
    /// Why WSAC's and WSAC-GE's segments do not repeat on real logs (causes per
    /// unrepeated segment), and a sweep of their reporting gates; writes repeat.md
    /// and repeat.json.
    Repeat(repeat::RepeatArgs),
}

#[derive(Args, Debug, Clone)]
struct BenchArgs {
    /// Output directory for results.json, report.md, report.html and figures.
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval")]
    out: PathBuf,
    /// Run this one seed (simulation and per-scan extractor RNGs) instead of the
    /// default seeds.
    #[arg(long, value_name = "N", conflicts_with = "seeds")]
    seed: Option<u64>,
    /// Number of seeds, from the benchmark seed 7 on (7, 8, …); tables 5.4 and 3.1
    /// give the mean ± sd over them, table 5.3 and the figures are of the first.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SEEDS)]
    seeds: usize,
    /// Score only the first N scans.
    #[arg(long, value_name = "N")]
    scans: Option<usize>,
    /// Comma-separated registry names (default: every registered extractor).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    methods: Option<Vec<names::ExtractorName>>,
    /// World file (glm-sim JSON) instead of the embedded benchmark world.
    #[arg(long, value_name = "W.json", requires = "trajectory")]
    world: Option<PathBuf>,
    /// Trajectory file (glm-sim JSON); needs --world.
    #[arg(long, value_name = "T.json", requires = "world")]
    trajectory: Option<PathBuf>,
    /// Laser file (glm-sim JSON, the `laser` object of truth.json); default: the
    /// thesis laser.
    #[arg(long, value_name = "L.json")]
    laser: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// Print results.json to stdout and nothing else.
    #[arg(long)]
    json: bool,
    /// A tuned.json from `glm-eval tune` whose values the methods run with (default:
    /// fixtures/tuned.json as built into this binary).
    #[arg(long, value_name = "FILE", conflicts_with = "untuned")]
    tuned: Option<PathBuf>,
    /// Run every method with its registry defaults instead of the tuned values.
    #[arg(long)]
    untuned: bool,
    /// Also write the Markdown report to this file, with the figures next to it in
    /// `figures/` (e.g. docs/results.md).
    #[arg(long, value_name = "FILE")]
    results_md: Option<PathBuf>,
    /// Regenerate the ablation table of this Markdown page (e.g. docs/algorithms.md)
    /// between its lines `<!-- glm-eval:ablation:begin -->` and
    /// `<!-- glm-eval:ablation:end -->`; the rest of the page is kept as it is.
    #[arg(long, value_name = "FILE")]
    algorithms_md: Option<PathBuf>,
}

fn main() {
    let cli = Cli::parse();
    let bench = match cli.command {
        None => cli.bench,
        Some(Command::Bench(a)) => a,
        Some(Command::Slam(a)) => {
            init_logs(false);
            if let Err(e) = slam::run(&a) {
                eprintln!("glm-eval: error: {}", one_line(&e));
                std::process::exit(2);
            }
            return;
        }
        Some(Command::Real(a)) => {
            init_logs(false);
            if let Err(e) = real::run(&a) {
                eprintln!("glm-eval: error: {e:#}");
                std::process::exit(2);
            }
            return;
        }
        Some(Command::Repeat(a)) => {
            init_logs(false);
            match repeat::run(&a) {
                Ok(md) => println!("{md}"),
                Err(e) => {
                    eprintln!("glm-eval: error: {e:#}");
                    std::process::exit(2);
                }
            }
            return;
        }
        Some(Command::Sensor(a)) => {
            init_logs(false);
            match sensor::run(&a) {
                Ok(md) => println!("{md}"),
                Err(e) => {
                    eprintln!("glm-eval: error: {e:#}");
                    std::process::exit(2);
                }
            }
            return;
        }
        Some(Command::Tune(a)) => {
            init_logs(false);
            match tune::run(&a) {
                Ok(md) => {
                    println!("{md}");
                    return;
                }
                Err(e) => {
                    eprintln!("glm-eval: error: {}", one_line(&e));
                    std::process::exit(2);
                }
            }
        }
    };
    init_logs(bench.json);
    if let Err(e) = run_bench(&bench) {
        eprintln!("glm-eval: error: {}", one_line(&e));
        std::process::exit(2);
    }
}

fn init_logs(quiet: bool) {
    let filter = if quiet { "warn" } else { "info" };
    tracing_subscriber::fmt()
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_writer(std::io::stderr)
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(filter)),
        )
        .with_target(false)
        .init();
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}

/// The world, trajectory, laser and the world's name for results.json.
fn load_world(
    a: &BenchArgs,
) -> Result<(glm_sim::World, glm_sim::Trajectory, glm_sim::Laser, String)> {
    let laser = match &a.laser {
        Some(p) => glm_sim::Laser::from_json(&read(p)?)
            .with_context(|| format!("laser file {}", p.display()))?,
        None => glm_sim::Laser::default(),
    };
    match (&a.world, &a.trajectory) {
        (Some(w), Some(t)) => {
            let world = glm_sim::World::from_json(&read(w)?)
                .with_context(|| format!("world file {}", w.display()))?;
            let traj = glm_sim::Trajectory::from_json(&read(t)?)
                .with_context(|| format!("trajectory file {}", t.display()))?;
            Ok((world, traj, laser, w.display().to_string()))
        }
        (None, None) => {
            let b = glm_sim::benchmark();
            let laser = if a.laser.is_some() { laser } else { b.laser };
            Ok((b.world, b.trajectory, laser, "benchmark".into()))
        }
        _ => bail!("--world and --trajectory go together"),
    }
}

/// Checks `--out` before any work: a directory (made if missing), not a file.
fn check_out_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!(
            "--out {}: not a directory (glm-eval writes results.json, report.md, report.html and figures into it)",
            dir.display()
        );
    }
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))
}

/// An error and its causes on one line, each cause once (a message that already
/// spells out its cause, as `thiserror`'s `{0}` does, is not followed by it again).
fn one_line(e: &anyhow::Error) -> String {
    let mut msg = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !msg.contains(&c) {
            msg.push_str(": ");
            msg.push_str(&c);
        }
    }
    msg.replace('\n', " ")
}

/// The tuned values the run uses: `--tuned FILE`, else the built-in
/// fixtures/tuned.json; `None` with `--untuned` (or an empty built-in file).
fn tuned_file(a: &BenchArgs) -> Result<Option<(glm_eval::TunedFile, String)>> {
    if a.untuned {
        return Ok(None);
    }
    let (text, from) = match &a.tuned {
        Some(p) => (read(p)?, p.display().to_string()),
        None => (
            glm_eval::TUNED_JSON.to_string(),
            "fixtures/tuned.json".to_string(),
        ),
    };
    let f = glm_eval::TunedFile::from_json(&text).with_context(|| format!("reading {from}"))?;
    Ok((!f.methods.is_empty()).then_some((f, from)))
}

/// One seed of the run: its dataset, results, per-method runs and short walls.
struct SeedRun {
    data: Dataset,
    results: Results,
    runs: Vec<MethodRun>,
}

fn run_bench(a: &BenchArgs) -> Result<()> {
    check_out_dir(&a.out)?;
    let t_start = Instant::now();
    let load_at_start = load_average();
    let say = |s: &str| {
        if a.json {
            eprintln!("{s}");
        } else {
            println!("{s}");
        }
    };
    let (world, trajectory, laser, world_name) = load_world(a)?;
    let seeds = match a.seed {
        Some(s) => vec![s],
        None => default_seeds(a.seeds),
    };
    if seeds.is_empty() {
        bail!("--seeds 0: no seed to run");
    }
    let names: Vec<String> = match &a.methods {
        Some(m) => m.iter().map(|n| n.0.to_string()).collect(),
        // Every registered extractor, in the registry's order: the methods of thesis
        // tables 3.1 and 5.4 (the order of issue 6), then the WSAC-GE ablations.
        None => glm_extract::names().iter().map(|n| n.to_string()).collect(),
    };
    if names.is_empty() {
        bail!("no method to run");
    }
    let mut extractors: Vec<Box<dyn Extractor>> = names
        .iter()
        .map(|n| glm_extract::extractor(n).map_err(anyhow::Error::from))
        .collect::<Result<_>>()?;
    let tuned = tuned_file(a)?;
    if let Some((t, from)) = &tuned {
        if let Some(s) = seeds.iter().find(|s| t.tuning_seeds.contains(s)) {
            bail!("seed {s} is a tuning seed of {from}; report other seeds");
        }
        for (k, n) in names.iter().enumerate() {
            if let Some(m) = t.method(n) {
                extractors[k] =
                    glm_eval::tuned_extractor(m).with_context(|| format!("{from}: method {n}"))?;
            }
        }
    }
    let (threads, pool) = thread_pool(a.threads)?;
    say(&format!(
        "glm-eval: world {world_name}, seed(s) {seeds:?}, {} method(s), {} values, {threads} thread(s)",
        extractors.len(),
        match &tuned {
            Some((_, from)) => format!("tuned ({from})"),
            None => "default".to_string(),
        }
    ));
    let mut seed_runs: Vec<SeedRun> = Vec::with_capacity(seeds.len());
    let mut short = Vec::new();
    let bar = if a.json {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    for &seed in &seeds {
        let sim = glm_sim::simulate(&world, &trajectory, &laser, seed)
            .with_context(|| format!("simulation, seed {seed}"))?;
        let mut data = dataset_from_simulation(
            &world_name,
            &world,
            &sim,
            Default::default(),
            Default::default(),
        )
        .context("building the dataset")?;
        if let Some(n) = a.scans {
            data.truncate(n);
        }
        bar.inc_length((data.cases().len() * extractors.len()) as u64);
        let mut runs: Vec<MethodRun> = Vec::with_capacity(extractors.len());
        for e in &extractors {
            bar.set_message(format!("seed {seed}: {}", e.name()));
            let t0 = Instant::now();
            let run = pool.install(|| run_method(e.as_ref(), &data, seed, &|| bar.inc(1)));
            tracing::debug!(
                "seed {seed}, {}: {:.2} s, {} lines, assertiveness {:.3}",
                e.name(),
                t0.elapsed().as_secs_f64(),
                run.result.lines_total,
                run.result.assertiveness
            );
            if !run.panicked.is_empty() {
                tracing::warn!(
                    "{} panicked on {} scan(s) of seed {seed} (first: {}); they count as empty maps",
                    e.name(),
                    run.panicked.len(),
                    run.panicked[0]
                );
            }
            runs.push(run);
        }
        glm_eval::add_short_walls(&mut short, glm_eval::short_walls(&data, &runs));
        let results = Results {
            seed,
            scans: data.cases().len(),
            world: world_name.clone(),
            methods: runs.iter().map(|r| r.result.clone()).collect(),
        };
        seed_runs.push(SeedRun {
            data,
            results,
            runs,
        });
    }
    bar.finish_and_clear();
    let all: Vec<Results> = seed_runs.iter().map(|r| r.results.clone()).collect();
    let over = glm_eval::OverSeeds::from_results(&all, short);
    let first = &seed_runs[0];
    let results = first.results.clone();
    let figures = make_figures(&first.data, &results, &first.runs, &extractors, seeds[0]);
    let mut info = RunInfo {
        command: if a.untuned || a.tuned.is_some() {
            command_line()
        } else {
            format!("{MAIN_COMMAND} -- tune` then `{}", command_line())
        },
        threads,
        run_seconds: 0.0,
        machine: machine_note(&load_at_start),
        sections: Vec::new(),
        over_seeds: Some(over.clone()),
    };
    let panics: String = seed_runs
        .iter()
        .flat_map(|s| s.runs.iter().map(move |r| (s.results.seed, r)))
        .filter(|(_, r)| !r.panicked.is_empty())
        .map(|(seed, r)| {
            format!(
                "- `{}` panicked on {} scan(s) of seed {seed}: {:?} (scored as empty maps)\n",
                r.result.name,
                r.panicked.len(),
                r.panicked
            )
        })
        .collect();
    if !panics.is_empty() {
        info.sections.push(("Extractor failures".into(), panics));
    }
    match &tuned {
        Some((t, _)) => info.sections.push((
            "Tuned parameters (SPEC §4 \"Fair comparison\")".into(),
            format!(
                "Every method ran with these values (the rest of its options as listed \
                 below); the protocol and each method's parameters are described in \
                 glm-eval's `tuning` module. Made by `{MAIN_COMMAND} -- tune`.\n\n{}",
                t.to_markdown()
            ),
        )),
        None => info.sections.push((
            "Tuned parameters".into(),
            "None: every method ran with its registry defaults (--untuned).\n".into(),
        )),
    }
    info.sections.push((
        "Parameters of every method".into(),
        parameters_section(&names),
    ));
    // Outputs.
    let results_path = a.out.join("results.json");
    let mut file = match std::fs::read_to_string(&results_path) {
        Ok(t) => glm_eval::ResultsFile::from_json(&t).unwrap_or_else(|e| {
            // An unreadable old file is replaced, as before; say that its rows go.
            tracing::warn!(
                "{}: {e}; it is overwritten without its slam and real rows",
                results_path.display()
            );
            Default::default()
        }),
        Err(_) => Default::default(),
    };
    file.benchmark = Some(results.clone());
    file.over_seeds = Some(over);
    let results_text = file.to_json()?;
    write_atomic(&results_path, &results_text)?;
    // The rows of `glm-eval real` kept in results.json keep their report section.
    if !file.real.is_empty() {
        info.sections.push((
            "Real logs (glm-eval real)".into(),
            real::section_markdown(&file.real),
        ));
    }
    info.run_seconds = t_start.elapsed().as_secs_f64();
    write_atomic(
        &a.out.join("report.md"),
        &report::report_markdown(&results, &info, &figures, ""),
    )?;
    write_atomic(
        &a.out.join("report.html"),
        &report::report_html(&results, &info, &figures),
    )?;
    for f in &figures {
        write_atomic(&a.out.join(&f.file), &f.svg)?;
    }
    if let Some(md) = &a.results_md {
        let fig_dir = md.parent().unwrap_or(Path::new("")).join("figures");
        for f in &figures {
            write_atomic(&fig_dir.join(&f.file), &f.svg)?;
        }
        write_atomic(
            md,
            &report::report_markdown(&results, &info, &figures, "figures"),
        )?;
    }
    if let Some(md) = &a.algorithms_md {
        let doc =
            std::fs::read_to_string(md).with_context(|| format!("reading {}", md.display()))?;
        let table = report::ablation_table(&results);
        anyhow::ensure!(
            table.rows.len() > 1,
            "--algorithms-md needs wsac-ge and at least one of its ablations in --methods"
        );
        let body = format!(
            "{}\nGenerated by `{}`; {} worker thread(s).\n",
            table.to_markdown(),
            command_line(),
            info.threads
        );
        let new = report::replace_marked(&doc, "ablation", &body)
            .with_context(|| format!("updating {}", md.display()))?;
        write_atomic(md, &new)?;
    }
    if a.json {
        print!("{results_text}");
    } else {
        let o = info.over_seeds.as_ref().expect("set above");
        println!("\n{}", report::terminal_tables_over(&results, o));
        println!(
            "glm-eval: wrote {} (results.json, report.md, report.html, {} figure(s)) in {:.1} s",
            a.out.display(),
            figures.len(),
            t_start.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// The fig. 5.3 figures: SMSM, WSAC and WSAC-GE where they ran (else the first three
/// methods), on the scan where they disagree most.
fn make_figures(
    data: &Dataset,
    results: &Results,
    runs: &[MethodRun],
    extractors: &[Box<dyn Extractor>],
    seed: u64,
) -> Vec<Figure> {
    let mut chosen: Vec<usize> = report::THESIS_METHODS
        .iter()
        .filter_map(|n| extractors.iter().position(|e| e.name() == *n))
        .collect();
    if chosen.is_empty() {
        chosen = (0..extractors.len().min(3)).collect();
    }
    let sel: Vec<&MethodRun> = chosen.iter().map(|&k| &runs[k]).collect();
    let Some(index) = glm_eval::figures::pick_scan(&sel) else {
        return Vec::new();
    };
    let maps: Vec<(String, glm_extract::LineMap)> = chosen
        .iter()
        .filter_map(|&k| {
            let e = extractors[k].as_ref();
            extract_case(e, data, seed, index).map(|m| (report::display_name(e.name()), m))
        })
        .collect();
    let refs: Vec<(String, &glm_extract::LineMap)> =
        maps.iter().map(|(n, m)| (n.clone(), m)).collect();
    glm_eval::figures::fig_5_3(data, results, index, &refs)
}

/// The 1-minute load average (Linux), if readable.
fn load_average() -> Option<String> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    s.split_whitespace().next().map(str::to_string)
}

fn machine_note(load_at_start: &Option<String>) -> String {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut s = format!("{cores} core(s)");
    if let Some(l) = load_at_start {
        s += &format!(", 1-minute load average {l} at the start");
    }
    if let Some(l) = load_average() {
        s += &format!(" and {l} at the end (a load above the core count inflates the max times)");
    }
    s
}

fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.is_empty() {
        MAIN_COMMAND.into()
    } else {
        format!("{MAIN_COMMAND} -- {}", args.join(" "))
    }
}

/// The parameter values of every method that ran (their registry configurations).
fn parameters_section(names: &[String]) -> String {
    let mut s = String::from(
        "The registry configuration of every method (glm_extract::extractor(name)): the \
         defaults its glm-extract owners set from SPEC; the tuned values above replace \
         the parameters they name. Values (SI units: metres, radians, beams):\n\n",
    );
    for n in names {
        let p = glm_eval_params::describe(n);
        s += &format!("- `{n}`:\n\n```text\n{p}\n```\n\n");
    }
    s
}

mod glm_eval_params {
    use glm_extract::*;

    /// The Debug form of the configuration the registry builds for `name`.
    pub fn describe(name: &str) -> String {
        match name {
            "lt" => format!("{:#?}", LineTracking::default()),
            "iepf" => format!("{:#?}", Iepf::default()),
            "rlf" => format!("{:#?}", Rlf::default()),
            "lt+clus" => format!("{:#?}", Clus::<LineTracking>::default()),
            "smsm" => format!("{:#?}", Smsm::default()),
            "ht" => format!("{:#?}", HoughExtractor::default()),
            "ht+clus" => format!("{:#?}", Clus::<HoughExtractor>::default()),
            "em" => format!("{:#?}", EmExtractor::default()),
            "em+clus" => format!("{:#?}", Clus::<EmExtractor>::default()),
            "ransac" => format!("{:#?}", SequentialRansac::default()),
            "ransac+clus" => {
                format!("{:#?}", Clus::<SequentialRansac>::default())
            }
            "wsac" => format!("{:#?}", Wsac::default()),
            "wsac/thesis" => format!("{:#?}", WsacOptions::thesis()),
            "wsac-ge" => format!("{:#?}", WsacGe::default()),
            "wsac-ge/thesis" => format!("{:#?}", WsacGeOptions::thesis()),
            "wsac-ge/window" => format!("{:#?}", WsacGe::window_ablation()),
            "wsac-ge/no-penalty" => format!("{:#?}", WsacGe::no_penalty_ablation()),
            "wsac-ge/no-similar" => format!("{:#?}", WsacGe::no_similar_ablation()),
            _ => "(registry configuration; no description available)".into(),
        }
    }
}
