//! The `glm` command-line tool over real laser logs: `glm info`, `glm extract`,
//! `glm convert`. Bad input exits with code 2 and one line saying what and where.
use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod cmd;

/// Geometric line maps from 2D laser logs (CARMEN, ROS 2 bags, MCAP, CSV, JSON, CSM, .dat).
#[derive(Parser, Debug)]
#[command(name = "glm", version, about, long_about = None)]
struct Cli {
    /// No progress bars or summaries (errors are still printed).
    #[arg(short, long, global = true, help_heading = "Global options")]
    quiet: bool,
    /// Tracing logs on stderr: -v info, -vv debug, -vvv trace (RUST_LOG overrides).
    #[arg(short, long, global = true, action = clap::ArgAction::Count, help_heading = "Global options")]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Format, scans, beams, field of view and time span of a log.
    Info(cmd::info::InfoArgs),
    /// Extract line maps from one scan or all scans.
    Extract(cmd::extract::ExtractArgs),
    /// Convert a log to .dat, LaserScan JSON Lines or CSV.
    Convert(cmd::convert::ConvertArgs),
    /// Register every scan (scan matching) into a trajectory and a global map.
    Map(cmd::map::MapArgs),
}

fn init_tracing(verbose: u8) {
    let level = match verbose {
        0 => "warn",
        1 => "info",
        2 => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    use std::io::IsTerminal;
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(std::io::stderr().is_terminal())
        .with_writer(std::io::stderr)
        .try_init();
}

fn main() -> ExitCode {
    // A bug must still end in one line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        glm_io::remove_temporary_files();
        eprintln!("glm: internal error: {info}");
    }));
    // Ctrl-C and SIGTERM end the process without destructors: remove the temporary
    // files of the outputs being written first (the outputs keep their old content).
    let _ = ctrlc::set_handler(|| {
        glm_io::remove_temporary_files();
        eprintln!("glm: interrupted");
        std::process::exit(130);
    });
    let cli = Cli::parse();
    init_tracing(cli.verbose);
    let ctx = cmd::Ctx { quiet: cli.quiet };
    let result = match &cli.command {
        Command::Info(a) => cmd::info::run(&ctx, a),
        Command::Extract(a) => cmd::extract::run(&ctx, a),
        Command::Convert(a) => cmd::convert::run(&ctx, a),
        Command::Map(a) => cmd::map::run(&ctx, a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // The top message, then any cause it does not already spell out.
            let mut msg = e.to_string();
            for cause in e.chain().skip(1) {
                let c = cause.to_string();
                if !msg.contains(&c) {
                    msg.push_str(": ");
                    msg.push_str(&c);
                }
            }
            let msg = msg.replace('\n', " ");
            eprintln!("glm: {msg}");
            ExitCode::from(2)
        }
    }
}
