//! Extractors by name, for glm-eval and the CLI (SPEC §2.4–2.6, §4).
//!
//! Every name maps to one configuration with the documented defaults. The WSAC
//! engineer owns the block marked `WSAC` below (names and match arms).
use crate::{
    Clus, EmExtractor, Extractor, HoughExtractor, Iepf, LineTracking, Rlf, SequentialRansac, Smsm,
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

const NAMES: &[&str] = &[
    // Baselines (issue 4).
    "lt",
    "lt+clus",
    "iepf",
    "rlf",
    "smsm",
    "ht",
    "ht+clus",
    "em",
    "em+clus",
    "ransac",
    "ransac+clus",
    // WSAC (issue 5): add "wsac", "wsac-ge", "wsac-ge/window", "wsac-ge/no-penalty",
    // "wsac-ge/no-similar" here.
    "wsac",
    "wsac-ge",
    "wsac-ge/window",
    "wsac-ge/no-penalty",
    "wsac-ge/no-similar",
    // END WSAC
];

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
    let e: Box<dyn Extractor> = match name {
        // Baselines (issue 4).
        "lt" => Box::new(LineTracking::default()),
        "iepf" => Box::new(Iepf::default()),
        "rlf" => Box::new(Rlf::default()),
        "lt+clus" => Box::new(Clus::new(LineTracking::default(), Default::default())),
        "smsm" => Box::new(Smsm::default()),
        "ht" => Box::new(HoughExtractor::default()),
        "ht+clus" => Box::new(Clus::new(HoughExtractor::default(), Default::default())),
        "em" => Box::new(EmExtractor::default()),
        "em+clus" => Box::new(Clus::new(EmExtractor::default(), Default::default())),
        "ransac" => Box::new(SequentialRansac::default()),
        "ransac+clus" => Box::new(Clus::new(SequentialRansac::default(), Default::default())),
        // WSAC (issue 5): match arms for the WSAC names go here.
        "wsac" => Box::new(crate::Wsac::default()),
        "wsac-ge" => Box::new(crate::WsacGe::default()),
        "wsac-ge/window" => Box::new(crate::WsacGe::window_ablation()),
        "wsac-ge/no-penalty" => Box::new(crate::WsacGe::no_penalty_ablation()),
        "wsac-ge/no-similar" => Box::new(crate::WsacGe::no_similar_ablation()),
        // END WSAC
        _ => {
            return Err(UnknownExtractor {
                name: name.to_string(),
            });
        }
    };
    Ok(e)
}
