//! Extraction time on real scans: every CARMEN log in ../shared/data (relative to the
//! repository root; skipped with a message when absent). One iteration extracts one
//! scan of the log (cycling through up to 200 scans spread over it) into a reused map.
//! Target (issue 13): WSAC-GE's median at half of kam3k/laser_line_extraction's on the
//! same scans: ≤ 290 / 95 / 130 µs on csail / intel / aces.
use criterion::{Criterion, criterion_group, criterion_main};
use glm_extract::{LineMap, Scan, extractor};
use std::hint::black_box;
use std::path::{Path, PathBuf};

const METHODS: &[&str] = &["smsm", "iepf", "wsac", "wsac-ge"];

fn logs() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/carmen");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    v.retain(|p| p.to_string_lossy().ends_with(".log.gz"));
    v.sort();
    v
}

fn scans_of(path: &Path, count: usize) -> Vec<Scan> {
    let all: Vec<Scan> = glm_io::open_log(path, &Default::default())
        .expect("a readable log")
        .map(|s| s.expect("a readable scan").scan)
        .collect();
    let step = (all.len() / count).max(1);
    all.into_iter().step_by(step).take(count).collect()
}

fn real(c: &mut Criterion) {
    let logs = logs();
    if logs.is_empty() {
        eprintln!("real: skipped, no CARMEN logs in ../shared/data/carmen");
        return;
    }
    for path in &logs {
        let name = path
            .file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("log")
            .trim_end_matches(".log.gz")
            .to_string();
        let scans = scans_of(path, 200);
        let mut group = c.benchmark_group(format!("real/{name}"));
        for &m in METHODS {
            let ex = extractor(m).expect("registered");
            let mut map = LineMap::new();
            let mut rng = glm_fit::rng_from_seed(1);
            let mut k = 0;
            group.bench_function(m, |b| {
                b.iter(|| {
                    ex.extract_into(black_box(&scans[k]), &mut rng, &mut map);
                    k = (k + 1) % scans.len();
                    black_box(map.len())
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, real);
criterion_main!(benches);
