//! `glm convert FILE --to dat|json|csv --out FILE`.
use super::values::ScanFormatArg;
use super::{Ctx, ReadArgs, emit, progress};
use clap::Args;
use glm_io::{ScanFormat, ScanWriter};
use std::path::PathBuf;

/// Arguments of `glm convert`.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// The log (file, or ROS 2 bag directory).
    pub file: PathBuf,
    /// Output format.
    #[arg(long, value_enum, ignore_case = true)]
    pub to: ScanFormatArg,
    /// Output file (written atomically).
    #[arg(long, short)]
    pub out: PathBuf,
    #[command(flatten)]
    pub read: ReadArgs,
}

/// Runs `glm convert`.
pub fn run(ctx: &Ctx, args: &ConvertArgs) -> anyhow::Result<()> {
    super::check_output("--out", &args.out, &[&args.file], false)?;
    let reader = glm_io::open_log(&args.file, &args.read.options()?)?;
    let from = reader.format();
    let to = ScanFormat::from(args.to);
    let mut writer = ScanWriter::create(&args.out, to)?;
    let bar = progress(ctx, "converting");
    for s in reader {
        writer.write(&s?)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let n = writer.count();
    writer.finish()?;
    if !ctx.quiet {
        let mut o = String::new();
        outln!(o, "{n} scans from {from} to {to} in {}", args.out.display());
        return emit(&o);
    }
    Ok(())
}
