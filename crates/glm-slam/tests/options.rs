//! Every options struct refuses an invalid value with an error naming the field, and
//! every fallible constructor passes the error on.
use glm_fit::{LineSimilarity, RobustLoss};
use glm_slam::{
    GlmMatcher, GlmOptions, Icp, IcpOptions, Keyframe, KeyframeOptions, LineInitOptions, LinesThen,
    LocalOptions, Mapper, MapperOptions, PcaLorentz, PcaLorentzOptions, Tangent, TangentOptions,
    matcher,
};

fn field<T: std::fmt::Debug>(r: Result<T, glm_slam::OptionsError>) -> String {
    r.expect_err("invalid options accepted").field
}

#[test]
fn defaults_are_valid() {
    assert!(LocalOptions::default().validate().is_ok());
    assert!(IcpOptions::default().validate().is_ok());
    assert!(TangentOptions::default().validate().is_ok());
    assert!(PcaLorentzOptions::default().validate().is_ok());
    assert!(GlmOptions::default().validate().is_ok());
    assert!(KeyframeOptions::default().validate().is_ok());
    assert!(LineInitOptions::default().validate().is_ok());
    assert!(MapperOptions::default().validate().is_ok());
}

#[test]
fn local_options() {
    let bad = |f: fn(&mut LocalOptions)| {
        let mut o = LocalOptions::default();
        f(&mut o);
        field(o.validate())
    };
    assert_eq!(bad(|o| o.max_iterations = 0), "max_iterations");
    assert_eq!(bad(|o| o.gate = 0.0), "gate");
    assert_eq!(
        bad(|o| o.tolerance_translation = -1.0),
        "tolerance_translation"
    );
    assert_eq!(
        bad(|o| o.tolerance_rotation = f64::NAN),
        "tolerance_rotation"
    );
    assert_eq!(
        bad(|o| o.inlier_distance = f64::INFINITY),
        "inlier_distance"
    );
    assert_eq!(bad(|o| o.degenerate_ratio = 2.0), "degenerate_ratio");
}

#[test]
fn matcher_options_and_constructors() {
    let local = LocalOptions {
        gate: -0.5,
        ..Default::default()
    };
    assert_eq!(
        field(Icp::new(IcpOptions {
            local,
            ..Default::default()
        })),
        "local.gate"
    );
    assert_eq!(
        field(Icp::new(IcpOptions {
            trim: 1.5,
            ..Default::default()
        })),
        "trim"
    );
    assert_eq!(
        field(Tangent::new(TangentOptions {
            trim: 0.0,
            ..Default::default()
        })),
        "trim"
    );
    assert_eq!(
        field(PcaLorentz::new(PcaLorentzOptions {
            neighbours: 1,
            ..Default::default()
        })),
        "neighbours"
    );
    assert_eq!(
        field(PcaLorentz::new(PcaLorentzOptions {
            loss: RobustLoss::Cauchy { k: 0.0 },
            ..Default::default()
        })),
        "loss"
    );
    assert_eq!(
        field(PcaLorentz::new(PcaLorentzOptions {
            sigma_floor: 0.0,
            ..Default::default()
        })),
        "sigma_floor"
    );
    assert_eq!(
        field(GlmMatcher::new(GlmOptions {
            loss: RobustLoss::Tukey { k: f64::NAN },
            ..Default::default()
        })),
        "loss"
    );
    assert_eq!(
        field(GlmMatcher::new(GlmOptions {
            sigma_floor: -0.01,
            ..Default::default()
        })),
        "sigma_floor"
    );
    assert_eq!(
        field(GlmMatcher::new(GlmOptions {
            reassociate_translation: -1.0,
            ..Default::default()
        })),
        "reassociate_translation"
    );
    assert_eq!(
        field(GlmMatcher::new(GlmOptions {
            reassociate_rotation: f64::NAN,
            ..Default::default()
        })),
        "reassociate_rotation"
    );
    // Valid options build the same matchers as the defaults.
    assert_eq!(Icp::new(IcpOptions::default()).unwrap(), Icp::default());
    assert_eq!(
        Tangent::new(TangentOptions::default()).unwrap(),
        Tangent::default()
    );
    assert_eq!(
        PcaLorentz::new(PcaLorentzOptions::default()).unwrap(),
        PcaLorentz::default()
    );
    assert_eq!(
        GlmMatcher::new(GlmOptions::default()).unwrap(),
        GlmMatcher::default()
    );
}

#[test]
fn line_init_options() {
    let bad = |f: fn(&mut LineInitOptions)| {
        let mut o = LineInitOptions::default();
        f(&mut o);
        field(LinesThen::new(Box::new(Icp::default()), o).map(|m| m.options))
    };
    assert_eq!(bad(|o| o.max_current_lines = 1), "max_current_lines");
    assert_eq!(bad(|o| o.max_reference_lines = 0), "max_reference_lines");
    assert_eq!(bad(|o| o.min_segment_length = -0.1), "min_segment_length");
    assert_eq!(bad(|o| o.min_pair_angle = f64::NAN), "min_pair_angle");
    assert_eq!(bad(|o| o.angle_tolerance = 0.0), "angle_tolerance");
    assert_eq!(bad(|o| o.distance_tolerance = -1.0), "distance_tolerance");
    assert_eq!(bad(|o| o.max_translation = 0.0), "max_translation");
    assert_eq!(bad(|o| o.max_rotation = f64::INFINITY), "max_rotation");
    assert_eq!(bad(|o| o.screened = 0), "screened");
    assert_eq!(bad(|o| o.screen_distance = 0.0), "screen_distance");
    assert_eq!(bad(|o| o.candidates = 0), "candidates");
}

#[test]
fn keyframe_and_mapper_options() {
    let scan = glm_extract::Scan::from_points(&[glm_fit::Point2::new(1.0, 0.0)]).unwrap();
    let lines = glm_extract::LineMap::new();
    let kf = |o: KeyframeOptions| field(Keyframe::with_options(&scan, &lines, &o).map(|k| k.len()));
    assert_eq!(
        kf(KeyframeOptions {
            normal_half_window: 0,
            ..Default::default()
        }),
        "normal_half_window"
    );
    assert_eq!(
        kf(KeyframeOptions {
            normal_max_distance: 0.0,
            ..Default::default()
        }),
        "normal_max_distance"
    );
    let bad = |f: fn(&mut MapperOptions)| {
        let mut o = MapperOptions::default();
        f(&mut o);
        field(Mapper::new(matcher("icp").unwrap(), o).map(|m| m.failures()))
    };
    assert_eq!(bad(|o| o.point_resolution = 0.0), "point_resolution");
    assert_eq!(
        bad(|o| o.line_similarity = LineSimilarity {
            c_r: -1.0,
            ..Default::default()
        }),
        "line_similarity.c_r"
    );
    assert_eq!(bad(|o| o.max_line_gap = f64::NAN), "max_line_gap");
    assert_eq!(bad(|o| o.min_inlier_ratio = -0.1), "min_inlier_ratio");
    assert_eq!(
        bad(|o| o.keyframe.normal_half_window = 0),
        "keyframe.normal_half_window"
    );
}
