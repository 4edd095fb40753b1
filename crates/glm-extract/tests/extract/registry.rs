//! The registry: every name builds an extractor of that name; unknown names list the
//! known ones.
use crate::common::BASELINES;
use glm_extract::{extractor, names};

#[test]
fn every_baseline_is_registered_under_its_name() {
    for name in BASELINES {
        assert!(names().contains(name), "{name} not listed");
        assert_eq!(extractor(name).unwrap().name(), *name);
    }
    for name in names() {
        assert_eq!(extractor(name).unwrap().name(), *name);
    }
}

#[test]
fn unknown_names_list_the_known_ones() {
    let err = extractor("split-and-merge").err().unwrap();
    let msg = err.to_string();
    assert!(msg.contains("split-and-merge"));
    for name in BASELINES {
        assert!(msg.contains(name), "{msg}");
    }
}

/// Every options struct refuses an invalid value with an error naming the field
/// (nested fields with their path), and every fallible constructor passes it on.
#[test]
fn invalid_options_are_errors_naming_the_field() {
    use glm_extract::*;
    let field = |r: Result<(), OptionsError>| r.unwrap_err().field().to_string();
    let post = PostOptions {
        max_r_std: f64::NAN,
        ..Default::default()
    };
    assert_eq!(field(post.validate()), "max_r_std");
    let sld = SldOptions {
        max_gap: -1.0,
        ..Default::default()
    };
    assert_eq!(field(sld.validate()), "max_gap");
    let lt = LtOptions {
        post: PostOptions { sld, ..post },
        ..Default::default()
    };
    assert_eq!(field(lt.validate()), "post.max_r_std");
    assert_eq!(LineTracking::new(lt).unwrap_err().field(), "post.max_r_std");
    let iepf = IepfOptions {
        max_residual: 0.0,
        ..Default::default()
    };
    assert_eq!(Iepf::new(iepf).unwrap_err().field(), "max_residual");
    assert_eq!(Rlf::new(iepf).unwrap_err().field(), "max_residual");
    let smsm = SmsmOptions {
        t: 0.0,
        ..Default::default()
    };
    assert_eq!(Smsm::new(smsm).unwrap_err().field(), "t");
    let em = EmOptions {
        tolerance: f64::NAN,
        ..Default::default()
    };
    assert_eq!(EmExtractor::new(em).unwrap_err().field(), "tolerance");
    let ransac = RansacOptions {
        probability: 0.0,
        ..Default::default()
    };
    assert_eq!(
        SequentialRansac::new(ransac).unwrap_err().field(),
        "probability"
    );
    // Hough refuses invalid resolutions instead of returning an empty map.
    let ht = HoughOptions {
        alpha_resolution: f64::NAN,
        ..Default::default()
    };
    assert_eq!(
        HoughExtractor::new(ht).unwrap_err().field(),
        "alpha_resolution"
    );
    let ht = HoughOptions {
        r_resolution: -0.02,
        ..Default::default()
    };
    assert_eq!(HoughExtractor::new(ht).unwrap_err().field(), "r_resolution");
    let clus = ClusOptions {
        sigma: 0.0,
        ..Default::default()
    };
    assert_eq!(
        Clus::new(Iepf::default(), clus).unwrap_err().field(),
        "sigma"
    );
    let mut wsac = WsacOptions::default();
    wsac.common.refine.tolerance = -1.0;
    assert_eq!(
        Wsac::new(wsac).unwrap_err().field(),
        "common.refine.tolerance"
    );
    let mut ge = WsacGeOptions::default();
    ge.common.sld.max_gap = f64::NAN;
    assert_eq!(WsacGe::new(ge).unwrap_err().field(), "common.sld.max_gap");
    // The defaults are valid, and so is every registered configuration.
    for name in names() {
        assert!(extractor(name).is_ok(), "{name}");
    }
}
