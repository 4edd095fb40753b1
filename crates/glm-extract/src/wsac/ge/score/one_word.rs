//! The one-word fast path of [`MapScore`]: up to 64 lines (nearly every scan), the
//! evaluations with one mask word per point, in registers and without bounds checks.
//! The same operations in the same order as the general forms, so the same bits.
use super::{MapScore, inv_d};

/// Σ col[b] over the set bits b of `m`, ascending (one row of 64 slots: no bounds
/// checks).
#[inline(always)]
pub(super) fn sum_word(col: &[f64; 64], mut m: u64) -> f64 {
    let mut s = 0.0;
    while m != 0 {
        s += col[(m.trailing_zeros() & 63) as usize];
        m &= m - 1;
    }
    s
}

/// `spread_bits` of the parent module on one row of 64 slots, without bounds checks.
#[inline(always)]
fn spread_word(dh: &mut [f64; 64], col: &[f64; 64], mut m: u64, delta: f64) {
    while m != 0 {
        let b = (m.trailing_zeros() & 63) as usize;
        m &= m - 1;
        dh[b] += col[b] * delta;
    }
}

/// The per-point state of a one-word map (64 line slots), cut to its `n` points so
/// that one bounds check per point covers every look-up.
struct OneWord<'a> {
    w: &'a [[f64; 64]],
    mask: &'a [u64],
    s: &'a [f64],
    inv_s: &'a [f64],
    dh: &'a mut [f64; 64],
}

impl<'a> OneWord<'a> {
    /// The views of `m` (`None` unless it has exactly one mask word per point).
    #[inline(always)]
    fn of(m: &'a mut MapScore) -> Option<OneWord<'a>> {
        let n = m.n;
        if m.words != 1 || m.cap != 64 {
            return None;
        }
        let w = m.w.as_chunks::<64>().0.get(..n)?;
        Some(OneWord {
            w,
            mask: m.mask.get(..n)?,
            s: m.s.get(..n)?,
            inv_s: m.inv_s.get(..n)?,
            dh: m.dh.first_chunk_mut::<64>()?,
        })
    }
}

impl MapScore {
    /// [`MapScore::clear_delta`] with one mask word.
    #[inline(always)]
    fn clear_delta_one_word(&mut self) {
        let mut m = self.touched[0];
        if let Some(dh) = self.dh.first_chunk_mut::<64>() {
            while m != 0 {
                let b = (m.trailing_zeros() & 63) as usize;
                m &= m - 1;
                dh[b] = 0.0;
            }
        }
        self.touched[0] = 0;
        self.h_new = 0.0;
    }

    /// Σ_j ((h_j + Δh_j)² − h_j²) over the lines of `touched` (one mask word).
    #[inline(always)]
    fn score_change_one_word(&self, touched: u64) -> f64 {
        let (Some(dh), Some(h)) = (self.dh.first_chunk::<64>(), self.h.first_chunk::<64>()) else {
            return 0.0;
        };
        let mut m = touched;
        let mut change = 0.0;
        while m != 0 {
            let b = (m.trailing_zeros() & 63) as usize;
            m &= m - 1;
            change += dh[b] * (2.0 * h[b] + dh[b]);
        }
        change
    }

    /// [`MapScore::eval_add`] with one mask word.
    pub(super) fn eval_add_one_word(&mut self, idx: &[u32], q: &[f64]) -> f64 {
        self.clear_delta_one_word();
        let t_c = self.t_c;
        let n = self.n;
        let Some(one) = OneWord::of(self) else {
            return self.score;
        };
        let mut h_new = 0.0;
        let mut touched = 0u64;
        for (&i, &qi) in idx.iter().zip(q) {
            let i = i as usize;
            if i >= n {
                continue;
            }
            let s = one.s[i];
            let inv_new = inv_d(s + qi, t_c);
            h_new += qi * inv_new;
            let m = one.mask[i];
            if m != 0 {
                let delta = inv_new - one.inv_s[i];
                spread_word(one.dh, &one.w[i], m, delta);
                touched |= m;
            }
        }
        self.touched[0] = touched;
        self.h_new = h_new;
        self.score + h_new * h_new + self.score_change_one_word(touched)
    }

    /// [`MapScore::eval_remove`] with one mask word.
    pub(super) fn eval_remove_one_word(&mut self, j: usize) -> f64 {
        self.clear_delta_one_word();
        let t_c = self.t_c;
        let n = self.n;
        let bit = 1u64 << j;
        let row = std::mem::take(&mut self.rows[j]);
        let mut touched = 0u64;
        if let Some(one) = OneWord::of(self) {
            for &i in &row {
                let i = i as usize;
                if i >= n {
                    continue;
                }
                let m = one.mask[i] & !bit;
                if m != 0 {
                    let col = &one.w[i];
                    let delta = inv_d(sum_word(col, m), t_c) - one.inv_s[i];
                    spread_word(one.dh, col, m, delta);
                    touched |= m;
                }
            }
        }
        self.rows[j] = row;
        self.touched[0] = touched;
        self.score - self.h[j] * self.h[j] + self.score_change_one_word(touched)
    }
}
