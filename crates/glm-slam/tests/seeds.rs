//! Seed independence (issue 14): the Mapper's success over a slice of a real log
//! varies by at most 2 points over the extractor's seeds 1–5.
use glm_fit::{Pose2, rng_from_seed};
use glm_slam::{DEFAULT_MATCHER, Mapper, MapperOptions, PoseError, matcher, relative};
use std::path::PathBuf;

#[test]
fn success_spread_over_extractor_seeds_is_at_most_2_points() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/carmen/intel-corrected.log.gz");
    if !p.exists() {
        eprintln!(
            "skipping: {} not found (the shared data folder is absent)",
            p.display()
        );
        return;
    }
    let reader = glm_io::CarmenReader::open(&p, glm_io::CarmenOptions::default()).unwrap();
    let recs: Vec<_> = reader.scans().take(300).map(|r| r.unwrap()).collect();
    let ex = glm_extract::extractor("wsac-ge").unwrap();
    let mut rates = Vec::new();
    for seed in 1..=5u64 {
        let mut m =
            Mapper::new(matcher(DEFAULT_MATCHER).unwrap(), MapperOptions::default()).unwrap();
        for (i, r) in recs.iter().enumerate() {
            let lines = ex.extract(&r.scan, &mut rng_from_seed(i as u64 + (seed << 32)));
            m.add(&r.scan, &lines, None);
        }
        let t = m.trajectory();
        let ok = (1..t.len())
            .filter(|&i| {
                let truth: Pose2 = relative(&recs[i - 1].pose.unwrap(), &recs[i].pose.unwrap());
                let e = PoseError::between(&relative(&t[i - 1], &t[i]), &truth);
                e.translation < 0.10 && e.rotation < 2f64.to_radians()
            })
            .count();
        rates.push(100.0 * ok as f64 / (t.len() - 1) as f64);
    }
    let lo = rates.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = rates.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    eprintln!("intel 0..300, {DEFAULT_MATCHER}, seeds 1-5: {rates:?}");
    assert!(
        hi - lo <= 2.0 + 1e-9,
        "spread {:.1} points: {rates:?}",
        hi - lo
    );
    assert!(lo >= 90.0, "{rates:?}");
}
