//! Extractors by name, for glm-eval and the CLI (SPEC §2.4–2.6, §4).
//!
//! Every name maps to one configuration with the documented defaults.
use crate::{
    Clus, EmExtractor, Extractor, HoughExtractor, Iepf, LineTracking, Rlf, SequentialRansac, Smsm,
    Wsac, WsacGe,
};
use thiserror::Error;

/// A name the registry does not know.
///
/// ```
/// let e = glm_extract::extractor("nope").err().unwrap();
/// assert!(e.to_string().contains("iepf"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown extractor {name:?}; known: {}", NAMES.join(", "))]
pub struct UnknownExtractor {
    /// The name that was asked for.
    pub name: String,
}

/// The one list of registered names and what each builds: `NAMES` and the match of
/// [`extractor`] are generated from it, so they cannot drift apart.
macro_rules! registry {
    ($($name:literal => $make:expr,)*) => {
        const NAMES: &[&str] = &[$($name),*];

        fn build(name: &str) -> Option<Box<dyn Extractor>> {
            Some(match name {
                $($name => Box::new($make),)*
                _ => return None,
            })
        }
    };
}

registry! {
    // Baselines (SPEC §2.4), in the order of thesis tables 3.1 and 5.4.
    "lt" => LineTracking::default(),
    "lt+clus" => Clus::new(LineTracking::default(), Default::default()),
    "iepf" => Iepf::default(),
    "rlf" => Rlf::default(),
    "smsm" => Smsm::default(),
    "ht" => HoughExtractor::default(),
    "ht+clus" => Clus::new(HoughExtractor::default(), Default::default()),
    "em" => EmExtractor::default(),
    "em+clus" => Clus::new(EmExtractor::default(), Default::default()),
    "ransac" => SequentialRansac::default(),
    "ransac+clus" => Clus::new(SequentialRansac::default(), Default::default()),
    // The thesis's own (SPEC §2.5–2.6) and the WSAC-GE ablations.
    "wsac" => Wsac::default(),
    "wsac-ge" => WsacGe::default(),
    "wsac-ge/window" => WsacGe::window_ablation(),
    "wsac-ge/no-penalty" => WsacGe::no_penalty_ablation(),
    "wsac-ge/no-similar" => WsacGe::no_similar_ablation(),
}

/// Every registered name, baselines first.
///
/// ```
/// assert!(glm_extract::names().contains(&"iepf"));
/// ```
pub fn names() -> &'static [&'static str] {
    NAMES
}

/// The extractor registered as `name`, with its default options.
///
/// ```
/// let e = glm_extract::extractor("lt").unwrap();
/// assert_eq!(e.name(), "lt");
/// ```
pub fn extractor(name: &str) -> Result<Box<dyn Extractor>, UnknownExtractor> {
    build(name).ok_or_else(|| UnknownExtractor {
        name: name.to_string(),
    })
}
