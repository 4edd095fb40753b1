//! The main loop of WSAC-GE (SPEC §2.6, thesis algorithm 11): random addition and
//! removal tests, each accepted when it raises the map score H.
use super::{GeScratch, GeTestKind, GeTestRecord, WsacGe};
use crate::{LineMap, Scan};
use glm_fit::GlmRng;
use rand::RngExt;

impl WsacGe {
    pub(super) fn run(
        &self,
        scan: &Scan,
        rng: &mut GlmRng,
        out: &mut LineMap,
        sc: &mut GeScratch,
        mut observer: Option<&mut dyn FnMut(&GeTestRecord)>,
    ) {
        let o = &self.options;
        sc.reset(scan, o);
        let n = sc.px.len();
        if n < 2 {
            return;
        }
        // Accept only a real improvement, not rounding noise.
        let better = |new: f64, old: f64| new > old + 1e-12 * old.max(1.0);
        let mut failures = 0;
        let mut iterations = 0;
        // H without line j, as last evaluated, and the map version it was evaluated
        // on: the score is a function of the map, so a removal tested again on an
        // unchanged map has the same H' to the bit (and was rejected: an accepted
        // removal changes the map).
        let mut version = 0u64;
        sc.removal.clear();
        while failures < o.max_failures && iterations < o.max_iterations {
            iterations += 1;
            // (a) Addition test.
            if let Some(hyp) = self.hypothesis(sc, rng) {
                let line = hyp.line();
                let similar = o.reject_similar && {
                    // a ≥ a_min ⇔ (c_α Δα)² + (c_r Δr)² ≤ 1/a_min − 1: lines whose r
                    // differ too much in both representations are rejected cheaply.
                    let sim = &o.similarity;
                    let max_cost = 1.0 / sim.min_similarity - 1.0;
                    sc.score.active().iter().any(|b| {
                        let other = &sc.lines[b];
                        let direct = sim.c_r * (line.r() - other.r());
                        let flipped = sim.c_r * (line.r() + other.r());
                        if sim.min_similarity > 0.0
                            && direct * direct > max_cost
                            && flipped * flipped > max_cost
                        {
                            return false;
                        }
                        sim.are_similar(&line, other)
                    })
                };
                if !similar {
                    self.build_row(scan, &hyp, sc);
                    if !sc.q_idx.is_empty() {
                        let candidate = sc.score.eval_add(&sc.q_idx, &sc.q_w);
                        let before = sc.score.score();
                        let accepted = better(candidate, before);
                        if accepted {
                            version += 1;
                            let j = sc.score.commit_add(&sc.q_idx, &sc.q_w);
                            if sc.lines.len() <= j {
                                sc.lines.resize(j + 1, line);
                            }
                            sc.lines[j] = line;
                            failures = 0;
                        }
                        if let Some(f) = observer.as_mut() {
                            f(&GeTestRecord {
                                kind: GeTestKind::Addition,
                                line,
                                accepted,
                                h_before: before,
                                h_candidate: candidate,
                                h_after: sc.score.score(),
                            });
                        }
                    }
                }
            }
            // (b) Removal test.
            let count = sc.score.active().count();
            if count > 0 {
                let pick = rng.random_range(0..count as u32) as usize;
                let j = sc.score.active().nth(pick).expect("pick < count");
                if sc.removal.len() <= j {
                    sc.removal.resize(j + 1, (u64::MAX, 0.0));
                }
                let candidate = match sc.removal[j] {
                    (v, h) if v == version => h,
                    _ => {
                        let h = sc.score.eval_remove(j);
                        sc.removal[j] = (version, h);
                        h
                    }
                };
                let before = sc.score.score();
                let accepted = better(candidate, before);
                let line = sc.lines[j];
                if accepted {
                    // Only a fresh evaluation can be accepted (see `version`), so the
                    // increments of `commit_remove` are those of line j.
                    version += 1;
                    sc.score.commit_remove(j);
                    failures = 0;
                }
                if let Some(f) = observer.as_mut() {
                    f(&GeTestRecord {
                        kind: GeTestKind::Removal,
                        line,
                        accepted,
                        h_before: before,
                        h_candidate: candidate,
                        h_after: sc.score.score(),
                    });
                }
            }
            // (c)
            failures += 1;
        }
        self.finish(scan, sc, out);
    }
}
