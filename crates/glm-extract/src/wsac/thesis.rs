//! The thesis's algorithms as written (SPEC §2.5–2.6, thesis alg. 9–13): WSAC and
//! WSAC-GE with every extension beyond the thesis switched off, registered as
//! `wsac/thesis` and `wsac-ge/thesis` beside the extended defaults.
//!
//! Off: the second and later gather/association passes (`passes = 1`), the incidence
//! cut and grazing-hypothesis rejection (`min_grazing_angle = 0`), the laser's error
//! model in the refinement (`refine.along_beam`), the see-through cut,
//! the step test, the `max_r_std`/`max_alpha_std` reporting gates, segment splitting
//! (one map line per fitted line, its segment spanning all its points), and WSAC's
//! density and misalignment gates and WSAC-GE's penalty density gate and merging of
//! similar refined lines. Kept (they are the thesis's own parameters): the window,
//! slide, trials, c_min, band, σ, Tukey k, SLD and the minimum segment size of WSAC;
//! t_c, n_t, the point hypotheses, the segment penalty (n_min, N_min, k_p) and the
//! similar-hypothesis rejection of WSAC-GE.
use super::{WsacCommon, WsacGeOptions, WsacOptions};

/// [`WsacCommon`] with every extension off, keeping `base`'s thesis parameters.
fn literal(base: WsacCommon) -> WsacCommon {
    WsacCommon {
        passes: 1,
        min_grazing_angle: 0.0,
        max_alpha_std: f64::INFINITY,
        max_r_std: f64::INFINITY,
        see_through_margin: f64::INFINITY,
        step_sigmas: f64::INFINITY,
        split_segments: false,
        own_piece_fits: false,
        sensor: super::SensorModel::Fixed,
        grow_ends: false,
        refine: super::RefineOptions {
            along_beam: false,
            ..base.refine
        },
        ..base
    }
}

impl WsacOptions {
    /// The options of WSAC as the thesis writes it (SPEC §2.5): the defaults' thesis
    /// parameters with every extension off (module docs).
    ///
    /// ```
    /// let o = glm_extract::WsacOptions::thesis();
    /// assert_eq!((o.common.passes, o.common.split_segments), (1, false));
    /// assert_eq!((o.min_segment_density, o.max_misalignment), (0.0, f64::INFINITY));
    /// assert!(o.validate().is_ok());
    /// ```
    pub fn thesis() -> WsacOptions {
        let d = WsacOptions::default();
        WsacOptions {
            max_misalignment: f64::INFINITY,
            min_segment_density: 0.0,
            common: literal(d.common),
            ..d
        }
    }
}

impl WsacGeOptions {
    /// The options of WSAC-GE as the thesis writes it (SPEC §2.6): the defaults'
    /// thesis parameters with every extension off (module docs).
    ///
    /// ```
    /// let o = glm_extract::WsacGeOptions::thesis();
    /// assert_eq!((o.common.passes, o.merge_similar, o.penalty_min_density), (1, false, 0.0));
    /// assert!(o.penalty && o.reject_similar);
    /// assert!(o.validate().is_ok());
    /// ```
    pub fn thesis() -> WsacGeOptions {
        let d = WsacGeOptions::default();
        WsacGeOptions {
            penalty_min_density: 0.0,
            merge_similar: false,
            common: literal(d.common),
            ..d
        }
    }
}
