//! Dense constraints after loop closure (SPEC §5): the loops make the graph
//! consistent but tie each place by one or two edges; once it is, every keyframe is
//! aligned by the mapper's matcher with the earlier keyframes near it at the
//! optimised poses, and the accepted alignments enter as robust edges before the
//! graph is optimised again ([`crate::DenseOptions`]).
use super::{GraphSlam, edge_frame, information};
use crate::fitness;
use crate::graph::EdgeKind;
use crate::matcher::pose_change;
use glm_fit::Pose2;
use nalgebra::Matrix3;
use rayon::prelude::*;
use std::collections::HashSet;

/// An accepted alignment: `(j, k, j_from_k, covariance)`.
type Found = (usize, usize, Pose2, Matrix3<f64>);

impl GraphSlam {
    /// One round: the candidate pairs at the current poses, aligned in parallel;
    /// returns the edges added.
    pub(super) fn densify(&mut self) -> usize {
        let o = self.options.dense;
        let n = self.nodes.len();
        let mut linked: HashSet<(usize, usize)> = self
            .graph
            .edges()
            .iter()
            .map(|e| (e.from.min(e.to), e.from.max(e.to)))
            .collect();
        let poses: Vec<Pose2> = (0..n).map(|k| self.graph.pose(k)).collect();
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        let mut near: Vec<(f64, usize)> = Vec::new();
        for k in 0..n {
            near.clear();
            for j in 0..k.saturating_sub(o.min_nodes - 1) {
                if linked.contains(&(j, k)) {
                    continue;
                }
                let rel = poses[j].inverse() * poses[k];
                let d = rel.x().hypot(rel.y());
                if d <= o.radius && glm_fit::wrap_angle(rel.theta()).abs() <= o.max_rotation {
                    near.push((d, j));
                }
            }
            near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let first = pairs.len();
            for &(_, j) in &near {
                if pairs.len() - first >= o.per_keyframe {
                    break;
                }
                if pairs[first..].iter().all(|p| p.0.abs_diff(j) >= o.spread) {
                    pairs.push((j, k));
                }
            }
        }
        let d = self.options.mapper.hypotheses.fitness_distance;
        let found: Vec<Option<Found>> = pairs
            .par_iter()
            .map(|&(j, k)| {
                let (rj, rk) = (&self.nodes[j].keyframe, &self.nodes[k].keyframe);
                let guess = poses[j].inverse() * poses[k];
                let a = self.mapper.matcher().align(rj, rk, guess).ok()?;
                if a.is_degenerate() {
                    return None;
                }
                let (dt, dr) = pose_change(&a.pose, &guess);
                if dt + dr > o.max_correction {
                    return None;
                }
                let fit = fitness(rj, rk, &a.pose, d).min(fitness(rk, rj, &a.pose.inverse(), d));
                (fit >= o.min_fitness).then(|| (j, k, a.pose, self.floored(&a.covariance)))
            })
            .collect();
        let mut added = 0;
        for (j, k, z, cov) in found.into_iter().flatten() {
            let Some(info) = information(&edge_frame(&cov, &z)) else {
                continue;
            };
            if self.graph.add_edge(j, k, z, info, EdgeKind::Dense).is_ok() {
                linked.insert((j, k));
                added += 1;
            }
        }
        added
    }
}
