//! Options of the correlative matcher (SPEC §5): the search window, the rasters'
//! resolution and field σ, the pyramid depth, and the score surface's neighbourhood.
use crate::LocalOptions;
use crate::options::{OptionsError, at_least, non_negative, positive, unit};

/// Options of [`Correlative`].
///
/// ```
/// let o = glm_slam::CorrelativeOptions::default();
/// assert_eq!(o.window_translation, 2.0);
/// assert!(o.validate().is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrelativeOptions {
    /// Half-width of the translation window around the guess, in x and in y
    /// (metres). Default 2 m.
    pub window_translation: f64,
    /// Half-width of the rotation window around the guess (radians). Default 90°.
    pub window_rotation: f64,
    /// Cell size of the finest raster (metres); the translation step of the search.
    /// Default 0.05 m.
    pub resolution: f64,
    /// σ of the likelihood field around each reference point (metres). Default 0.1 m.
    pub sigma: f64,
    /// Levels of the raster pyramid (level `h` holds the maximum over blocks of
    /// 2^h × 2^h cells); at least 1. Default 6.
    pub depth: usize,
    /// Points farther than this from their sensor are ignored (metres); bounds the
    /// rasters. Default 20 m.
    pub max_range: f64,
    /// Rotation step (radians); 0 picks `resolution / r₉₀` (the 90th-percentile
    /// range of the current points: those move at most about one cell per step),
    /// clamped to [0.1°, 1°]. Default 0.
    pub angular_step: f64,
    /// Poses whose score (the mean likelihood-field value of the current points, in
    /// [0, 1]) is below this are not matches. Default 0.1.
    pub min_score: f64,
    /// Current points closer than this to the previous kept point (in scan order)
    /// are not scored (metres; 0 keeps all): dense returns add time, not
    /// information. Default 0.1 m.
    pub point_spacing: f64,
    /// Half-width, in steps, of the neighbourhood of the best pose whose scores give
    /// the covariance. Default 3.
    pub covariance_steps: usize,
    /// Inlier distance, degeneracy ratio and minimum point count of the final
    /// assessment (the other fields are unused).
    pub local: LocalOptions,
}

impl Default for CorrelativeOptions {
    fn default() -> Self {
        CorrelativeOptions {
            window_translation: 2.0,
            window_rotation: 90f64.to_radians(),
            resolution: 0.05,
            sigma: 0.1,
            depth: 6,
            max_range: 20.0,
            angular_step: 0.0,
            min_score: 0.1,
            point_spacing: 0.1,
            covariance_steps: 3,
            local: LocalOptions::default(),
        }
    }
}

impl CorrelativeOptions {
    /// Checks every field: windows non-negative (rotation at most π), `resolution`,
    /// `sigma` (at most 10 × `resolution`) and `max_range` positive, `depth` in 1..=12, `angular_step`
    /// non-negative (at most 2^20 steps in the rotation window), `min_score` in [0, 1], the translation window at most 1000 and
    /// `max_range` at most 4000 cells of `resolution` (bounded raster memory), and the
    /// local options.
    ///
    /// ```
    /// let o = glm_slam::CorrelativeOptions { resolution: 0.0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "resolution");
    /// let wide = glm_slam::CorrelativeOptions { window_translation: 60.0, ..Default::default() };
    /// assert_eq!(wide.validate().unwrap_err().field, "window_translation");
    /// let far = glm_slam::CorrelativeOptions { max_range: 250.0, ..Default::default() };
    /// assert_eq!(far.validate().unwrap_err().field, "max_range");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        non_negative("window_translation", self.window_translation)?;
        non_negative("window_rotation", self.window_rotation)?;
        if self.window_rotation > std::f64::consts::PI {
            return Err(OptionsError::new("window_rotation", "must be at most π"));
        }
        positive("resolution", self.resolution)?;
        positive("sigma", self.sigma)?;
        if self.sigma > 10.0 * self.resolution {
            return Err(OptionsError::new(
                "sigma",
                "must be at most 10 × resolution (the field's kernel is 3σ wide)",
            ));
        }
        at_least("depth", self.depth, 1)?;
        if self.depth > 12 {
            return Err(OptionsError::new("depth", "must be at most 12"));
        }
        positive("max_range", self.max_range)?;
        non_negative("angular_step", self.angular_step)?;
        if self.angular_step > 0.0 && self.window_rotation / self.angular_step > MAX_ROTATION_STEPS
        {
            return Err(OptionsError::new(
                "angular_step",
                "gives more than 2^20 rotations either way of the guess",
            ));
        }
        unit("min_score", self.min_score)?;
        non_negative("point_spacing", self.point_spacing)?;
        // The search rasters span the reference's extent plus a zero margin of twice
        // the window on every side: these two bounds keep them within a few hundred MB.
        if self.window_translation / self.resolution > MAX_WINDOW_CELLS {
            return Err(OptionsError::new(
                "window_translation",
                "is more than 1000 cells of `resolution`",
            ));
        }
        if self.max_range / self.resolution > MAX_RANGE_CELLS {
            return Err(OptionsError::new(
                "max_range",
                "is more than 4000 cells of `resolution`",
            ));
        }
        self.local.validate().map_err(|e| e.within("local"))
    }
}

/// Largest translation window, in cells of `resolution`, that
/// [`CorrelativeOptions::validate`] accepts.
const MAX_WINDOW_CELLS: f64 = 1000.0;
/// Most rotation steps either way of the guess that [`CorrelativeOptions::validate`]
/// accepts (the automatic step gives at most 1800).
const MAX_ROTATION_STEPS: f64 = (1u32 << 20) as f64;
/// Largest `max_range`, in cells of `resolution`, that [`CorrelativeOptions::validate`]
/// accepts.
const MAX_RANGE_CELLS: f64 = 4000.0;
