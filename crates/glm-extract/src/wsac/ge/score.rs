//! The incremental map score H of WSAC-GE (SPEC §2.6, thesis eq. 4.2–4.4).
//!
//! The map is the Tukey weight matrix `W_ij = w_T(e(p_i, Θ_j)/σ)` (a row per line;
//! the segment penalty is applied to a row before it enters). With column sums
//! `s_i = Σ_j W_ij` and `d(s) = s` when `s ≥ t_c`, `d(s) = 1` when `0 < s < t_c`, the
//! normalised correspondences are `c_ij = W_ij / d(s_i)`, the consensus
//! `h_j = Σ_i c_ij` and the score `H = Σ_j h_j²`.
//!
//! Adding a row q changes `s_i` only where `q_i > 0`; writing
//! `δ_i = 1/d(s_i + q_i) − 1/d(s_i)`, every existing line changes by
//! `Δh_j = Σ_{i: q_i > 0} W_ij δ_i`, and the new line has `h = Σ_i q_i / d(s_i + q_i)`,
//! so `H' = H + h² + Σ_j ((h_j + Δh_j)² − h_j²)`. Only the lines that have weight at
//! the points the row touches appear in that sum: a per-point bit mask lists them, so
//! a test costs O(n) to compute the row plus O(Σ_{i: q_i>0} l_i), `l_i` the lines
//! with weight at point i (one or two in practice; at worst O(n·l)). Removal is the
//! same with `s_i − W_ij`. Column sums are recomputed from their (few) terms on every
//! change, so they do not drift; `h_j` are updated by the exact increments.
//!
//! Line slots are bits of growable masks (64 per word): the map holds any number of
//! lines, and once its buffers have grown for the largest map seen, reuse allocates
//! nothing.
use crate::wsac::bits::{BitSet, any, ones};

/// Line slots added at a time when the map is full.
const GROW: usize = 64;

mod one_word;
use one_word::sum_word;

/// The map score H of a set of sparse rows over `n` points, maintained
/// incrementally (see the module docs): evaluate an addition or a removal, then
/// commit it or not.
#[derive(Debug, Default)]
pub(crate) struct MapScore {
    n: usize,
    t_c: f64,
    // Line slots (a multiple of 64) and mask words per point.
    cap: usize,
    words: usize,
    // W, point-major: w[i * cap + j]; zero outside the active rows.
    w: Vec<f64>,
    // Lines with weight at point i: mask[i * words..(i + 1) * words].
    mask: Vec<u64>,
    s: Vec<f64>,
    // 1/d(s_i), kept with s_i (it changes only when s_i does).
    inv_s: Vec<f64>,
    rows: Vec<Vec<u32>>,
    h: Vec<f64>,
    active: BitSet,
    score: f64,
    // The last evaluated test: h of the new line, Δh_j of the lines it touches.
    h_new: f64,
    touched: Vec<u64>,
    dh: Vec<f64>,
}

/// The normaliser 1/d(s) of eq. 4.2 (0 where s = 0: no line has weight there).
#[inline]
fn inv_d(s: f64, t_c: f64) -> f64 {
    if s <= 0.0 {
        0.0
    } else if s >= t_c {
        1.0 / s
    } else {
        1.0
    }
}

/// The mask word of line `j` when `j` is in the first word, else 0 (so that
/// `usize::MAX`, "skip nothing", clears no bit).
#[inline]
fn single_bit(j: usize) -> u64 {
    if j < 64 { 1u64 << j } else { 0 }
}

/// `dh[b] += col[b] · delta` for the set bits b of `m`, ascending (one mask word).
#[inline(always)]
fn spread_bits(dh: &mut [f64], col: &[f64], mut m: u64, delta: f64) {
    while m != 0 {
        let b = m.trailing_zeros() as usize;
        m &= m - 1;
        dh[b] += col[b] * delta;
    }
}

impl MapScore {
    /// Empties the map for `n` points with threshold `t_c`, keeping the buffers.
    pub(crate) fn reset(&mut self, n: usize, t_c: f64) {
        // Zero what the previous map left in W (its active rows).
        for j in self.active.iter() {
            for &i in &self.rows[j] {
                self.w[i as usize * self.cap + j] = 0.0;
            }
        }
        self.active.clear();
        if self.cap == 0 {
            self.grow_to(GROW);
        }
        self.n = n;
        self.t_c = t_c;
        // W is all zeros now, so it only has to be long enough.
        if self.w.len() < n * self.cap {
            self.w.resize(n * self.cap, 0.0);
        }
        self.mask.clear();
        self.mask.resize(n * self.words, 0);
        self.s.clear();
        self.s.resize(n, 0.0);
        self.inv_s.clear();
        self.inv_s.resize(n, inv_d(0.0, t_c));
        self.score = 0.0;
    }

    /// Line slots `cap` and `words` before the map has points (or after growth of
    /// the per-point layouts, see [`MapScore::grow`]).
    fn grow_to(&mut self, cap: usize) {
        self.cap = cap;
        self.words = cap / 64;
        self.rows.resize_with(cap, Vec::new);
        self.h.resize(cap, 0.0);
        self.dh.resize(cap, 0.0);
        self.touched.resize(self.words, 0);
        self.active.reserve(cap);
    }

    /// Adds `GROW` line slots, moving W and the masks to the wider layout in place.
    fn grow(&mut self) {
        let (n, old_cap, old_words) = (self.n, self.cap, self.words);
        self.grow_to(old_cap + GROW);
        let (cap, words) = (self.cap, self.words);
        if self.w.len() < n * cap {
            self.w.resize(n * cap, 0.0);
        }
        self.mask.resize(n * words, 0);
        // Rows move to higher offsets: go from the last point down.
        for i in (0..n).rev() {
            self.w.copy_within(i * old_cap..(i + 1) * old_cap, i * cap);
            self.w[i * cap + old_cap..(i + 1) * cap].fill(0.0);
            self.mask
                .copy_within(i * old_words..(i + 1) * old_words, i * words);
            self.mask[i * words + old_words..(i + 1) * words].fill(0);
        }
    }

    /// H of the current map.
    #[inline]
    pub(crate) fn score(&self) -> f64 {
        self.score
    }

    /// The lines of the map (slot indices).
    #[inline]
    pub(crate) fn active(&self) -> &BitSet {
        &self.active
    }

    /// The row of line `j`: the points where it has weight, ascending.
    #[cfg(test)]
    pub(crate) fn row(&self, j: usize) -> &[u32] {
        &self.rows[j]
    }

    /// The line with the largest weight at point `i`, if any has weight there.
    pub(crate) fn strongest(&self, i: usize) -> Option<usize> {
        let mut best = (None, 0.0);
        if self.words == 1
            && let Some(col) = self.w.as_chunks::<64>().0.get(i)
        {
            // One mask word: the same lines in the same (ascending) order.
            let mut m = self.mask[i];
            while m != 0 {
                let b = (m.trailing_zeros() & 63) as usize;
                m &= m - 1;
                if col[b] > best.1 {
                    best = (Some(b), col[b]);
                }
            }
            return best.0;
        }
        let col = &self.w[i * self.cap..(i + 1) * self.cap];
        for b in ones(&self.mask[i * self.words..(i + 1) * self.words]) {
            if col[b] > best.1 {
                best = (Some(b), col[b]);
            }
        }
        best.0
    }

    /// Column sum of point i from its terms (no drift), skipping line `skip`.
    #[inline]
    fn column_sum(&self, i: usize, skip: usize) -> f64 {
        if self.words == 1
            && let Some(col) = self.w.as_chunks::<64>().0.get(i)
        {
            // Up to 64 lines (nearly every scan): one word, no slice iteration.
            return sum_word(col, self.mask[i] & !single_bit(skip));
        }
        let col = &self.w[i * self.cap..(i + 1) * self.cap];
        let mut s = 0.0;
        for b in ones(&self.mask[i * self.words..(i + 1) * self.words]) {
            if b != skip {
                s += col[b];
            }
        }
        s
    }

    /// Forgets the last evaluation's increments.
    #[inline]
    fn clear_delta(&mut self) {
        for b in ones(&self.touched) {
            self.dh[b] = 0.0;
        }
        self.touched.fill(0);
        self.h_new = 0.0;
    }

    /// Adds `W_ij · delta` to Δh_j of every line j ≠ `skip` with weight at point i:
    /// the change of 1/d(s_i) reaches each of them.
    #[inline]
    fn spread(&mut self, i: usize, delta: f64, skip: usize) {
        let col = &self.w[i * self.cap..(i + 1) * self.cap];
        if self.words == 1 {
            let m = self.mask[i];
            spread_bits(&mut self.dh, col, m & !single_bit(skip), delta);
            self.touched[0] |= m;
            return;
        }
        let m = &self.mask[i * self.words..(i + 1) * self.words];
        for b in ones(m) {
            if b != skip {
                self.dh[b] += col[b] * delta;
            }
        }
        for (t, &w) in self.touched.iter_mut().zip(m) {
            *t |= w;
        }
    }

    /// Σ_j ((h_j + Δh_j)² − h_j²) over the touched lines.
    fn score_change(&self) -> f64 {
        let mut change = 0.0;
        for b in ones(&self.touched) {
            change += self.dh[b] * (2.0 * self.h[b] + self.dh[b]);
        }
        change
    }

    /// H of the map with the row (`idx`, `q`) added (points ascending, weights > 0).
    pub(crate) fn eval_add(&mut self, idx: &[u32], q: &[f64]) -> f64 {
        if self.words == 1 {
            return self.eval_add_one_word(idx, q);
        }
        self.clear_delta();
        let t_c = self.t_c;
        let mut h_new = 0.0;
        for (&i, &qi) in idx.iter().zip(q) {
            let i = i as usize;
            let s = self.s[i];
            let inv_new = inv_d(s + qi, t_c);
            h_new += qi * inv_new;
            let has_lines = if self.words == 1 {
                self.mask[i] != 0
            } else {
                any(&self.mask[i * self.words..(i + 1) * self.words])
            };
            if has_lines {
                self.spread(i, inv_new - self.inv_s[i], usize::MAX);
            }
        }
        self.h_new = h_new;
        self.score + h_new * h_new + self.score_change()
    }

    /// H of the map without line `j`.
    pub(crate) fn eval_remove(&mut self, j: usize) -> f64 {
        if self.words == 1 {
            return self.eval_remove_one_word(j);
        }
        self.clear_delta();
        let t_c = self.t_c;
        let row = std::mem::take(&mut self.rows[j]);
        let (word, bit) = (j / 64, 1u64 << (j % 64));
        for &i in &row {
            let i = i as usize;
            let others = if self.words == 1 {
                self.mask[i] & !bit != 0
            } else {
                self.mask[i * self.words..(i + 1) * self.words]
                    .iter()
                    .enumerate()
                    .any(|(k, &w)| (if k == word { w & !bit } else { w }) != 0)
            };
            if others {
                let s_new = self.column_sum(i, j);
                self.spread(i, inv_d(s_new, t_c) - self.inv_s[i], j);
            }
        }
        self.rows[j] = row;
        self.touched[word] &= !bit;
        self.score - self.h[j] * self.h[j] + self.score_change()
    }

    fn apply_delta(&mut self) {
        if self.words == 1 {
            let mut m = self.touched[0];
            while m != 0 {
                let b = m.trailing_zeros() as usize;
                m &= m - 1;
                self.h[b] += self.dh[b];
            }
            return;
        }
        for b in ones(&self.touched) {
            self.h[b] += self.dh[b];
        }
    }

    fn recompute_score(&mut self) {
        let mut h2 = 0.0;
        for b in self.active.iter() {
            h2 += self.h[b] * self.h[b];
        }
        self.score = h2;
    }

    /// Adds the row last passed to [`MapScore::eval_add`] (the same `idx`, `q`) as a
    /// new line; returns its slot (the smallest free one; the map grows when full).
    pub(crate) fn commit_add(&mut self, idx: &[u32], q: &[f64]) -> usize {
        let j = self.active.first_absent();
        if j >= self.cap {
            self.grow();
        }
        let (word, bit) = (j / 64, 1u64 << (j % 64));
        for (&i, &qi) in idx.iter().zip(q) {
            let i = i as usize;
            self.w[i * self.cap + j] = qi;
            self.mask[i * self.words + word] |= bit;
            self.s[i] = self.column_sum(i, usize::MAX);
            self.inv_s[i] = inv_d(self.s[i], self.t_c);
        }
        self.apply_delta();
        let row = &mut self.rows[j];
        row.clear();
        row.extend_from_slice(idx);
        self.h[j] = self.h_new;
        self.active.insert(j);
        self.recompute_score();
        j
    }

    /// Removes line `j`, last passed to [`MapScore::eval_remove`].
    pub(crate) fn commit_remove(&mut self, j: usize) {
        let (word, bit) = (j / 64, 1u64 << (j % 64));
        let row = std::mem::take(&mut self.rows[j]);
        for &i in &row {
            let i = i as usize;
            self.w[i * self.cap + j] = 0.0;
            self.mask[i * self.words + word] &= !bit;
            self.s[i] = self.column_sum(i, usize::MAX);
            self.inv_s[i] = inv_d(self.s[i], self.t_c);
        }
        self.rows[j] = row;
        self.active.remove(j);
        self.h[j] = 0.0;
        self.apply_delta();
        self.recompute_score();
    }

    /// H computed from W from scratch (for checking the increments).
    #[cfg(test)]
    pub(crate) fn recomputed(&self) -> f64 {
        let mut h = vec![0.0; self.cap];
        for i in 0..self.n {
            let col = &self.w[i * self.cap..(i + 1) * self.cap];
            let s: f64 = col.iter().sum();
            let inv = inv_d(s, self.t_c);
            for (hj, &wij) in h.iter_mut().zip(col) {
                *hj += wij * inv;
            }
        }
        h.iter().map(|v| v * v).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
    }

    fn add(m: &mut MapScore, idx: &[u32], q: &[f64]) -> usize {
        let h = m.eval_add(idx, q);
        let j = m.commit_add(idx, q);
        assert!(close(h, m.score()), "{h} vs {}", m.score());
        j
    }

    #[test]
    fn one_noise_free_line_scores_n_squared() {
        let mut m = MapScore::default();
        let n = 40;
        m.reset(n, 1.0);
        let idx: Vec<u32> = (0..n as u32).collect();
        let q = vec![1.0; n];
        assert_eq!(m.eval_add(&idx, &q), (n * n) as f64);
        assert_eq!(add(&mut m, &idx, &q), 0);
        assert_eq!(m.score(), (n * n) as f64);
        // The same line twice shares every point: H = 2 (n/2)², lower.
        assert!(m.eval_add(&idx, &q) < m.score());
    }

    #[test]
    fn add_then_remove_restores_h() {
        let mut m = MapScore::default();
        m.reset(30, 1.0);
        add(&mut m, &(0..20).collect::<Vec<_>>(), &[0.9; 20]);
        let before = m.score();
        let idx: Vec<u32> = (15..30).collect();
        let j = add(&mut m, &idx, &[0.5; 15]);
        let h = m.eval_remove(j);
        m.commit_remove(j);
        assert!(close(h, before) && close(m.score(), before));
        assert!(close(m.recomputed(), before));
    }

    #[test]
    fn incremental_equals_recomputed_on_random_maps() {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(9);
        let mut m = MapScore::default();
        for &(n, t_c) in &[(50usize, 1.0), (200, 0.5), (120, 2.0)] {
            m.reset(n, t_c);
            let mut idx = Vec::new();
            let mut q = Vec::new();
            // More than 64 lines at once: the slots grow past one mask word.
            for step in 0..400 {
                let lines = m.active().count();
                if lines > 0 && (lines > 140 || rng.random_bool(0.3)) {
                    let j = m.active().nth(rng.random_range(0..lines)).unwrap();
                    let h = m.eval_remove(j);
                    m.commit_remove(j);
                    assert!(close(h, m.score()), "step {step}");
                } else {
                    idx.clear();
                    q.clear();
                    let a = rng.random_range(0..n);
                    let b = (a + rng.random_range(1..20)).min(n);
                    for i in a..b {
                        if rng.random_bool(0.8) {
                            idx.push(i as u32);
                            q.push(rng.random_range(0.05..1.0));
                        }
                    }
                    if idx.is_empty() {
                        continue;
                    }
                    let j = add(&mut m, &idx, &q);
                    assert_eq!(m.row(j), &idx[..]);
                }
                assert!(close(m.score(), m.recomputed()), "step {step}");
            }
            assert!(m.cap > 64, "the map grew past 64 lines");
        }
    }

    #[test]
    fn one_word_maps_equal_recomputed() {
        // At most 64 lines: the one-word fast paths only.
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(17);
        let mut m = MapScore::default();
        let (mut idx, mut q) = (Vec::new(), Vec::new());
        for &(n, t_c) in &[(80usize, 1.0), (150, 0.4)] {
            m.reset(n, t_c);
            for step in 0..300 {
                let lines = m.active().count();
                if lines > 0 && (lines >= 60 || rng.random_bool(0.35)) {
                    let j = m.active().nth(rng.random_range(0..lines)).unwrap();
                    let h = m.eval_remove(j);
                    m.commit_remove(j);
                    assert!(close(h, m.score()), "step {step}");
                } else {
                    idx.clear();
                    q.clear();
                    let a = rng.random_range(0..n);
                    for i in a..(a + rng.random_range(1..30)).min(n) {
                        if rng.random_bool(0.7) {
                            idx.push(i as u32);
                            q.push(rng.random_range(0.05..1.0));
                        }
                    }
                    if !idx.is_empty() {
                        add(&mut m, &idx, &q);
                    }
                }
                assert!(close(m.score(), m.recomputed()), "step {step}");
            }
        }
        assert_eq!(m.cap, 64, "the map never grew past one mask word");
    }

    #[test]
    fn strongest_line_at_a_point() {
        let mut m = MapScore::default();
        m.reset(5, 1.0);
        add(&mut m, &[0, 1, 2], &[0.2, 0.9, 0.4]);
        add(&mut m, &[1, 2, 3], &[0.5, 0.6, 0.1]);
        assert_eq!(m.strongest(0), Some(0));
        assert_eq!(m.strongest(1), Some(0));
        assert_eq!(m.strongest(2), Some(1));
        assert_eq!(m.strongest(4), None);
    }
}
