//! Integration tests of glm-fit's single-line estimators (issue 2, item 6): exact
//! recovery on noise-free data, invariances (proptest), robustness to gross outliers,
//! covariance against Monte Carlo, the adaptive trial count, determinism, and
//! degenerate input. Each topic is one module under `tests/fit/`.
mod common;

#[path = "fit/behaviour.rs"]
mod behaviour;
#[path = "fit/covariance.rs"]
mod covariance;
#[path = "fit/degenerate.rs"]
mod degenerate;
#[path = "fit/determinism.rs"]
mod determinism;
#[path = "fit/properties.rs"]
mod properties;
#[path = "fit/recovery.rs"]
mod recovery;
#[path = "fit/robustness.rs"]
mod robustness;
#[path = "fit/trials.rs"]
mod trials;

use common::{add_noise, all_estimators, errors, line_points, outlier_scene};
use glm_fit::*;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

const DEG: f64 = PI / 180.0;
