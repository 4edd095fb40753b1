//! Invalid scoring and visibility options are errors naming the field, from
//! `validate()` and from every constructor that takes them.
use glm_eval::{Dataset, EvalError, ScoreOptions, Scorer, VisibilityOptions};
use glm_fit::LineSimilarity;

fn field(e: EvalError) -> &'static str {
    match e {
        EvalError::BadOption { field, .. } => field,
        other => panic!("not an option error: {other}"),
    }
}

#[test]
fn score_options_name_the_field() {
    let bad = |f: fn(&mut ScoreOptions)| {
        let mut o = ScoreOptions::default();
        f(&mut o);
        let v = field(o.validate().unwrap_err());
        assert_eq!(v, field(Scorer::new(vec![], o).unwrap_err()));
        assert_eq!(
            v,
            field(Dataset::new("d", vec![], vec![], o, Default::default()).unwrap_err())
        );
        v
    };
    assert_eq!(bad(|o| o.max_d_alpha = -0.1), "max_d_alpha");
    assert_eq!(bad(|o| o.max_d_r = f64::NAN), "max_d_r");
    assert_eq!(bad(|o| o.min_overlap = 1.5), "min_overlap");
    assert_eq!(
        bad(|o| o.similarity = LineSimilarity {
            c_alpha: 0.0,
            ..Default::default()
        }),
        "similarity.c_alpha"
    );
    assert_eq!(
        bad(|o| o.similarity = LineSimilarity {
            c_r: f64::INFINITY,
            ..Default::default()
        }),
        "similarity.c_r"
    );
    assert_eq!(
        bad(|o| o.similarity = LineSimilarity {
            min_similarity: 2.0,
            ..Default::default()
        }),
        "similarity.min_similarity"
    );
}

#[test]
fn visibility_options_name_the_field() {
    let bad = |o: VisibilityOptions| {
        let v = field(o.validate().unwrap_err());
        assert_eq!(
            v,
            field(Dataset::new("d", vec![], vec![], Default::default(), o).unwrap_err())
        );
        assert_eq!(
            v,
            field(glm_eval::visible_walls(&[], &[], &[], &o).unwrap_err())
        );
        v
    };
    assert_eq!(
        bad(VisibilityOptions {
            min_readings: 0,
            ..Default::default()
        }),
        "min_readings"
    );
    assert_eq!(
        bad(VisibilityOptions {
            min_length: -0.2,
            ..Default::default()
        }),
        "min_length"
    );
}
