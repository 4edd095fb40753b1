//! Extractors by name, for glm-eval and the CLI (SPEC §2.4–2.6, §4).
//!
//! Every name maps to one configuration with the documented defaults.
use crate::{
    Clus, EmExtractor, Extractor, HoughExtractor, Iepf, LineTracking, OptionsError, Rlf,
    SequentialRansac, Smsm, Wsac, WsacGe, WsacGeOptions, WsacOptions,
};
use thiserror::Error;

/// Why [`extractor`] could not build an extractor.
///
/// ```
/// let e = glm_extract::extractor("nope").err().unwrap();
/// assert!(matches!(e, glm_extract::RegistryError::Unknown { .. }));
/// assert!(e.to_string().contains("wsac-ge"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum RegistryError {
    /// No extractor has this name.
    #[error("unknown extractor {name:?}; known: {}", NAMES.join(", "))]
    Unknown {
        /// The name asked for.
        name: String,
    },
    /// The configuration registered under this name is invalid.
    #[error("extractor {name}: {source}")]
    Invalid {
        /// The registry name.
        name: String,
        /// The invalid option.
        source: OptionsError,
    },
}

/// The one list of registered names and what each builds: `NAMES` and the match of
/// [`extractor`] are generated from it, so they cannot drift apart.
macro_rules! registry {
    ($($name:literal => $make:expr,)*) => {
        const NAMES: &[&str] = &[$($name),*];

        fn build(name: &str) -> Option<Result<Box<dyn Extractor>, OptionsError>> {
            Some(match name {
                $($name => {
                    fn make() -> Result<Box<dyn Extractor>, OptionsError> {
                        Ok(Box::new($make?))
                    }
                    make()
                })*
                _ => return None,
            })
        }
    };
}

registry! {
    // Baselines (SPEC §2.4), in the order of thesis tables 3.1 and 5.4.
    "lt" => LineTracking::new(Default::default()),
    "lt+clus" => Clus::new(LineTracking::new(Default::default())?, Default::default()),
    "iepf" => Iepf::new(Default::default()),
    "rlf" => Rlf::new(Default::default()),
    "smsm" => Smsm::new(Default::default()),
    "ht" => HoughExtractor::new(Default::default()),
    "ht+clus" => Clus::new(HoughExtractor::new(Default::default())?, Default::default()),
    "em" => EmExtractor::new(Default::default()),
    "em+clus" => Clus::new(EmExtractor::new(Default::default())?, Default::default()),
    "ransac" => SequentialRansac::new(Default::default()),
    "ransac+clus" => Clus::new(SequentialRansac::new(Default::default())?, Default::default()),
    // The thesis's own (SPEC §2.5–2.6) and the WSAC-GE ablations.
    // `…/thesis`: the algorithms as the thesis writes them, every extension off.
    "wsac" => Wsac::new(Default::default()),
    "wsac/thesis" => Wsac::named("wsac/thesis", WsacOptions::thesis()),
    "wsac-ge" => WsacGe::new(Default::default()),
    "wsac-ge/thesis" => WsacGe::named("wsac-ge/thesis", WsacGeOptions::thesis()),
    "wsac-ge/window" => Ok(WsacGe::window_ablation()),
    "wsac-ge/no-penalty" => Ok(WsacGe::no_penalty_ablation()),
    "wsac-ge/no-similar" => Ok(WsacGe::no_similar_ablation()),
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
pub fn extractor(name: &str) -> Result<Box<dyn Extractor>, RegistryError> {
    match build(name) {
        None => Err(RegistryError::Unknown {
            name: name.to_string(),
        }),
        Some(made) => made.map_err(|source| RegistryError::Invalid {
            name: name.to_string(),
            source,
        }),
    }
}
