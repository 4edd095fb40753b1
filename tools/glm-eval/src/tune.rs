//! `glm-eval tune`: the one tuning protocol of every method (SPEC §4 "Fair
//! comparison"; glm-eval's `tuning` module docs list each method's parameters): a grid
//! of the same size over each method's two main parameters, evaluated on the tuning
//! seeds only, objective mean F1 (3 decimals) then mean |Δr|. Writes
//! fixtures/tuned.json, which the main job uses by default, and tune.md.
use anyhow::{Context, Result, bail};
use clap::Args;
use glm_eval::report::write_atomic;
use glm_eval::{Dataset, TUNING_SEEDS, TunedFile, dataset_from_simulation, knobs, tune_method};
use std::path::PathBuf;

/// Arguments of `glm-eval tune`.
#[derive(Args, Debug, Clone)]
pub struct TuneArgs {
    /// Output directory for tune.md.
    #[arg(long, value_name = "DIR", default_value = "target/glm-eval/tune")]
    pub out: PathBuf,
    /// The tuned values file written (read by the main job's --tuned).
    #[arg(long, value_name = "FILE", default_value = "fixtures/tuned.json")]
    pub tuned: PathBuf,
    /// Comma-separated tuning seeds; none may be a reported seed (7–11 by default).
    #[arg(long, value_name = "A,B,…", value_delimiter = ',', default_values_t = TUNING_SEEDS)]
    pub seeds: Vec<u64>,
    /// Use only the first N scans of each seed.
    #[arg(long, value_name = "N")]
    pub scans: Option<usize>,
    /// Comma-separated methods to tune (default: every registered method); the other
    /// entries of an existing --tuned file are kept.
    #[arg(long, value_name = "A,B,…", value_delimiter = ',')]
    pub methods: Option<Vec<crate::names::ExtractorName>>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

/// Runs the protocol; writes --tuned and tune.md and returns the Markdown.
pub fn run(args: &TuneArgs) -> Result<String> {
    let reported = crate::default_seeds(crate::DEFAULT_SEEDS);
    if let Some(s) = args.seeds.iter().find(|s| reported.contains(s)) {
        bail!("tuning seed {s} is one of the reported seeds {reported:?}");
    }
    if args.seeds.is_empty() {
        bail!("no tuning seed");
    }
    let b = glm_sim::benchmark();
    let mut tuning: Vec<(u64, Dataset)> = Vec::new();
    for &seed in &args.seeds {
        let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, seed)
            .with_context(|| format!("simulation, seed {seed}"))?;
        let mut data = dataset_from_simulation(
            "benchmark",
            &b.world,
            &sim,
            Default::default(),
            Default::default(),
        )?;
        if let Some(n) = args.scans {
            data.truncate(n);
        }
        tuning.push((seed, data));
    }
    let scans = tuning[0].1.cases().len();
    let (_, pool) = crate::thread_pool(args.threads)?;
    let all = knobs();
    let selected: Vec<_> = match &args.methods {
        Some(m) => all
            .iter()
            .filter(|k| m.iter().any(|n| n.0 == k.method))
            .collect(),
        None => all.iter().collect(),
    };
    let total = selected.iter().map(|k| k.grid().len()).sum::<usize>() * tuning.len();
    let bar = indicatif::ProgressBar::new(total as u64);
    let mut file = match (&args.methods, std::fs::read_to_string(&args.tuned)) {
        (Some(_), Ok(text)) => {
            let f = TunedFile::from_json(&text)
                .with_context(|| format!("reading {}", args.tuned.display()))?;
            if f.tuning_seeds != args.seeds || f.scans != scans {
                bail!(
                    "{} was tuned on seeds {:?} ({} scans); retune every method",
                    args.tuned.display(),
                    f.tuning_seeds,
                    f.scans
                );
            }
            f
        }
        _ => TunedFile {
            protocol: String::new(),
            tuning_seeds: args.seeds.clone(),
            scans,
            evaluations_per_seed: glm_eval::EVALUATIONS_PER_SEED,
            methods: Vec::new(),
        },
    };
    file.protocol = "each method's two main parameters swept over the full grid (4 × 4 \
                     values, the defaults among them) on the tuning seeds of the benchmark \
                     trajectory; the values with the best mean F1 (3 decimals), then the \
                     smallest mean abs Δr, are chosen. A grid whose optimum lies on its \
                     edge is extended once in that direction by one step (the step to the \
                     edge's neighbour; only positive values the options accept) and the \
                     new points are evaluated too; the grid column lists the grid swept."
        .into();
    for k in selected {
        bar.set_message(k.method);
        let t = pool.install(|| tune_method(k, &tuning, &|| bar.inc(1)))?;
        tracing::info!(
            "{}: F1 {:.3} → {:.3}, chosen {:?}",
            k.method,
            t.f1_default,
            t.f1_chosen,
            t.parameters.iter().map(|p| p.chosen).collect::<Vec<_>>()
        );
        file.methods.retain(|m| m.method != t.method);
        file.methods.push(t);
    }
    bar.finish_and_clear();
    // Registry order, whatever order the entries were tuned in.
    let order = |m: &str| glm_extract::names().iter().position(|n| *n == m);
    file.methods.sort_by_key(|m| order(&m.method));
    write_atomic(&args.tuned, &file.to_json()?)?;
    let md = format!(
        "{}\nGenerated by `{} -- tune` (writes {}).\n",
        file.to_markdown(),
        crate::MAIN_COMMAND,
        args.tuned.display()
    );
    write_atomic(&args.out.join("tune.md"), &md)?;
    Ok(md)
}
