//! Determinism.
use super::*;

#[test]
fn same_seed_gives_identical_bits() {
    let (_, pts) = outlier_scene(42, 200, 0.3);
    for (name, est) in all_estimators() {
        let a = est.fit(&pts, None, &mut rng_from_seed(9)).unwrap();
        let b = est.fit(&pts, None, &mut rng_from_seed(9)).unwrap();
        assert_eq!(a.line.alpha().to_bits(), b.line.alpha().to_bits(), "{name}");
        assert_eq!(a.line.r().to_bits(), b.line.r().to_bits(), "{name}");
        assert_eq!(a, b, "{name}");
    }
    // Different seeds draw different samples (the raw hypotheses differ).
    let ransac = Ransac::default();
    let a = ransac
        .search(&pts, None, &mut rng_from_seed(1), &mut ())
        .unwrap();
    let b = ransac
        .search(&pts, None, &mut rng_from_seed(2), &mut ())
        .unwrap();
    assert_ne!(a.line, b.line);
}
