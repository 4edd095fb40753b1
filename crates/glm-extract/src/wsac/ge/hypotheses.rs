//! Hypothesis generators of WSAC-GE's addition test (SPEC §2.6, thesis §4.5,
//! algorithm 12 and the static window).
use super::{GeScratch, WsacGe};
use glm_fit::NormalLine;
use glm_fit::{GlmRng, MsacCost, SoaPoints};
use rand::RngExt;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// How WSAC-GE proposes a new line for the addition test (SPEC §2.6, thesis §4.5).
///
/// ```
/// use glm_extract::Hypotheses;
/// assert!(matches!(Hypotheses::default(), Hypotheses::Points { .. }));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Hypotheses {
    /// Algorithm 12: k₁ uniform over the valid points, k₂ = round(N(k₁, σ_k))
    /// clamped to the valid points, k₂ ≠ k₁; the line through p_k₁ and p_k₂.
    Points {
        /// σ_k, in valid points (beams that returned). Default 8.
        sigma_k: f64,
    },
    /// Thesis §4.5.2: a random start, `window` consecutive valid points, and the best
    /// MSAC line of `trials` random pairs in that window.
    Window {
        /// t_l, points in the window. Default 10.
        window: usize,
        /// Random pairs tried in the window. Default 20.
        trials: usize,
        /// MSAC threshold t (m): cost Σ min(e², t²). Default 0.06 m (3σ).
        threshold: f64,
    },
}

impl Default for Hypotheses {
    fn default() -> Self {
        Hypotheses::Points { sigma_k: 8.0 }
    }
}

impl Hypotheses {
    /// The static-window generator with its defaults.
    ///
    /// ```
    /// assert!(matches!(glm_extract::Hypotheses::window(), glm_extract::Hypotheses::Window { window: 10, .. }));
    /// ```
    pub fn window() -> Hypotheses {
        Hypotheses::Window {
            window: 10,
            trials: 20,
            threshold: 0.06,
        }
    }
}

impl WsacGe {
    /// A hypothesis (algorithm 12 or the static window).
    pub(super) fn hypothesis(&self, sc: &GeScratch, rng: &mut GlmRng) -> Option<NormalLine> {
        let n = sc.px.len();
        let (px, py) = (&sc.px, &sc.py);
        let sin2_lambda = self.options.common.min_grazing_angle.max(0.0).sin().powi(2);
        let grazing = |h: &NormalLine, a: usize, b: usize| {
            h.grazing(0.5 * (px[a] + px[b]), 0.5 * (py[a] + py[b]), sin2_lambda)
        };
        match self.options.hypotheses {
            Hypotheses::Points { sigma_k } => {
                // A pair the sensor would see at grazing incidence is drawn again
                // (a few times): it is not a hypothesis of a readable surface.
                for _ in 0..4 {
                    let k1 = rng.random_range(0..n);
                    let mut k2 = k1;
                    for _ in 0..8 {
                        let z: f64 = rng.sample(StandardNormal);
                        let k = (k1 as f64 + sigma_k * z).round();
                        // On a 360° scan the first readings' neighbours include the
                        // last ones: k₂ wraps around instead of being clamped.
                        k2 = if sc.wraps {
                            k.rem_euclid(n as f64) as usize
                        } else {
                            k.clamp(0.0, (n - 1) as f64) as usize
                        };
                        if k2 != k1 {
                            break;
                        }
                    }
                    if k2 == k1 {
                        k2 = if k1 + 1 < n { k1 + 1 } else { k1 - 1 };
                    }
                    let h = NormalLine::through(px[k1], py[k1], px[k2], py[k2])?;
                    if !grazing(&h, k1, k2) {
                        return Some(h);
                    }
                }
                None
            }
            Hypotheses::Window {
                window,
                trials,
                threshold,
            } => {
                let w = window.min(n);
                let start = rng.random_range(0..=n - w);
                let msac = MsacCost { threshold };
                let Ok(win) = SoaPoints::new(&px[start..start + w], &py[start..start + w]) else {
                    return None;
                };
                let mut best: Option<(NormalLine, f64)> = None;
                for _ in 0..trials {
                    let a = rng.random_range(0..w);
                    let mut b = rng.random_range(0..w - 1);
                    if b >= a {
                        b += 1;
                    }
                    let (a, b) = (start + a, start + b);
                    let Some(h) = NormalLine::through(px[a], py[a], px[b], py[b]) else {
                        continue;
                    };
                    if grazing(&h, a, b) {
                        continue;
                    }
                    let cost = msac.cost_of(&h, &win);
                    if best.is_none_or(|(_, c)| cost < c) {
                        best = Some((h, cost));
                    }
                }
                best.map(|b| b.0)
            }
        }
    }
}
