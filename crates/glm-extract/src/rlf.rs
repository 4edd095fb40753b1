//! RLF, recursive line fitting, SPEC §2.4: IEPF whose reference line is the TLS fit
//! of the set instead of the chord. When the fit is worst at an end point the set is
//! split where the chord is worst, so every split makes progress.
use crate::iepf::{Reference, Scratch, extract_split};
use crate::{Extractor, IepfOptions, LineMap, OptionsError, Scan};
use glm_fit::GlmRng;
use std::cell::RefCell;

/// The RLF extractor (registry name `rlf`); options as [`IepfOptions`].
///
/// ```
/// use glm_extract::{Extractor, Rlf, Scan};
/// use glm_fit::Point2;
/// let mut pts: Vec<_> = (0..20).map(|i| Point2::new(0.1 * i as f64, 1.0)).collect();
/// pts.extend((1..=30).map(|i| Point2::new(2.0, 1.0 - 0.1 * i as f64)));
/// let map = Rlf::default().extract(&Scan::from_points(&pts).unwrap(), &mut glm_fit::rng_from_seed(0));
/// assert_eq!(map.len(), 2);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rlf {
    /// The options.
    options: IepfOptions,
}

impl Rlf {
    /// Rlf with `options`, validated ([`IepfOptions::validate`]).
    ///
    /// ```
    /// use glm_extract::{Rlf, IepfOptions};
    /// let e = Rlf::new(IepfOptions::default()).unwrap();
    /// assert_eq!(e.options().t, 0.05);
    /// assert!(Rlf::new(IepfOptions { max_spread: 0.0, ..Default::default() }).is_err());
    /// ```
    pub fn new(options: IepfOptions) -> Result<Self, OptionsError> {
        options.validate()?;
        Ok(Rlf { options })
    }

    /// The options.
    ///
    /// ```
    /// assert_eq!(glm_extract::Rlf::default().options().t, 0.05);
    /// ```
    pub fn options(&self) -> &IepfOptions {
        &self.options
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

impl Extractor for Rlf {
    fn name(&self) -> &str {
        "rlf"
    }

    fn extract_into(&self, scan: &Scan, _rng: &mut GlmRng, out: &mut LineMap) {
        extract_split(scan, &self.options, Reference::Fit, &SCRATCH, out);
    }
}
