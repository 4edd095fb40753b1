//! The likelihood-field rasters of the correlative search (SPEC §5; Olson 2009 §III;
//! Hess et al. 2016 §IV-C): the reference's field at the finest resolution and its
//! max-pooled pyramid, each with a zero margin wide enough for every shift of the
//! window.
use super::{Correlative, Scratch, floor_i32};
use crate::Keyframe;

/// The raster geometry: origin of cell (0, 0)'s lower corner and size.
#[derive(Debug, Clone, Copy)]
pub(super) struct Raster {
    pub(super) ox: f64,
    pub(super) oy: f64,
    pub(super) w: usize,
    pub(super) h: usize,
    /// Zero margin of the padded levels on every side (cells).
    pub(super) margin: usize,
}

impl Raster {
    /// Row length of the padded levels.
    pub(super) fn stride(&self) -> usize {
        self.w + 2 * self.margin
    }

    /// Index offset in the padded levels of a shift by (dx, dy) cells.
    pub(super) fn offset(&self, dx: i32, dy: i32) -> isize {
        dy as isize * self.stride() as isize + dx as isize
    }
}

impl Correlative {
    /// The likelihood field of the reference points within range and its max-pooled
    /// pyramid, copied into `s.padded` with `margin` zero cells on every side; `None`
    /// without such points.
    pub(super) fn rasterise(
        &self,
        reference: &Keyframe,
        s: &mut Scratch,
        margin: usize,
    ) -> Option<Raster> {
        let o = &self.options;
        let res = o.resolution;
        let r2 = o.max_range * o.max_range;
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        let mut any = false;
        for (&x, &y) in reference.x().iter().zip(reference.y()) {
            if x * x + y * y <= r2 {
                any = true;
                x0 = x0.min(x);
                y0 = y0.min(y);
                x1 = x1.max(x);
                y1 = y1.max(y);
            }
        }
        if !any {
            return None;
        }
        let radius = (3.0 * o.sigma / res).ceil() as i64;
        // Zero cells below the data: a top-level block starting left of the raster
        // holds no data.
        let pad = (1i64 << (o.depth - 1)) + radius + 1;
        let ox = x0 - pad as f64 * res;
        let oy = y0 - pad as f64 * res;
        let w = ((x1 - x0) / res).ceil() as usize + (pad + radius + 2) as usize;
        let h = ((y1 - y0) / res).ceil() as usize + (pad + radius + 2) as usize;
        let raster = Raster {
            ox,
            oy,
            w,
            h,
            margin,
        };
        s.levels.resize_with(o.depth, Vec::new);
        let base = &mut s.levels[0];
        base.clear();
        base.resize(w * h, 0);
        let inv = -0.5 / (o.sigma * o.sigma);
        // exp(−(cx² + cy²)/2σ²) = exp(−cx²/2σ²) · exp(−cy²/2σ²): one row and one
        // column of factors per point.
        let side = (2 * radius + 1) as usize;
        let (mut fx, mut fy) = ([0.0f64; 64], [0.0f64; 64]);
        let side = side.min(64);
        for (&x, &y) in reference.x().iter().zip(reference.y()) {
            if x * x + y * y > r2 {
                continue;
            }
            let ci = floor_i32((x - ox) / res) as i64 - radius;
            let cj = floor_i32((y - oy) / res) as i64 - radius;
            for t in 0..side {
                let cx = ox + ((ci + t as i64) as f64 + 0.5) * res - x;
                let cy = oy + ((cj + t as i64) as f64 + 0.5) * res - y;
                fx[t] = (cx * cx * inv).exp();
                fy[t] = 255.0 * (cy * cy * inv).exp();
            }
            for (tj, &gy) in fy[..side].iter().enumerate() {
                let j = cj + tj as i64;
                if j < 0 || j >= h as i64 {
                    continue;
                }
                let row = j as usize * w;
                for (ti, &gx) in fx[..side].iter().enumerate() {
                    let i = ci + ti as i64;
                    if i < 0 || i >= w as i64 {
                        continue;
                    }
                    let v = (gx * gy + 0.5) as u8;
                    let cell = &mut base[row + i as usize];
                    *cell = (*cell).max(v);
                }
            }
        }
        // Level l: max over [i, i + 2^l) × [j, j + 2^l), from level l − 1 by a row
        // pass and a column pass with shift 2^(l−1).
        for l in 1..o.depth {
            let sh = 1usize << (l - 1);
            let (lower, upper) = s.levels.split_at_mut(l);
            let prev = &lower[l - 1];
            let tmp = &mut s.tmp;
            tmp.clear();
            tmp.extend_from_slice(prev);
            if sh < w {
                for j in 0..h {
                    let row = &prev[j * w..(j + 1) * w];
                    let out = &mut tmp[j * w..(j + 1) * w - sh];
                    for (t, &b) in out.iter_mut().zip(&row[sh..]) {
                        *t = (*t).max(b);
                    }
                }
            }
            let cur = &mut upper[0];
            cur.clear();
            cur.extend_from_slice(tmp);
            if sh < h {
                let tail = &tmp[sh * w..];
                for (t, &b) in cur[..(h - sh) * w].iter_mut().zip(tail) {
                    *t = (*t).max(b);
                }
            }
        }
        let stride = raster.stride();
        s.padded.resize_with(o.depth, Vec::new);
        for (dst, src) in s.padded.iter_mut().zip(&s.levels) {
            dst.clear();
            dst.resize(stride * (h + 2 * margin), 0);
            for (j, row) in src.chunks_exact(w).enumerate() {
                let at = (j + margin) * stride + margin;
                dst[at..at + w].copy_from_slice(row);
            }
        }
        Some(raster)
    }
}
