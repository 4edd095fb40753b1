//! The local submap of the Mapper's decision rule (SPEC §5; issue 14; the local
//! submaps of Cartographer and Olson 2009): the points and GLM lines of the last
//! accepted scans, placed by the chain's own estimates in the previous scan's
//! frame, so that corridor ends, doors and walls the previous scan no longer sees
//! still constrain the motion along a corridor.
use crate::options::{OptionsError, at_least, non_negative};
use crate::{Keyframe, KeyframeOptions};
use glm_extract::{LineMap, Scan};
use glm_fit::{Matrix2, Point2, Pose2};
use std::collections::{HashSet, VecDeque};
use std::sync::Arc;

/// Options of the local submap.
///
/// ```
/// let o = glm_slam::SubmapOptions::default();
/// assert!(o.validate().is_ok());
/// assert!(!glm_slam::SubmapOptions { scans: 1, ..o }.is_on());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubmapOptions {
    /// Scans in the submap, the previous scan included: the previous scan and up to
    /// `scans − 1` earlier ones, linked to it by accepted motions. 1: the previous
    /// scan alone (no submap, the pairwise rule). Default 3.
    pub scans: usize,
    /// An earlier scan joins the submap only when its position is at least this far
    /// from the newest earlier scan in it (metres); 0 keeps every accepted scan.
    /// Default 0 m.
    pub spacing: f64,
    /// Voxel size of the earlier scans' points (metres): an earlier point is dropped
    /// when its cell (of the previous scan's frame) already holds a point of the
    /// previous scan or of a newer earlier scan; 0 keeps every point. Default
    /// 0.05 m.
    pub voxel: f64,
    /// Refine the hypotheses against the submap (true) or against the previous scan
    /// alone (false). Default false.
    pub refine: bool,
    /// Measure the fitness against the submap (true) or the previous scan (false).
    /// Default true.
    pub fitness: bool,
    /// Run the correlative search against the submap (true) or the previous scan
    /// (false). Default false.
    pub search: bool,
    /// The prior refined against the submap competes as one more hypothesis
    /// ([`crate::Hypothesis::Submap`], after the prior's refinement against the
    /// reference of `refine`). Default false.
    pub hypothesis: bool,
}

impl Default for SubmapOptions {
    fn default() -> Self {
        SubmapOptions {
            scans: 3,
            spacing: 0.0,
            voxel: 0.05,
            refine: false,
            fitness: true,
            search: false,
            hypothesis: false,
        }
    }
}

impl SubmapOptions {
    /// Checks `scans` ≥ 1 and `spacing`, `voxel` finite and non-negative.
    ///
    /// ```
    /// let o = glm_slam::SubmapOptions { scans: 0, ..Default::default() };
    /// assert_eq!(o.validate().unwrap_err().field, "scans");
    /// ```
    pub fn validate(&self) -> Result<(), OptionsError> {
        at_least("scans", self.scans, 1)?;
        non_negative("spacing", self.spacing)?;
        non_negative("voxel", self.voxel)
    }

    /// True when the submap holds more than the previous scan and is used for the
    /// refinement, the fitness, the search or as a hypothesis.
    pub fn is_on(&self) -> bool {
        self.scans > 1 && (self.refine || self.fitness || self.search || self.hypothesis)
    }
}

/// The earlier scans of the submap: keyframes with their world poses, newest first,
/// every one linked to the next by accepted motions.
#[derive(Default)]
pub(crate) struct SubmapHistory {
    scans: VecDeque<(Arc<Keyframe>, Pose2)>,
}

impl SubmapHistory {
    /// A history of the given keyframes and world poses (the first goes in first
    /// after the reference's own points, as the newest).
    pub fn from_scans(scans: Vec<(Arc<Keyframe>, Pose2)>) -> SubmapHistory {
        SubmapHistory {
            scans: scans.into(),
        }
    }

    /// After the scan following `previous` (at `world_from_previous`) was decided:
    /// an accepted motion links `previous` to the chain's next scan, so it joins the
    /// history; a rejected one breaks the chain and empties it.
    pub fn advance(
        &mut self,
        previous: &Arc<Keyframe>,
        world_from_previous: Pose2,
        accepted: bool,
        o: &SubmapOptions,
    ) {
        if !accepted || o.scans <= 1 {
            self.scans.clear();
            return;
        }
        let far = self.scans.front().is_none_or(|(_, p)| {
            (p.x() - world_from_previous.x()).hypot(p.y() - world_from_previous.y()) >= o.spacing
        });
        if far {
            self.scans
                .push_front((Arc::clone(previous), world_from_previous));
        }
        self.scans.truncate(o.scans - 1);
    }

    /// The submap in the frame of `previous` (at `world_from_previous`): its points
    /// and lines first, then those of the earlier scans, newest first, through the
    /// voxel filter. `None` when there is no earlier scan.
    pub fn build(
        &self,
        previous: &Keyframe,
        world_from_previous: &Pose2,
        o: &SubmapOptions,
        keyframe: &KeyframeOptions,
    ) -> Option<Keyframe> {
        if self.scans.is_empty() {
            return None;
        }
        let mut pts: Vec<Point2> = Vec::with_capacity(previous.len() * (1 + self.scans.len()));
        // Per source scan: its pose in the previous frame and the position, in the
        // concatenated points, of each of its points kept (u32::MAX: dropped).
        let mut kept: Vec<Vec<u32>> = Vec::with_capacity(1 + self.scans.len());
        let mut cells = HashSet::new();
        let cell = |p: &Point2| {
            (
                (p.x / o.voxel).floor() as i64,
                (p.y / o.voxel).floor() as i64,
            )
        };
        let mut k0 = Vec::with_capacity(previous.len());
        for k in 0..previous.len() {
            let p = previous.point(k);
            if o.voxel > 0.0 {
                cells.insert(cell(&p));
            }
            k0.push(pts.len() as u32);
            pts.push(p);
        }
        kept.push(k0);
        let previous_from_world = world_from_previous.inverse();
        let mut poses = vec![Pose2::identity()];
        for (kf, w) in &self.scans {
            let t = previous_from_world * *w;
            poses.push(t);
            let mut ks = Vec::with_capacity(kf.len());
            for k in 0..kf.len() {
                let p = t * kf.point(k);
                if o.voxel > 0.0 && !cells.insert(cell(&p)) {
                    ks.push(u32::MAX);
                    continue;
                }
                ks.push(pts.len() as u32);
                pts.push(p);
            }
            kept.push(ks);
        }
        let scan = Scan::from_points(&pts).ok()?;
        let mut lines = LineMap::new();
        let sources = std::iter::once(previous).chain(self.scans.iter().map(|(kf, _)| &**kf));
        let mut support = Vec::new();
        for ((kf, ks), t) in sources.zip(&kept).zip(&poses) {
            for (l, seg) in kf.segments().iter().enumerate() {
                support.clear();
                support.extend(
                    kf.line_of()
                        .iter()
                        .zip(ks)
                        .filter(|&(&li, &at)| li == l as u32 && at != u32::MAX)
                        .map(|(_, &at)| at as usize),
                );
                let seg = seg.transformed(t);
                let line = *seg.line();
                // Fewer than two supporting points kept: the line is left out (its
                // wall is held by a newer scan's points and lines).
                let _ = lines.push_with_segment(
                    &scan,
                    line,
                    Matrix2::zeros(),
                    support.iter().copied(),
                    seg,
                );
            }
        }
        Some(Keyframe::build(&scan, &lines, keyframe))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A keyframe of a wall along x at `y`, `n` points 0.1 m apart from x = 0, its
    /// points one GLM line.
    fn wall(y: f64, n: usize) -> Arc<Keyframe> {
        let pts: Vec<Point2> = (0..n).map(|i| Point2::new(0.1 * i as f64, y)).collect();
        let scan = Scan::from_points(&pts).unwrap();
        let mut lines = LineMap::new();
        lines.push_fitted(&scan, 0..n, 0.01).unwrap();
        Arc::new(Keyframe::new(&scan, &lines))
    }

    #[test]
    fn history_keeps_accepted_scans_newest_first_and_breaks_at_a_rejection() {
        let o = SubmapOptions {
            scans: 3,
            ..Default::default()
        };
        let mut h = SubmapHistory::default();
        let kf = wall(1.0, 10);
        for i in 0..4 {
            h.advance(&kf, Pose2::new(i as f64, 0.0, 0.0), true, &o);
        }
        // scans − 1 earlier scans, the newest first.
        assert_eq!(h.scans.len(), 2);
        assert_eq!(h.scans[0].1.x(), 3.0);
        assert_eq!(h.scans[1].1.x(), 2.0);
        h.advance(&kf, Pose2::new(4.0, 0.0, 0.0), false, &o);
        assert!(h.scans.is_empty());
        assert!(
            h.build(&kf, &Pose2::identity(), &o, &Default::default())
                .is_none()
        );
        // Spacing: a scan closer than it to the newest earlier scan is skipped.
        let spaced = SubmapOptions { spacing: 1.5, ..o };
        for i in 0..4 {
            h.advance(&kf, Pose2::new(i as f64, 0.0, 0.0), true, &spaced);
        }
        let xs: Vec<f64> = h.scans.iter().map(|s| s.1.x()).collect();
        assert_eq!(xs, [2.0, 0.0]);
    }

    #[test]
    fn submap_places_earlier_points_and_lines_in_the_previous_frame() {
        let o = SubmapOptions {
            scans: 2,
            voxel: 0.05,
            ..Default::default()
        };
        let mut h = SubmapHistory::default();
        // The earlier scan sits 0.5 m behind the previous one (along x), turned by
        // 90°, and sees a wall the previous scan does not.
        let earlier = wall(2.0, 10);
        let world_from_earlier = Pose2::new(-0.5, 0.0, std::f64::consts::FRAC_PI_2);
        h.advance(&earlier, world_from_earlier, true, &o);
        let previous = wall(1.0, 10);
        let sub = h
            .build(&previous, &Pose2::identity(), &o, &Default::default())
            .unwrap();
        assert_eq!(sub.len(), 20);
        // The previous scan's points come first, unchanged.
        assert_eq!(sub.point(3), previous.point(3));
        // Earlier point k: (0.1 k, 2) turned by 90° → (−2, 0.1 k), then −0.5 m in x.
        let p = sub.point(10 + 4);
        assert!(
            (p.x + 2.5).abs() < 1e-12 && (p.y - 0.4).abs() < 1e-12,
            "{p:?}"
        );
        assert_eq!(sub.lines().len(), 2);
        assert_eq!(sub.line_of()[14], 1);
        // The earlier wall's line is x = −2.5 in the previous frame.
        let l = sub.lines()[1];
        assert!(l.distance(&Point2::new(-2.5, 7.0)).abs() < 1e-9);
        // The same wall seen again: the voxel filter drops every earlier point, and
        // the line without support.
        let mut h = SubmapHistory::default();
        h.advance(&previous, Pose2::identity(), true, &o);
        let sub = h
            .build(&previous, &Pose2::identity(), &o, &Default::default())
            .unwrap();
        assert_eq!((sub.len(), sub.lines().len()), (10, 1));
        let all = SubmapOptions { voxel: 0.0, ..o };
        let sub = h
            .build(&previous, &Pose2::identity(), &all, &Default::default())
            .unwrap();
        assert_eq!((sub.len(), sub.lines().len()), (20, 2));
    }
}
