//! Extractors by name, for glm-eval and the CLI (SPEC §2.4–2.6, §4).
//!
//! Every name maps to one configuration with the documented defaults. The WSAC
//! engineer owns the block marked `WSAC` below (names and match arms).
use crate::{Extractor, Iepf, LineTracking, Rlf};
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
    "lt", "iepf",
    "rlf",
    // WSAC (issue 5): add "wsac", "wsac-ge", "wsac-ge/window", "wsac-ge/no-penalty",
    // "wsac-ge/no-similar" here.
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
        // WSAC (issue 5): match arms for the WSAC names go here.
        // END WSAC
        _ => {
            return Err(UnknownExtractor {
                name: name.to_string(),
            });
        }
    };
    Ok(e)
}
