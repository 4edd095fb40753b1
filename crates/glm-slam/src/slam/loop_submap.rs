//! Loop verification against a submap (SPEC §5; the scan-to-submap loop closure of
//! Cartographer): a keyframe that revisits a corridor the other way round shares only
//! the side walls with the earlier keyframe of a 180° front laser, but the scans taken
//! before and after that one, looking the way the current one looks, saw the rest.
//! The earlier keyframe's neighbours within [`crate::LoopOptions::submap_path`] of
//! path are merged in its frame (placed by the graph, locally the chain) and the
//! current keyframe is searched and refined against them.
use super::GraphSlam;
use super::LoopRejection;
use super::loops::{Verified, three_sigma};
use crate::submap::SubmapHistory;
use crate::{Keyframe, SubmapOptions, fitness};
use glm_extract::Scan;
use glm_fit::Pose2;
use nalgebra::Matrix3;
use std::sync::Arc;

impl GraphSlam {
    /// The keyframes within `submap_path` of path of node `j`, nearest first,
    /// merged with `j`'s own in its frame; `None` when it has no such neighbour.
    fn loop_submap(&self, j: usize) -> Option<Keyframe> {
        let reach = self.options.loops.submap_path;
        let pj = self.nodes[j].path;
        let near = |i: &usize| (self.nodes[*i].path - pj).abs() <= reach;
        let before = (0..j).rev().take_while(near);
        let after = (j + 1..self.nodes.len()).take_while(near);
        let mut ids: Vec<usize> = before.chain(after).collect();
        ids.sort_by_key(|&i| (i.abs_diff(j), i));
        if ids.is_empty() {
            return None;
        }
        let scans = ids
            .iter()
            .map(|&i| (Arc::clone(&self.nodes[i].keyframe), self.graph.pose(i)))
            .collect();
        let options = SubmapOptions {
            scans: ids.len() + 1,
            ..SubmapOptions::default()
        };
        SubmapHistory::from_scans(scans).build(
            &self.nodes[j].keyframe,
            &self.graph.pose(j),
            &options,
            &self.options.mapper.keyframe,
        )
    }

    /// Verifies the loop `j → k` (covariance `cov` of the estimate's `j_from_k`)
    /// against `j`'s submap: a correlative search over the estimate's 3σ refined by
    /// the mapper's matcher, stable, at least [`crate::LoopOptions::submap_fitness`] of
    /// `k`'s points on the submap, not degenerate and consistent with `cov`.
    pub(super) fn verify_against_submap(&self, j: usize, k: usize, cov: &Matrix3<f64>) -> Verified {
        let o = &self.options.loops;
        let rk = &self.nodes[k].keyframe;
        let guess = self.graph.pose(j).inverse() * self.graph.pose(k);
        if glm_fit::wrap_angle(guess.theta()).abs() < o.submap_min_turn {
            return (Err(LoopRejection::Unfit), 0.0);
        }
        let d = self.options.mapper.hypotheses.fitness_distance;
        let (wt, wr) = three_sigma(cov);
        // Corrections beyond `submap_max_correction` are refused anyway: the
        // window need not cover more than the loops' base window.
        let wt = wt.min(
            o.correlative
                .window_translation
                .max(o.submap_max_correction),
        );
        let search = self.searches.covering(wt, wr);
        let Some(sub) = self.loop_submap(j) else {
            return (Err(LoopRejection::NoMatch), 0.0);
        };
        let a = match self.search_then_refine(search, &sub, rk, guess) {
            Ok(a) => a,
            Err(e) => return (Err(e), 0.0),
        };
        let fit = fitness(&sub, rk, &a.pose, d);
        if fit < o.submap_fitness {
            return (Err(LoopRejection::Unfit), fit);
        }
        if a.is_degenerate() {
            return (Err(LoopRejection::Degenerate), fit);
        }
        if see_through(&sub, &self.kept[k].0, &a.pose) > o.submap_see_through {
            return (Err(LoopRejection::Unfit), fit);
        }
        (self.consistent(cov, &guess, &a).map(|c| (a.pose, c)), fit)
    }
}

/// Readings of `scan` that pass more than this behind a submap point they should
/// have hit (metres).
const SEE_THROUGH_MARGIN: f64 = 0.3;

/// The share of `sub`'s points in front of `scan`'s sensor (placed at
/// `sub_from_scan`) that one of its valid beams passes beyond by more than
/// [`SEE_THROUGH_MARGIN`]: free space where the submap has a surface. A wrong
/// alignment puts walls where the current scan sees through; a right one only
/// what moved.
fn see_through(sub: &Keyframe, scan: &Scan, sub_from_scan: &Pose2) -> f64 {
    let g = scan.geometry();
    if scan.is_empty() || g.angle_increment == 0.0 {
        return 0.0;
    }
    let scan_from_sub = sub_from_scan.inverse();
    let (mut seen, mut through) = (0usize, 0usize);
    for (&x, &y) in sub.x().iter().zip(sub.y()) {
        let q = scan_from_sub * glm_fit::Point2::new(x, y);
        let rho = q.x.hypot(q.y);
        let b = ((q.y.atan2(q.x) - g.angle_min) / g.angle_increment).round();
        if rho < 0.1 || b < 0.0 || b >= scan.len() as f64 {
            continue;
        }
        let i = b as usize;
        if !scan.is_valid(i) {
            continue;
        }
        seen += 1;
        through += (scan.range(i) > rho + SEE_THROUGH_MARGIN) as usize;
    }
    if seen == 0 {
        return 1.0;
    }
    through as f64 / seen as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use glm_extract::ScanGeometry;
    use glm_fit::Point2;

    /// A wall at x = `x` seen by a 181-beam front laser.
    fn wall_scan(x: f64) -> Scan {
        let g = ScanGeometry {
            angle_min: -std::f64::consts::FRAC_PI_2,
            angle_increment: 1f64.to_radians(),
            range_min: 0.0,
            range_max: 30.0,
        };
        let ranges = (0..181)
            .map(|i| {
                let a = g.angle_min + i as f64 * g.angle_increment;
                if a.cos() > 0.3 { x / a.cos() } else { f64::NAN }
            })
            .collect();
        Scan::new(g, ranges).unwrap()
    }

    #[test]
    fn a_scan_that_sees_through_the_submap_is_flagged() {
        let pts: Vec<Point2> = (0..41)
            .map(|i| Point2::new(2.0, -1.0 + 0.05 * i as f64))
            .collect();
        let sub = Keyframe::from_scan(&Scan::from_points(&pts).unwrap());
        // The same wall: nothing seen through.
        assert_eq!(see_through(&sub, &wall_scan(2.0), &Pose2::identity()), 0.0);
        // Beams reaching 3 m pass 1 m behind every submap point in view.
        assert_eq!(see_through(&sub, &wall_scan(3.0), &Pose2::identity()), 1.0);
        // A wall in front of the submap's hides it: occlusion, not free space.
        assert_eq!(see_through(&sub, &wall_scan(1.5), &Pose2::identity()), 0.0);
        // The scan placed 1 m back sees the submap's wall where it has its own.
        let back = Pose2::new(-1.0, 0.0, 0.0);
        assert_eq!(see_through(&sub, &wall_scan(3.0), &back), 0.0);
    }
}
