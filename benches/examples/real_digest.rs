//! Map digests and instruction-count runs over the real CARMEN logs (../shared/data).
//!
//! `cargo run --release -p glm-benches --example real_digest -- digest [METHOD…]`
//! prints, per log and method, the number of scans and lines and a digest of every map
//! of every scan (each line's fields and support, exact f64 bits; one RNG seeded 1 per
//! log and method, as in the `real` bench). Two builds extract the same maps when the
//! digests agree.
//!
//! `… --example real_digest -- run LOG METHOD N` extracts the first N scans of
//! `LOG` (e.g. `csail`) in `extract_all`, for
//! `valgrind --tool=callgrind --toggle-collect='*extract_all*'` (instructions of the
//! extractions only, not of reading the log).
use glm_extract::{LineMap, Scan, extractor};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::PathBuf;

fn log_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/data/carmen")
        .join(format!("{name}-corrected.log.gz"))
}

fn scans(name: &str, limit: usize) -> Vec<Scan> {
    glm_io::open_log(&log_path(name), &Default::default())
        .expect("a readable log")
        .take(limit)
        .map(|s| s.expect("a readable scan").scan)
        .collect()
}

fn hash_map(map: &LineMap, h: &mut DefaultHasher) {
    map.len().hash(h);
    for (k, l) in map.lines().iter().enumerate() {
        for x in [
            l.line.alpha(),
            l.line.r(),
            l.covariance[(0, 0)],
            l.covariance[(0, 1)],
            l.covariance[(1, 0)],
            l.covariance[(1, 1)],
            l.segment.start().x,
            l.segment.start().y,
            l.segment.end().x,
            l.segment.end().y,
        ] {
            x.to_bits().hash(h);
        }
        l.line_id.hash(h);
        map.support(k).hash(h);
    }
    map.unassociated().hash(h);
}

#[inline(never)]
fn extract_all(scans: &[Scan], method: &str) -> usize {
    let ex = extractor(method).expect("registered");
    let mut map = LineMap::new();
    let mut rng = glm_fit::rng_from_seed(1);
    let mut lines = 0;
    for s in scans {
        ex.extract_into(std::hint::black_box(s), &mut rng, &mut map);
        lines += map.len();
    }
    lines
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("run") if args.len() == 4 => {
            let n: usize = args[3].parse().expect("N scans");
            let s = scans(&args[1], n);
            let lines = extract_all(&s, &args[2]);
            println!(
                "{} {}: {} scans, {} lines",
                args[1],
                args[2],
                s.len(),
                lines
            );
        }
        Some("digest") => {
            let methods: Vec<&str> = if args.len() > 1 {
                args[1..].iter().map(String::as_str).collect()
            } else {
                vec!["wsac", "wsac-ge"]
            };
            for log in ["aces", "csail", "freiburg-079", "intel"] {
                let s = scans(log, usize::MAX);
                for &m in &methods {
                    let ex = extractor(m).expect("registered");
                    let mut map = LineMap::new();
                    let mut rng = glm_fit::rng_from_seed(1);
                    let mut h = DefaultHasher::new();
                    let mut lines = 0;
                    for sc in &s {
                        ex.extract_into(sc, &mut rng, &mut map);
                        lines += map.len();
                        hash_map(&map, &mut h);
                    }
                    println!(
                        "{log} {m}: {} scans, {lines} lines, {:016x}",
                        s.len(),
                        h.finish()
                    );
                }
            }
        }
        _ => eprintln!("usage: real_digest digest [METHOD…] | real_digest run LOG METHOD N"),
    }
}
