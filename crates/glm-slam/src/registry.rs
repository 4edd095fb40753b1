//! Matchers by name, for the command-line tools.
use crate::{
    Correlative, CorrelativeOptions, CorrelativeThen, GlmMatcher, Icp, LineInitOptions, LinesThen,
    PcaLorentz, ScanMatcher, Tangent,
};
use thiserror::Error;

/// Every registered matcher name.
pub const MATCHER_NAMES: &[&str] = &[
    "icp",
    "tangent",
    "pca-lorentz",
    "glm",
    "lines+icp",
    "lines+tangent",
    "lines+pca-lorentz",
    "lines+glm",
    "correlative",
    "correlative+pca-lorentz",
    "correlative+glm",
];

/// The matcher the Mapper uses unless told otherwise: plain `glm`, since the
/// Mapper's own hypotheses (identity, line map, correlative search) give it the
/// initial guesses the `lines+` and `correlative+` compositions would.
///
/// ```
/// assert!(glm_slam::MATCHER_NAMES.contains(&glm_slam::DEFAULT_MATCHER));
/// ```
pub const DEFAULT_MATCHER: &str = "glm";

/// The matcher name is not registered.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error(
    "unknown matcher {0:?} (known: icp, tangent, pca-lorentz, glm, lines+<any of these>, correlative, correlative+<any of the first four>)"
)]
pub struct UnknownMatcher(pub String);

/// The matcher registered under `name`, with default options.
///
/// ```
/// for name in glm_slam::MATCHER_NAMES {
///     assert_eq!(glm_slam::matcher(name).unwrap().name(), *name);
/// }
/// assert!(glm_slam::matcher("nope").is_err());
/// ```
pub fn matcher(name: &str) -> Result<Box<dyn ScanMatcher>, UnknownMatcher> {
    let local = |n: &str| -> Option<Box<dyn ScanMatcher>> {
        Some(match n {
            "icp" => Box::new(Icp::default()),
            "tangent" => Box::new(Tangent::default()),
            "pca-lorentz" => Box::new(PcaLorentz::default()),
            "glm" => Box::new(GlmMatcher::default()),
            _ => return None,
        })
    };
    if name == "correlative" {
        return Ok(Box::new(Correlative::default()));
    }
    if let Some(rest) = name.strip_prefix("correlative+") {
        if let Some(m) = local(rest) {
            return Ok(Box::new(CorrelativeThen::build(
                m,
                CorrelativeOptions::default(),
            )));
        }
    } else if let Some(rest) = name.strip_prefix("lines+") {
        if let Some(m) = local(rest) {
            return Ok(Box::new(LinesThen::build(m, LineInitOptions::default())));
        }
    } else if let Some(m) = local(name) {
        return Ok(m);
    }
    Err(UnknownMatcher(name.to_string()))
}
