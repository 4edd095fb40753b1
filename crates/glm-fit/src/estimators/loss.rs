//! Robust loss functions ρ and their IRLS weights w(e) = ψ(e)/e (SPEC §1.2,
//! thesis §2.7 and table 2.3).
use serde::{Deserialize, Serialize};

/// Huber's tuning constant for 95 % efficiency under Gaussian noise.
///
/// ```
/// assert_eq!(glm_fit::RobustLoss::huber(), glm_fit::RobustLoss::Huber { k: glm_fit::HUBER_K });
/// ```
pub const HUBER_K: f64 = 1.345;
/// Beaton–Tukey (biweight) tuning constant for 95 % efficiency.
///
/// ```
/// assert_eq!(glm_fit::tukey_weight(glm_fit::TUKEY_K, glm_fit::TUKEY_K), 0.0);
/// ```
pub const TUKEY_K: f64 = 4.685;
/// Cauchy (Lorentzian) tuning constant for 95 % efficiency.
///
/// ```
/// assert_eq!(glm_fit::RobustLoss::cauchy().weight(glm_fit::CAUCHY_K), 0.5);
/// ```
pub const CAUCHY_K: f64 = 2.385;

/// A robust loss with its tuning constant `k`; residuals `e` are already divided by
/// the scale σ.
///
/// ```
/// use glm_fit::RobustLoss;
/// let t = RobustLoss::tukey();
/// assert_eq!(t.weight(0.0), 1.0);
/// assert_eq!(t.weight(5.0), 0.0); // beyond k = 4.685
/// assert!((RobustLoss::huber().weight(2.69) - 0.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum RobustLoss {
    /// Least squares: ρ = e², w = 1.
    LeastSquares,
    /// Huber: quadratic inside k, linear outside.
    Huber {
        /// Tuning constant (default [`HUBER_K`]).
        k: f64,
    },
    /// Beaton–Tukey biweight: redescending, zero weight beyond k.
    Tukey {
        /// Tuning constant (default [`TUKEY_K`]).
        k: f64,
    },
    /// Cauchy / Lorentzian.
    Cauchy {
        /// Tuning constant (default [`CAUCHY_K`]).
        k: f64,
    },
}

impl RobustLoss {
    /// Huber with k = 1.345.
    ///
    /// ```
    /// assert_eq!(glm_fit::RobustLoss::huber().weight(1.0), 1.0);
    /// ```
    pub fn huber() -> Self {
        RobustLoss::Huber { k: HUBER_K }
    }

    /// Beaton–Tukey with k = 4.685.
    ///
    /// ```
    /// assert_eq!(glm_fit::RobustLoss::tukey().weight(4.7), 0.0);
    /// ```
    pub fn tukey() -> Self {
        RobustLoss::Tukey { k: TUKEY_K }
    }

    /// Cauchy with k = 2.385.
    ///
    /// ```
    /// assert_eq!(glm_fit::RobustLoss::cauchy().weight(0.0), 1.0);
    /// ```
    pub fn cauchy() -> Self {
        RobustLoss::Cauchy { k: CAUCHY_K }
    }

    /// The objective ρ(e) of SPEC §1.2's table.
    ///
    /// ```
    /// use glm_fit::RobustLoss;
    /// let k = 4.685f64;
    /// assert!((RobustLoss::tukey().rho(10.0) - k * k / 6.0).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn rho(&self, e: f64) -> f64 {
        let a = e.abs();
        match *self {
            RobustLoss::LeastSquares => e * e,
            RobustLoss::Huber { k } => {
                if a <= k {
                    e * e / 2.0
                } else {
                    k * a - k * k / 2.0
                }
            }
            RobustLoss::Tukey { k } => {
                if a <= k {
                    let u = 1.0 - (e / k).powi(2);
                    k * k / 6.0 * (1.0 - u * u * u)
                } else {
                    k * k / 6.0
                }
            }
            RobustLoss::Cauchy { k } => k * k / 2.0 * (1.0 + (e / k).powi(2)).ln(),
        }
    }

    /// The IRLS weight w(e) = ψ(e)/e of SPEC §1.2's table, in [0, 1].
    ///
    /// ```
    /// use glm_fit::RobustLoss;
    /// assert_eq!(RobustLoss::LeastSquares.weight(100.0), 1.0);
    /// assert!((RobustLoss::huber().weight(-2.69) - 0.5).abs() < 1e-12);
    /// ```
    #[inline]
    pub fn weight(&self, e: f64) -> f64 {
        let a = e.abs();
        match *self {
            RobustLoss::LeastSquares => 1.0,
            RobustLoss::Huber { k } => {
                if a <= k {
                    1.0
                } else {
                    k / a
                }
            }
            RobustLoss::Tukey { k } => {
                if a <= k {
                    let u = 1.0 - (e / k).powi(2);
                    u * u
                } else {
                    0.0
                }
            }
            RobustLoss::Cauchy { k } => 1.0 / (1.0 + (e / k).powi(2)),
        }
    }
}

/// The Beaton–Tukey weight `w_T(e) = (1 − (e/k)²)²` for `abs(e) ≤ k`, else 0, used
/// directly by the consensus extractors (WSAC, WSAC-GE).
///
/// ```
/// assert_eq!(glm_fit::tukey_weight(0.0, 4.685), 1.0);
/// assert_eq!(glm_fit::tukey_weight(-4.7, 4.685), 0.0);
/// ```
#[inline]
pub fn tukey_weight(e: f64, k: f64) -> f64 {
    let u = e / k;
    if u.abs() <= 1.0 {
        let v = 1.0 - u * u;
        v * v
    } else {
        0.0
    }
}
