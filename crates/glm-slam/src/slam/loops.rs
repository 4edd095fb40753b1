//! Loop-closure candidates and their verification (SPEC §5): the covariance of every
//! earlier keyframe's pose relative to the current one along the graph's least
//! uncertain path (Dijkstra projection over the sequential and accepted loop edges,
//! Bosse et al. 2003), a Mahalanobis gate on their distance, a correlative search
//! whose window covers the relative pose's 3σ, refinement by the mapper's matcher,
//! and fitness, degeneracy and χ² gates.
use super::{GraphSlam, LoopAttempt, LoopRejection, compose_covariance, edge_frame, information};
use crate::correlative::Correlative;
use crate::graph::EdgeKind;
use crate::matcher::pose_change;
use crate::{Alignment, CorrelativeOptions, Keyframe, LoopOptions, fitness};
use glm_fit::Pose2;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use rayon::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Covariance of `z⁻¹`'s coordinates from that of `z`'s (first order).
pub(crate) fn inverse_covariance(z: &Pose2, cov: &Matrix3<f64>) -> Matrix3<f64> {
    // z⁻¹ = (−Rᵀt, −θ).
    let (s, c) = z.theta().sin_cos();
    let (x, y) = (z.x(), z.y());
    let j = Matrix3::new(-c, -s, s * x - c * y, s, -c, c * x + s * y, 0.0, 0.0, -1.0);
    j * cov * j.transpose()
}

/// The verifying correlative searches, one per window size (translation windows
/// doubling from the base up to the largest, rotation windows doubling up to π).
pub(crate) struct Searches {
    /// `(translation, rotation, search)`, ascending.
    grid: Vec<(f64, f64, Correlative)>,
}

impl Searches {
    pub(crate) fn new(o: &LoopOptions) -> Searches {
        let base = o.correlative;
        let mut ts = vec![base.window_translation];
        while *ts.last().unwrap_or(&f64::INFINITY) * 2.0 < o.max_window {
            ts.push(ts[ts.len() - 1] * 2.0);
        }
        if ts.last().is_some_and(|&t| t < o.max_window) {
            ts.push(o.max_window);
        }
        let mut rs = vec![base.window_rotation.max(1e-3)];
        while rs[rs.len() - 1] < std::f64::consts::PI {
            rs.push((rs[rs.len() - 1] * 2.0).min(std::f64::consts::PI));
        }
        let mut grid = Vec::new();
        for &t in &ts {
            for &r in &rs {
                let opts = CorrelativeOptions {
                    window_translation: t,
                    window_rotation: r,
                    ..base
                };
                grid.push((t, r, Correlative::build(opts)));
            }
        }
        Searches { grid }
    }

    /// The smallest search covering `translation` and `rotation` (the largest when
    /// none does).
    pub(super) fn covering(&self, translation: f64, rotation: f64) -> &Correlative {
        self.grid
            .iter()
            .find(|(t, r, _)| *t >= translation && *r >= rotation)
            .or(self.grid.last())
            .map(|(_, _, c)| c)
            .expect("at least one search")
    }
}

/// A verification's outcome: the loop's `j_from_k` and covariance, or why it was
/// refused; and the fitness reached (0 before it is computed).
pub(super) type Verified = (Result<(Pose2, Matrix3<f64>), LoopRejection>, f64);

/// The 3σ translation (largest direction) and rotation of a relative pose's
/// covariance: the window a verifying search must cover.
pub(super) fn three_sigma(cov: &Matrix3<f64>) -> (f64, f64) {
    let ct = cov.fixed_view::<2, 2>(0, 0).into_owned();
    (
        3.0 * largest_eigenvalue(&ct).max(0.0).sqrt(),
        3.0 * cov[(2, 2)].max(0.0).sqrt(),
    )
}

/// Largest eigenvalue of a symmetric 2×2 matrix.
fn largest_eigenvalue(m: &Matrix2<f64>) -> f64 {
    let (a, b, d) = (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
    0.5 * (a + d) + (0.25 * (a - d) * (a - d) + b * b).sqrt()
}

impl GraphSlam {
    /// For every node, the covariance of `k_from_node`'s coordinates along the least
    /// uncertain path from `k` (`None`: farther than `max_variance` in translation
    /// variance, or not connected).
    fn projection(&self, k: usize, max_variance: f64) -> Vec<Option<Matrix3<f64>>> {
        let n = self.nodes.len();
        // Covariance of `k_from_node` while searching.
        let mut cov: Vec<Option<Matrix3<f64>>> = vec![None; n];
        let mut done = vec![false; n];
        let mut heap = BinaryHeap::new();
        cov[k] = Some(Matrix3::zeros());
        heap.push(Reverse((0u64, k)));
        let k_from_world = self.graph.pose(k).inverse();
        while let Some(Reverse((_, a))) = heap.pop() {
            if done[a] {
                continue;
            }
            done[a] = true;
            let Some(ca) = cov[a] else { continue };
            let xa = self.graph.pose(a);
            let k_from_a = k_from_world * xa;
            let a_from_world = xa.inverse();
            for &(b, ref sab) in &self.links[a] {
                if done[b] {
                    continue;
                }
                let a_from_b = a_from_world * self.graph.pose(b);
                let cb = compose_covariance(&k_from_a, &a_from_b, &ca, sab);
                let key = cb[(0, 0)] + cb[(1, 1)];
                if key.is_nan() || key > max_variance {
                    continue;
                }
                if cov[b].is_none_or(|c| key < c[(0, 0)] + c[(1, 1)]) {
                    cov[b] = Some(cb);
                    // Non-negative floats order as their bits.
                    heap.push(Reverse((key.to_bits(), b)));
                }
            }
        }
        cov
    }

    /// For every keyframe (node), the covariance of `world_from_node`'s coordinates
    /// (the first node's frame) along the graph's least uncertain path from the
    /// first node (`None` when not connected): an upper bound of the marginal
    /// covariance, and relative to the start, so much larger than the errors left
    /// after aligning the trajectory (on the simulator benchmark it predicts a
    /// fused-line σ of 1.4 m where 21 mm is observed).
    pub fn pose_covariances(&self) -> Vec<Option<Matrix3<f64>>> {
        if self.nodes.is_empty() {
            return Vec::new();
        }
        self.projection(0, f64::INFINITY)
    }

    /// Searches and verifies loop closures of node `k`; adds the accepted one.
    pub(super) fn close_loops(&mut self, k: usize) -> Vec<LoopAttempt> {
        let o = self.options.loops;
        self.held.retain(|h| h.1 + o.pair_window >= k);
        let here = self.graph.pose(k);
        let node_path = self.nodes[k].path;
        let three_sigma_max = o.max_window / 3.0;
        let projection: Vec<Option<Matrix3<f64>>> = self
            .projection(k, 2.0 * three_sigma_max * three_sigma_max)
            .into_iter()
            .enumerate()
            .map(|(j, c)| {
                // Of `j_from_k`.
                let k_from_j = here.inverse() * self.graph.pose(j);
                c.map(|c| inverse_covariance(&k_from_j, &c))
            })
            .collect();
        let mut candidates: Vec<(usize, f64, Matrix3<f64>, f64)> = Vec::new();
        for (j, n) in self.nodes[..k].iter().enumerate() {
            if node_path - n.path < o.min_separation {
                continue;
            }
            let Some(c) = projection[j] else { continue };
            let ct = c.fixed_view::<2, 2>(0, 0).into_owned();
            if largest_eigenvalue(&ct) > three_sigma_max * three_sigma_max {
                continue;
            }
            let rel = self.graph.pose(j).inverse() * here;
            let t = Vector2::new(rel.x(), rel.y());
            let d = t.norm();
            let mut m2 = 0.0;
            if d > o.search_radius {
                let short = t * ((d - o.search_radius) / d);
                let info = (ct + Matrix2::identity() * 1e-12).try_inverse();
                m2 = info.map_or(f64::INFINITY, |i| (short.transpose() * i * short)[(0, 0)]);
                if m2.is_nan() || m2 > o.candidate_gate {
                    continue;
                }
            }
            let s = self.nodes[k].signature.similarity(&n.signature);
            if s >= o.min_signature {
                candidates.push((j, s, c, m2));
            }
        }
        // The most similar places first.
        candidates.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        let candidates = candidates.into_iter().map(|(j, s, c, _)| (j, s, c));
        let mut picked: Vec<(usize, f64, Matrix3<f64>)> = Vec::new();
        for c in candidates {
            if picked.len() >= o.max_candidates {
                break;
            }
            let pc = self.nodes[c.0].path;
            if picked
                .iter()
                .all(|p| (self.nodes[p.0].path - pc).abs() >= 2.0)
            {
                picked.push(c);
            }
        }
        // Verified in parallel; the most similar place that passes is taken. Each
        // with whether the submap decided (such a loop waits for a second one).
        let mut verified: Vec<_> = picked
            .par_iter()
            .map(|(j, _, c)| {
                let (v, fit) = self.verify(*j, k, c);
                if v.is_ok() || o.submap_path <= 0.0 {
                    return (v, fit, false);
                }
                // A revisit the other way round shares little with one scan.
                match self.verify_against_submap(*j, k, c) {
                    (Ok(w), f) => (Ok(w), f, true),
                    _ => (v, fit, false),
                }
            })
            .collect();
        // A place recognised by its signature alone, wherever the estimate puts it
        // (the chain may have drifted beyond any window).
        if o.place_signature <= 1.0 && !verified.iter().any(|v| v.0.is_ok()) {
            let place = self.nodes[..k]
                .iter()
                .enumerate()
                .filter(|(j, n)| {
                    node_path - n.path >= o.min_separation && !picked.iter().any(|p| p.0 == *j)
                })
                .map(|(j, n)| (j, self.nodes[k].signature.similarity(&n.signature)))
                .filter(|&(_, s)| s >= o.place_signature)
                .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
            if let Some((j, s)) = place {
                let (v, fit) = self.verify_place(j, k);
                verified.push((v, fit, false));
                picked.push((j, s, Matrix3::zeros()));
            }
        }
        let mut out = Vec::with_capacity(picked.len());
        let mut accepted = false;
        for ((j, signature, _), (outcome, fit, via_submap)) in picked.into_iter().zip(verified) {
            if accepted && outcome.is_ok() {
                // Consistent too, but one loop per keyframe is enough.
                continue;
            }
            self.summary.loops_tried += 1;
            let outcome = outcome.and_then(|(z, cov)| {
                if self.contradicts_neighbours(j, k, &z) {
                    Err(LoopRejection::Inconsistent)
                } else {
                    Ok((z, cov))
                }
            });
            // A loop that moves the estimate by much enters once a neighbouring
            // one agrees (held until then); one that only the submap verified
            // must not move it by much.
            let outcome = outcome.and_then(|(z, cov)| {
                let guess = self.graph.pose(j).inverse() * here;
                let (dt, dr) = pose_change(&z, &guess);
                if via_submap {
                    // A corridor aliases along itself over a submap's length.
                    return if dt + dr <= o.submap_max_correction {
                        Ok((z, cov))
                    } else {
                        Err(LoopRejection::Inconsistent)
                    };
                }
                if o.pair_window == 0 || dt + dr <= o.confirm_correction {
                    return Ok((z, cov));
                }
                if self.confirmed_by_neighbours(j, k, &z) {
                    return Ok((z, cov));
                }
                let agreeing = self
                    .held
                    .iter()
                    .position(|&(j2, k2, z2, _)| self.agree(j, k, &z, j2, k2, &z2) == Some(true));
                match agreeing {
                    Some(i) => {
                        let (j2, k2, z2, c2) = self.held.swap_remove(i);
                        // Counted as refused when it was held.
                        self.summary.loops_rejected = self.summary.loops_rejected.saturating_sub(1);
                        self.accept_loop(j2, k2, z2, c2);
                        Ok((z, cov))
                    }
                    None => {
                        self.held.push((j, k, z, cov));
                        Err(LoopRejection::Unconfirmed)
                    }
                }
            });
            match outcome {
                Ok((z, cov)) => {
                    accepted = true;
                    self.accept_loop(j, k, z, cov);
                    self.release_agreeing(j, k, &z);
                }
                Err(_) => self.summary.loops_rejected += 1,
            }
            out.push(LoopAttempt {
                reference: j,
                current: k,
                signature,
                outcome: outcome.map(|(z, _)| z),
                fitness: fit,
            });
        }
        out
    }

    /// Whether the loop `j_from_k = z` disagrees with an accepted loop between
    /// nodes near both ends (within [`LoopOptions::pair_window`] nodes of each):
    /// through the short chains at either end, the two must give the same
    /// `j_from_k` within [`LoopOptions::pair_tolerance`] (metres, plus that per
    /// node of chain; rotation as its arc at 1 m). A periodic corridor aliases one
    /// match, rarely two neighbouring ones by the same shift.
    fn contradicts_neighbours(&self, j: usize, k: usize, z: &Pose2) -> bool {
        self.accepted_loops
            .iter()
            .any(|&(j2, k2, z2)| self.agree(j, k, z, j2, k2, &z2) == Some(false))
    }

    /// Whether the loop `j_from_k = z` also places the current keyframe's
    /// predecessors: some node within [`LoopOptions::pair_window`] before `k` (and
    /// more than one keyframe away), put by the chain and the loop against `j` and
    /// refined by the mapper's matcher, fits both ways by
    /// [`LoopOptions::confirm_fitness`] and stays within [`LoopOptions::pair_tolerance`].
    fn confirmed_by_neighbours(&self, j: usize, k: usize, z: &Pose2) -> bool {
        let o = &self.options.loops;
        let d = self.options.mapper.hypotheses.fitness_distance;
        let t = self.mapper.trajectory();
        let at = |n: usize| t[self.nodes[n].scan_index];
        let (reference, current) = (at(j), at(k));
        let near_j = j.saturating_sub(2)..(j + 3).min(k);
        let pairs: Vec<(usize, usize)> = (k.saturating_sub(o.pair_window)..k.saturating_sub(1))
            .rev()
            .flat_map(|m| near_j.clone().map(move |i| (i, m)))
            .filter(|&(i, m)| i != m)
            .collect();
        pairs.par_iter().any(|&(i, m)| {
            let (rj, rm) = (&self.nodes[i].keyframe, &self.nodes[m].keyframe);
            let guess = at(i).inverse() * reference * *z * (current.inverse() * at(m));
            let Ok(a) = self.mapper.matcher().align(rj, rm, guess) else {
                return false;
            };
            let (dt, dr) = pose_change(&a.pose, &guess);
            let fit = fitness(rj, rm, &a.pose, d).min(fitness(rm, rj, &a.pose.inverse(), d));
            dt + dr <= o.pair_tolerance && fit >= o.confirm_fitness
        })
    }

    /// Whether the loops `j_from_k = z` and `j2_from_k2 = z2` agree, when their ends
    /// are near ([`LoopOptions::pair_window`]; `None` otherwise).
    fn agree(
        &self,
        j: usize,
        k: usize,
        z: &Pose2,
        j2: usize,
        k2: usize,
        z2: &Pose2,
    ) -> Option<bool> {
        let o = &self.options.loops;
        let (dj, dk) = (j.abs_diff(j2), k.abs_diff(k2));
        if dj > o.pair_window || dk > o.pair_window || (dj == 0 && dk == 0) {
            return None;
        }
        // The chain's own short stretches (the graph's may already be bent by one
        // of the two).
        let chain = |a: usize, b: usize| {
            let t = self.mapper.trajectory();
            t[self.nodes[a].scan_index].inverse() * t[self.nodes[b].scan_index]
        };
        let predicted = chain(j, j2) * *z2 * chain(k2, k);
        let (dt, dr) = pose_change(z, &predicted);
        Some(dt + dr <= o.pair_tolerance * (1.0 + 0.25 * (dj + dk) as f64))
    }

    /// Accepts the held loops that the accepted loop `j_from_k = z` agrees with.
    fn release_agreeing(&mut self, j: usize, k: usize, z: &Pose2) {
        let mut i = 0;
        while i < self.held.len() {
            let (j2, k2, z2, c2) = self.held[i];
            if self.agree(j, k, z, j2, k2, &z2) == Some(true) {
                self.held.swap_remove(i);
                // Counted as refused when it was held.
                self.summary.loops_rejected = self.summary.loops_rejected.saturating_sub(1);
                self.accept_loop(j2, k2, z2, c2);
            } else {
                i += 1;
            }
        }
    }

    /// Adds the verified loop `j_from_k = z` (covariance `cov`) to the graph.
    fn accept_loop(&mut self, j: usize, k: usize, z: Pose2, cov: Matrix3<f64>) {
        self.summary.loops_accepted += 1;
        self.pending = true;
        let info = information(&edge_frame(&cov, &z)).unwrap_or_else(Matrix3::identity);
        let _ = self.graph.add_edge(j, k, z, info, EdgeKind::Loop);
        self.link(j, k, z, cov);
        self.accepted_loops.push((j, k, z));
        let guess = self.graph.pose(j).inverse() * self.graph.pose(k);
        let (dt, _) = pose_change(&z, &guess);
        if dt > self.options.loops.optimise_correction {
            self.urgent = true;
        }
    }

    /// Bridges a failed chain step: while node `k` is at most
    /// [`LoopOptions::bridge_keyframes`] after the last node whose sequential edge
    /// holds a rejected step, and that gap is not bridged yet, `k` is verified like a
    /// loop against the [`LoopOptions::bridge_references`] nodes before the gap (the
    /// window covering the failed step's σ); the first accepted one bridges it.
    pub(super) fn bridge(&mut self, k: usize) -> Vec<LoopAttempt> {
        let o = self.options.loops;
        let Some(f) = self.gap else {
            return Vec::new();
        };
        if k >= f + o.bridge_keyframes {
            self.gap = None;
            return Vec::new();
        }
        let three_sigma_max = o.max_window / 3.0;
        let projection = self.projection(k, 2.0 * three_sigma_max * three_sigma_max);
        let here = self.graph.pose(k);
        let picked: Vec<(usize, Matrix3<f64>)> = (f.saturating_sub(o.bridge_references)..f)
            .rev()
            .filter_map(|j| {
                let k_from_j = here.inverse() * self.graph.pose(j);
                projection[j].map(|c| (j, inverse_covariance(&k_from_j, &c)))
            })
            .collect();
        let verified: Vec<_> = picked
            .par_iter()
            .map(|(j, c)| self.verify(*j, k, c))
            .collect();
        let mut out = Vec::new();
        for ((j, _), (outcome, fit)) in picked.into_iter().zip(verified) {
            self.summary.bridges_tried += 1;
            if let Ok((z, cov)) = outcome {
                self.summary.bridges_accepted += 1;
                self.accept_loop(j, k, z, cov);
                self.gap = None;
            }
            let signature = self.nodes[k].signature.similarity(&self.nodes[j].signature);
            out.push(LoopAttempt {
                reference: j,
                current: k,
                signature,
                outcome: outcome.map(|(z, _)| z),
                fitness: fit,
            });
            if self.gap.is_none() {
                break;
            }
        }
        out
    }

    /// Verifies the loop `j → k` whose `j_from_k` has covariance `cov` (before the
    /// loop): a refinement of the estimate when it fits very well, else a
    /// correlative search over the estimate's 3σ refined by the mapper's matcher;
    /// stable, fit both ways, not degenerate, and consistent with `cov`.
    fn verify(&self, j: usize, k: usize, cov: &Matrix3<f64>) -> Verified {
        let o = &self.options.loops;
        let (rj, rk) = (&self.nodes[j].keyframe, &self.nodes[k].keyframe);
        let guess = self.graph.pose(j).inverse() * self.graph.pose(k);
        let d = self.options.mapper.hypotheses.fitness_distance;
        let fit_of = |p: &Pose2| fitness(rj, rk, p, d).min(fitness(rk, rj, &p.inverse(), d));
        // Once the map is consistent the estimate is close: refining it directly is
        // enough when it fits very well (the correlative search is the fallback).
        if let Ok(a) = self.mapper.matcher().align(rj, rk, guess) {
            let fit = fit_of(&a.pose);
            if fit >= o.accept_fitness
                && !a.is_degenerate()
                && let Ok(c) = self.consistent(cov, &guess, &a)
            {
                return (Ok((a.pose, c)), fit);
            }
        }
        let (wt, wr) = three_sigma(cov);
        let search = self.searches.covering(wt, wr);
        match self.search_and_refine(search, j, k, guess, o.min_fitness) {
            Ok((a, fit)) => (self.consistent(cov, &guess, &a).map(|c| (a.pose, c)), fit),
            Err((e, fit)) => (Err(e), fit),
        }
    }

    /// A correlative `search` for `j_from_k` around `centre`, refined by the mapper's
    /// matcher: refused when the two disagree by more than
    /// [`LoopOptions::max_disagreement`], when the smaller of the two fitness shares is
    /// below `min_fit`, or when the alignment is degenerate. Returns the alignment and
    /// its fitness (the rejection and the fitness reached, 0 before it is computed).
    fn search_and_refine(
        &self,
        search: &Correlative,
        j: usize,
        k: usize,
        centre: Pose2,
        min_fit: f64,
    ) -> Result<(Alignment, f64), (LoopRejection, f64)> {
        let (rj, rk) = (&self.nodes[j].keyframe, &self.nodes[k].keyframe);
        let d = self.options.mapper.hypotheses.fitness_distance;
        let a = self
            .search_then_refine(search, rj, rk, centre)
            .map_err(|e| (e, 0.0))?;
        let fit = fitness(rj, rk, &a.pose, d).min(fitness(rk, rj, &a.pose.inverse(), d));
        if fit < min_fit {
            return Err((LoopRejection::Unfit, fit));
        }
        if a.is_degenerate() {
            return Err((LoopRejection::Degenerate, fit));
        }
        Ok((a, fit))
    }

    /// A correlative `search` for `reference_from_current` around `centre`, refined
    /// by the mapper's matcher; refused when there is no match or the two disagree by
    /// more than [`LoopOptions::max_disagreement`].
    pub(super) fn search_then_refine(
        &self,
        search: &Correlative,
        reference: &Keyframe,
        current: &Keyframe,
        centre: Pose2,
    ) -> Result<Alignment, LoopRejection> {
        let c = search
            .search(reference, current, centre)
            .map_err(|_| LoopRejection::NoMatch)?;
        let a = self
            .mapper
            .matcher()
            .align(reference, current, c.pose)
            .map_err(|_| LoopRejection::NoMatch)?;
        let (dt, dr) = pose_change(&a.pose, &c.pose);
        if dt + dr > self.options.loops.max_disagreement {
            return Err(LoopRejection::Unstable);
        }
        Ok(a)
    }

    /// Verifies the loop `j → k` of a recognised place: a correlative search over
    /// every heading, centred on the two sensors coinciding, refined by the mapper's
    /// matcher; stable, not degenerate, and fit both ways by at least
    /// [`LoopOptions::accept_fitness`] (no estimate to be consistent with: the
    /// robust kernel is the safeguard).
    fn verify_place(&self, j: usize, k: usize) -> Verified {
        let o = &self.options.loops;
        let search = self
            .searches
            .covering(o.correlative.window_translation, std::f64::consts::PI);
        match self.search_and_refine(search, j, k, Pose2::identity(), o.accept_fitness) {
            Ok((a, fit)) => (Ok((a.pose, self.floored(&a.covariance))), fit),
            Err((e, fit)) => (Err(e), fit),
        }
    }

    /// The loop's covariance when its correction of the estimate `guess` passes the
    /// χ² gate against `cov` (the estimate's) plus its own.
    pub(super) fn consistent(
        &self,
        cov: &Matrix3<f64>,
        guess: &Pose2,
        a: &Alignment,
    ) -> Result<Matrix3<f64>, LoopRejection> {
        // Both covariances are of `j_from_k`'s coordinates, as is the correction.
        let e = Vector3::new(
            a.pose.x() - guess.x(),
            a.pose.y() - guess.y(),
            glm_fit::wrap_angle(a.pose.theta() - guess.theta()),
        );
        let loop_cov = self.floored(&a.covariance);
        let total = cov + loop_cov;
        let chi2 = information(&total).map_or(f64::INFINITY, |i| (e.transpose() * i * e)[(0, 0)]);
        if chi2 > self.options.loops.gate {
            return Err(LoopRejection::Inconsistent);
        }
        Ok(loop_cov)
    }

    /// Records the edge `a_from_b` (covariance `cov`) for the projection, both ways.
    pub(super) fn link(&mut self, a: usize, b: usize, a_from_b: Pose2, cov: Matrix3<f64>) {
        let back = inverse_covariance(&a_from_b, &cov);
        self.links[a].push((b, cov));
        self.links[b].push((a, back));
    }
}
