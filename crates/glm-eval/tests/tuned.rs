//! fixtures/tuned.json (the main job's default parameters) against docs/results.md and
//! the tuning protocol.
use glm_eval::{TUNED_JSON, TunedFile, knobs, tuned_extractor};

fn tuned() -> TunedFile {
    TunedFile::from_json(TUNED_JSON).expect("fixtures/tuned.json parses")
}

/// docs/results.md prints exactly the values of fixtures/tuned.json: regenerate both
/// with `glm-eval tune` then the main job (README, "Results").
#[test]
fn results_md_prints_the_tuned_values() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/results.md");
    let md = std::fs::read_to_string(path).expect("docs/results.md");
    let table = tuned().to_markdown();
    assert!(
        md.contains(&table),
        "docs/results.md does not print the parameters of fixtures/tuned.json; rerun \
         `cargo run --release --bin glm-eval -- --results-md docs/results.md`"
    );
}

/// Every registered method is tuned, with the same budget, on seeds that are never
/// reported, and its tuned values build.
#[test]
fn every_method_is_tuned_alike_on_tuning_seeds() {
    let t = tuned();
    assert_eq!(t.evaluations_per_seed, glm_eval::EVALUATIONS_PER_SEED);
    for s in &t.tuning_seeds {
        assert!(!(glm_sim::BENCHMARK_SEED..glm_sim::BENCHMARK_SEED + 5).contains(s));
    }
    let names: Vec<&str> = t.methods.iter().map(|m| m.method.as_str()).collect();
    assert_eq!(names, glm_extract::names());
    for (m, k) in t.methods.iter().zip(knobs()) {
        assert_eq!(k.grid().len(), t.evaluations_per_seed, "{}", m.method);
        let e = tuned_extractor(m).unwrap();
        assert_eq!(e.name(), m.method);
        for p in &m.parameters {
            assert!(p.grid.contains(&p.chosen), "{}: {}", m.method, p.name);
        }
    }
}
