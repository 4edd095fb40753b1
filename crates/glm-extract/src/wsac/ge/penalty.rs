//! The segment penalty of WSAC-GE (SPEC §2.6, thesis algorithm 13): a hypothesis's
//! row of Tukey weights, with its short, small and sparse segments weakened or
//! zeroed before the row enters the map score.
use super::{GeScratch, WsacGe};
use crate::Scan;
use crate::post::dist;
use crate::wsac::segments::{CutRule, piece_ends, tukey_row};
use glm_fit::NormalLine;

impl WsacGe {
    /// The row of `hyp` (Tukey weights, then algorithm 13's penalty) into q_idx/q_w.
    pub(super) fn build_row(&self, scan: &Scan, hyp: &NormalLine, sc: &mut GeScratch) {
        let o = &self.options;
        let inv_reach = 1.0 / (o.common.tukey_k * o.common.sigma);
        sc.q_idx.clear();
        sc.q_w.clear();
        tukey_row(
            &sc.px,
            &sc.py,
            &sc.blocks,
            hyp,
            inv_reach,
            &mut sc.q_idx,
            &mut sc.q_w,
        );
        if !o.penalty || sc.q_idx.is_empty() {
            return;
        }
        // The scan indices of the row's points, for the ends of its pieces; a scan
        // that is not a full turn needs only each piece's first and last (below).
        sc.members.clear();
        if sc.wraps {
            sc.members
                .extend(sc.q_idx.iter().map(|&i| sc.sidx[i as usize]));
        }
        let c = &o.common;
        let rule = CutRule::new(scan, &c.sld, c.min_grazing_angle, c.sigma);
        sc.breaks.cut(&rule, &sc.sidx, &sc.q_idx, &mut sc.segs);
        let mut scaled = false;
        for seg in &sc.segs {
            let (ka, kb, beams) = if sc.wraps {
                piece_ends(scan, &sc.members[seg.clone()])
            } else {
                // `piece_ends` of a piece of a scan that does not wrap around.
                let first = sc.sidx[sc.q_idx[seg.start] as usize];
                let last = sc.sidx[sc.q_idx[seg.end - 1] as usize];
                (0, seg.len() - 1, last - first + 1)
            };
            let (a, b) = (
                sc.q_idx[seg.start + ka] as usize,
                sc.q_idx[seg.start + kb] as usize,
            );
            let beams = beams as f64;
            let factor = if seg.len() < o.penalty_min_points
                || (seg.len() as f64) < o.penalty_min_density * beams
            {
                0.0
            } else {
                let len = dist(sc.px[b] - sc.px[a], sc.py[b] - sc.py[a]);
                if len < o.penalty_min_length {
                    o.penalty_factor
                } else {
                    continue;
                }
            };
            for w in &mut sc.q_w[seg.clone()] {
                *w *= factor;
            }
            scaled = true;
        }
        if !scaled {
            // Every weight is as tukey_row left it, positive.
            return;
        }
        // Keep the row sparse: drop the zeroed points.
        let mut k = 0;
        for t in 0..sc.q_idx.len() {
            if sc.q_w[t] > 0.0 {
                sc.q_idx[k] = sc.q_idx[t];
                sc.q_w[k] = sc.q_w[t];
                k += 1;
            }
        }
        sc.q_idx.truncate(k);
        sc.q_w.truncate(k);
    }
}
