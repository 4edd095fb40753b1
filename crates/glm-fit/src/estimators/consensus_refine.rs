//! Refinement of a sample consensus winner on its inliers (SPEC §1.3, thesis alg. 6,
//! step 5), and the inlier classification and bounding box it and the Hough transform
//! share.
use crate::{
    ConsensusOutcome, FitError, Line, LineFit, Moments, Point2, PointSet, Refinement, ResidualStats,
};

/// Indices of the points of positive weight with abs(e) < band.
pub(crate) fn classify(
    line: &Line,
    points: &[Point2],
    weights: Option<&[f64]>,
    band: f64,
    out: &mut Vec<usize>,
) {
    out.clear();
    let (s, c) = line.alpha().sin_cos();
    let r = line.r();
    for i in 0..points.len() {
        let (px, py) = points.xy(i);
        if weights.is_none_or(|w| w[i] > 0.0) && (px * c + py * s - r).abs() < band {
            out.push(i);
        }
    }
}

/// Bounding box `(x_min, y_min, x_max, y_max)` of the points of positive weight;
/// `(+∞, +∞, −∞, −∞)` when there is none.
pub(crate) fn positive_bounds<P: PointSet + ?Sized>(
    points: &P,
    weights: Option<&[f64]>,
) -> (f64, f64, f64, f64) {
    let (mut x0, mut y0, mut x1, mut y1) = (
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for i in 0..points.len() {
        let (px, py) = points.xy(i);
        if weights.is_none_or(|w| w[i] > 0.0) {
            x0 = x0.min(px);
            x1 = x1.max(px);
            y0 = y0.min(py);
            y1 = y1.max(py);
        }
    }
    (x0, y0, x1, y1)
}

/// WTLS on a subset of points (weights indexed like `points`).
pub(crate) fn fit_subset(
    points: &[Point2],
    weights: Option<&[f64]>,
    subset: &[usize],
) -> Result<(Line, Moments), FitError> {
    let Some(&first) = subset.first() else {
        return Err(FitError::TooFewPoints { needed: 2, got: 0 });
    };
    // Shift to the subset's mean for precision far from the origin.
    let (mut sx, mut sy) = (0.0, 0.0);
    for &i in subset {
        sx += points[i].x - points[first].x;
        sy += points[i].y - points[first].y;
    }
    let k = subset.len() as f64;
    let mut m = Moments::with_shift(points[first].x + sx / k, points[first].y + sy / k);
    for &i in subset {
        m.add(points[i].x, points[i].y, weights.map_or(1.0, |w| w[i]));
    }
    Ok((m.line()?, m))
}

/// Refines a consensus winner (shared by every configuration).
pub(crate) fn refine(
    refinement: &Refinement,
    points: &[Point2],
    weights: Option<&[f64]>,
    best: &ConsensusOutcome,
) -> Result<LineFit, FitError> {
    let band = best.evaluation.band;
    let mut inliers = Vec::new();
    classify(&best.line, points, weights, band, &mut inliers);
    match *refinement {
        Refinement::None => {
            let covariance_unit = fit_subset(points, weights, &inliers)
                .map(|(_, m)| m.covariance_unit(&best.line))
                .unwrap_or_else(|_| crate::Matrix2::from_element(f64::INFINITY));
            Ok(LineFit {
                line: best.line,
                covariance_unit,
                residuals: ResidualStats::of(&best.line, points, inliers.iter().copied()),
                inliers: Some(inliers),
                iterations: 1,
                converged: true,
            })
        }
        Refinement::Tls { max_rounds } => {
            // Invariant: `inliers` are the inliers of `line`, so they are the ones
            // reported.
            let mut line = best.line;
            let mut moments = None;
            let mut next = Vec::new();
            for _ in 0..max_rounds.max(1) {
                let Ok((l, m)) = fit_subset(points, weights, &inliers) else {
                    break; // keep the previous line (e.g. the inliers coincide)
                };
                line = l;
                moments = Some(m);
                classify(&line, points, weights, band, &mut next);
                let stable = next == inliers;
                std::mem::swap(&mut next, &mut inliers);
                if stable || inliers.len() < 2 {
                    break;
                }
            }
            let covariance_unit = match moments {
                Some(m) => m.covariance_unit(&line),
                None => crate::Matrix2::from_element(f64::INFINITY),
            };
            Ok(LineFit {
                line,
                covariance_unit,
                residuals: ResidualStats::of(&line, points, inliers.iter().copied()),
                inliers: Some(inliers),
                iterations: 1,
                converged: true,
            })
        }
        Refinement::Irls(irls) => irls.fit_from(points, weights, best.line),
    }
}
