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
