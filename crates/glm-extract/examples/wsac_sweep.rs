//! A development sweep of WSAC / WSAC-GE options on 50 scans of the benchmark world
//! with a tuning seed (never the benchmark seed 7): each option of the list below can
//! be set from the environment, e.g.
//! `SEED=2024 WS_STEPW=0 cargo run --release -p glm-extract --example wsac_sweep`.
//! Prints, per extractor: lines, SPEC §4 precision, matches, mean |Δr| and |Δα|, and
//! a rough time per scan (criterion, `cargo bench -p glm-benches --bench wsac`, is the
//! measurement of record).
#[path = "../tests/wsac_synth/mod.rs"]
mod wsac_synth;

use glm_extract::{
    Extractor, Hypotheses, LineMap, Wsac, WsacCommon, WsacGe, WsacGeOptions, WsacOptions,
};
use glm_fit::rng_from_seed;
use wsac_synth::*;

fn env(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let seed = env("SEED", 12345.0) as u64;
    let d = WsacOptions::default();
    let dc = d.common;
    let wo = WsacOptions {
        band: env("WS_BAND", d.band),
        min_consensus: env("WS_CMIN", d.min_consensus),
        min_segment_density: env("WS_DENS", d.min_segment_density),
        trials: env("WS_TRIALS", d.trials as f64) as usize,
        max_misalignment: env("WS_MIS", d.max_misalignment),
        common: WsacCommon {
            max_r_std: env("WS_RSTD", dc.max_r_std),
            min_segment_points: env("WS_MINPTS", dc.min_segment_points as f64) as usize,
            min_segment_length: env("WS_MINLEN", dc.min_segment_length),
            min_grazing_angle: env("WS_LAMBDA", dc.min_grazing_angle),
            passes: env("WS_PASSES", dc.passes as f64) as usize,
            step_window: env("WS_STEPW", dc.step_window as f64) as usize,
            step_sigmas: env("WS_STEPZ", dc.step_sigmas),
            ..dc
        },
        ..d
    };
    let g = WsacGeOptions::default();
    let gc = g.common;
    let go = WsacGeOptions {
        penalty_min_density: env("GE_DENS", g.penalty_min_density),
        penalty_min_points: env("GE_NMIN", g.penalty_min_points as f64) as usize,
        max_failures: env("GE_NT", g.max_failures as f64) as usize,
        hypotheses: Hypotheses::Points {
            sigma_k: env("GE_SIGK", 8.0),
        },
        common: WsacCommon {
            min_segment_points: env("GE_SEGPTS", gc.min_segment_points as f64) as usize,
            min_segment_length: env("GE_SEGLEN", gc.min_segment_length),
            max_r_std: env("GE_RSTD", gc.max_r_std),
            min_grazing_angle: env("GE_LAMBDA", gc.min_grazing_angle),
            step_window: env("GE_STEPW", gc.step_window as f64) as usize,
            step_sigmas: env("GE_STEPZ", gc.step_sigmas),
            ..gc
        },
        ..g
    };
    let exs: Vec<Box<dyn Extractor>> = vec![
        Box::new(Wsac::new(wo).unwrap()),
        Box::new(WsacGe::new(go).unwrap()),
        glm_extract::extractor("smsm").unwrap(),
        glm_extract::extractor("wsac-ge/window").unwrap(),
        glm_extract::extractor("wsac-ge/no-penalty").unwrap(),
        glm_extract::extractor("wsac-ge/no-similar").unwrap(),
    ];
    let scans = benchmark_scans(seed, 50);
    let repeats = env("REPEATS", 1.0) as usize;
    for ex in &exs {
        let mut s = Score::default();
        for (k, (scan, truth, _)) in scans.iter().enumerate() {
            let m = ex.extract(scan, &mut rng_from_seed(k as u64));
            s.add(score(&m, truth));
        }
        let t = std::time::Instant::now();
        let mut out = LineMap::new();
        for r in 0..repeats {
            for (k, (scan, _, _)) in scans.iter().enumerate() {
                ex.extract_into(scan, &mut rng_from_seed((k + r) as u64), &mut out);
            }
        }
        let per_scan = t.elapsed().as_secs_f64() / (repeats * scans.len()).max(1) as f64;
        eprintln!(
            "BENCH {} n {} p {:.3} m {} dr {:.2}mm da {:.3}° {:.0}us/scan",
            ex.name(),
            s.extracted,
            s.precision(),
            s.matched,
            s.mean_dr() * 1e3,
            (s.sum_da / s.matched.max(1) as f64).to_degrees(),
            per_scan * 1e6
        );
    }
}
