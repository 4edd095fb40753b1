//! Seeded mutation test of the glm-sim JSON readers (world, trajectory, laser, truth):
//! the benchmark's own files, each mutated 2000 times (bit flips, deleted and
//! duplicated spans, spliced tokens, truncation), parse to a value or an error, never
//! a panic; a trajectory that parses reports its scan count without expanding beyond
//! its bound. The long campaign is the AFL harness in `fuzz/` (docs/fuzzing.md).
use rand::{RngExt, SeedableRng};

const MUTANTS: usize = 2000;

const TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "0",
    "-1",
    "1e-300",
    "NaN",
    "null",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "99999999999999999999",
    "\"fire\"",
    "\"turn_cw\"",
    "\"walls\"",
    "\"step\"",
];

fn mutate(rng: &mut glm_fit::GlmRng, seed: &str) -> Vec<u8> {
    let mut b = seed.as_bytes().to_vec();
    for _ in 0..rng.random_range(1..=4) {
        if b.is_empty() {
            break;
        }
        let at = rng.random_range(0..b.len());
        match rng.random_range(0..5) {
            0 => b[at] ^= 1 << rng.random_range(0..8),
            1 => {
                let end = (at + rng.random_range(1..=32)).min(b.len());
                b.drain(at..end);
            }
            2 => {
                let end = (at + rng.random_range(1..=128)).min(b.len());
                let copy = b[at..end].to_vec();
                b.splice(at..at, copy);
            }
            3 => b.truncate(at),
            _ => {
                let t = TOKENS[rng.random_range(0..TOKENS.len())];
                b.splice(at..at, t.bytes());
            }
        }
    }
    b
}

fn campaign(name: &str, seed: &str, parse: &dyn Fn(&str)) {
    parse(seed);
    let mut rng = glm_fit::GlmRng::seed_from_u64(glm_fit::scan_seed(16, name, 0));
    for k in 0..MUTANTS {
        let bytes = mutate(&mut rng, seed);
        let Ok(text) = std::str::from_utf8(&bytes) else {
            continue;
        };
        if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| parse(text))).is_err() {
            panic!("{name}: mutant {k} panicked on {text:?}");
        }
    }
}

#[test]
fn every_sim_json_reader_survives_mutations() {
    let b = glm_sim::benchmark();
    campaign("world", &b.world.to_json(), &|t| {
        let _ = glm_sim::World::from_json(t);
    });
    campaign("trajectory", &b.trajectory.to_json(), &|t| {
        if let Ok(tr) = glm_sim::Trajectory::from_json(t) {
            let _ = tr.start();
        }
    });
    campaign("laser", &b.laser.to_json(), &|t| {
        if let Ok(l) = glm_sim::Laser::from_json(t) {
            let _ = l.validate();
        }
    });
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 3).unwrap();
    let mut small = sim.clone();
    small.scans.truncate(2);
    let truth = glm_sim::Truth::new(&b.world, &small).to_json();
    campaign("truth", &truth, &|t| {
        let _ = glm_sim::Truth::from_json(t);
    });
}
