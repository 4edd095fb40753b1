use glm_fit::{Pose2, rng_from_seed};
use glm_slam::{Correlative, CorrelativeOptions, PoseError, relative};
use std::path::PathBuf;
use std::time::Instant;

#[test]
#[ignore]
fn speed() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/carmen/csail-corrected.log.gz");
    let reader = glm_io::CarmenReader::open(&p, glm_io::CarmenOptions::default()).unwrap();
    let ex = glm_extract::extractor("iepf").unwrap();
    let mut kfs = Vec::new();
    let mut truth = Vec::new();
    for rec in reader.scans().take(120) {
        let rec = rec.unwrap();
        let lines = ex.extract(&rec.scan, &mut rng_from_seed(1));
        kfs.push(glm_slam::Keyframe::new(&rec.scan, &lines));
        truth.push(rec.pose.unwrap());
    }
    for (depth, res, sigma, ang, sp) in [
        (7, 0.05, 0.1, 0.0, 0.1),
        (6, 0.05, 0.1, 0.0, 0.1),
        (6, 0.05, 0.15, 0.0, 0.1),
        (6, 0.05, 0.07, 0.0, 0.1),
    ] {
        let m = Correlative::new(CorrelativeOptions {
            depth,
            resolution: res,
            sigma,
            angular_step: ang,
            point_spacing: sp,
            ..Default::default()
        })
        .unwrap();
        let t0 = Instant::now();
        let c0 = cpu();
        let mut ok = 0;
        for i in 1..kfs.len() {
            let t = relative(&truth[i - 1], &truth[i]);
            if let Ok(a) = m.search(&kfs[i - 1], &kfs[i], Pose2::identity()) {
                let e = PoseError::between(&a.pose, &t);
                ok += (e.translation < 0.1 && e.rotation < 0.035) as usize;
            }
        }
        eprintln!("cpu {:.2} ms", (cpu() - c0) * 1e3 / (kfs.len() - 1) as f64);
        eprintln!(
            "sp {sp} depth {depth} res {res} sigma {sigma} ang {ang}: {:.2} ms, ok {ok}/{}",
            t0.elapsed().as_secs_f64() * 1e3 / (kfs.len() - 1) as f64,
            kfs.len() - 1
        );
    }
}

fn cpu() -> f64 {
    let t = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap();
    t.split_whitespace().next().unwrap().parse::<f64>().unwrap() * 1e-9
}
