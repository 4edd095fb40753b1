//! The scorer against simulator ground truth (glm-sim's benchmark world).
use glm_eval::{BeamTruth, Dataset, ScanCase, dataset_from_simulation, run_method, walls_of};
use glm_extract::{Extractor, LineMap, Scan, ScanGeometry};
use glm_fit::GlmRng;

/// Knows, for each noise-free scan, which wall every beam hits; fits one TLS line per
/// wall on the exact hit points.
struct Oracle {
    scans: Vec<(Vec<f64>, Vec<Option<u32>>)>,
}

impl Extractor for Oracle {
    fn name(&self) -> &str {
        "oracle"
    }
    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        out.clear();
        let Some((_, hits)) = self.scans.iter().find(|s| s.0 == scan.ranges()) else {
            return;
        };
        let mut labels: Vec<u32> = hits.iter().flatten().copied().collect();
        labels.sort_unstable();
        labels.dedup();
        for l in labels {
            let idx: Vec<usize> = (0..scan.len())
                .filter(|&i| hits[i] == Some(l) && scan.is_valid(i))
                .collect();
            if idx.len() >= 2 {
                let _ = out.push_fitted(scan, idx, 0.01);
            }
        }
        out.finish(scan);
    }
}

#[test]
fn noise_free_oracle_on_the_benchmark_is_exact() {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 3).unwrap();
    let g = ScanGeometry {
        angle_min: b.laser.angle_min,
        angle_increment: b.laser.resolution,
        range_min: 0.0,
        range_max: b.laser.max_range,
    };
    let mut cases = Vec::new();
    let mut oracle = Oracle { scans: Vec::new() };
    for s in sim.scans.iter().step_by(10) {
        let ranges: Vec<f64> = s
            .true_ranges
            .iter()
            .map(|r| r.unwrap_or(b.laser.max_range))
            .collect();
        let beams = s
            .hits
            .iter()
            .map(|h| BeamTruth {
                case_c: h.is_some(),
                hit: *h,
            })
            .collect();
        oracle.scans.push((ranges.clone(), s.hits.clone()));
        cases.push(ScanCase::new(Scan::new(g, ranges).unwrap(), s.pose, beams).unwrap());
    }
    let d = Dataset::new(
        "benchmark",
        walls_of(&b.world).unwrap(),
        cases,
        Default::default(),
        Default::default(),
    )
    .unwrap();
    let r = run_method(&oracle, &d, 1, &|| {}).result;
    assert!(r.lines_total > 50, "{}", r.lines_total);
    assert_eq!(
        r.assertiveness, 1.0,
        "{} of {}",
        r.lines_associated, r.lines_total
    );
    assert_eq!(r.recall, 1.0);
    assert!(r.mean_abs_dr_mm.unwrap() < 1e-6, "{:?}", r.mean_abs_dr_mm);
    assert!(r.mean_abs_da_deg.unwrap() < 1e-6, "{:?}", r.mean_abs_da_deg);
    // Walls the thesis trajectory never sees are never found.
    for w in &r.per_wall {
        if glm_sim::UNSEEN_WALLS.contains(&w.label) {
            assert_eq!(w.found, 0, "wall {}", w.label);
        }
    }
}

#[test]
fn benchmark_dataset_has_visible_walls_and_true_poses() {
    let b = glm_sim::benchmark();
    let sim = glm_sim::simulate(&b.world, &b.trajectory, &b.laser, 7).unwrap();
    let d = dataset_from_simulation(
        "benchmark",
        &b.world,
        &sim,
        Default::default(),
        Default::default(),
    )
    .unwrap();
    assert_eq!(d.cases().len(), 350);
    assert_eq!(d.labels(), (0..29).collect::<Vec<u32>>());
    let visible: usize = d.cases().iter().map(|c| c.visible().len()).sum();
    assert!(visible > 350, "{visible}");
    for c in d.cases() {
        for v in c.visible() {
            assert!(!glm_sim::UNSEEN_WALLS.contains(v));
        }
    }
}
