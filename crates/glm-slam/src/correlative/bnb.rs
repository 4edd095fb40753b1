//! The branch and bound of the correlative search (SPEC §5; Hess et al. 2016 §IV-C):
//! blocks of 2^h × 2^h translations at one rotation, bounded by the max-pooled raster
//! of level h, expanded best first.
//!
//! The nodes are totally ordered (bound, then finer level, then nearer the guess, then
//! indices), so the result, the first exact node popped, is a function of the nodes
//! that are ever pushed with a key above it, not of the queue. Every node whose bound
//! is below the score of some exact (level-0) node pops after the result: such nodes
//! are never pushed. The incumbent that bounds them starts at the score of a greedy
//! dive (the best child at every level from the best top-level block) and rises with
//! every exact child scored; the queue stays small and the result is the one the
//! unpruned best-first search returns.
use super::Raster;
use std::collections::BinaryHeap;

/// A block of translations at one rotation with its bound (exact at level 0):
/// rotation index `k` (0 is `−kmax` steps from the guess) and the shift of the
/// block's lower corner in cells.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct Candidate {
    pub(super) k: i32,
    pub(super) dx: i32,
    pub(super) dy: i32,
    pub(super) score: u32,
}

/// A node of the branch and bound: a block of 2^level × 2^level translations at
/// one rotation, with an upper bound of its scores (exact at level 0). Ordered by
/// bound, then finer level, then nearer the guess, then lower rotation and shift
/// indices (deterministic): one integer whose bit fields, most significant first,
/// are the bound, `15 − level`, and the complements of `near`, `k`, `dx`, `dy`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Node(u128);

/// Bit widths of a [`Node`]'s fields below the bound.
const LEVEL_BITS: u32 = 4;
const NEAR_BITS: u32 = 26;
const K_BITS: u32 = 25;
const SHIFT_BITS: u32 = 12;
/// Added to a shift (at most 1000 cells either way) to make it non-negative.
const SHIFT_BIAS: i32 = 1 << (SHIFT_BITS - 1);
// `CorrelativeOptions::validate` bounds the rotations by 2^21 + 1 (k fits its 25
// bits, near its 26) and the shifts by ±1000 cells (12 bits with the bias).

fn mask(bits: u32) -> u128 {
    (1u128 << bits) - 1
}

impl Node {
    /// `near`: rotation steps plus shift cells from the guess.
    fn new(c: &Candidate, level: usize, near: u32) -> Node {
        let field = |v: u128, bits: u32, at: &mut u32| {
            *at -= bits;
            (v & mask(bits)) << *at
        };
        let mut at = 96;
        let mut key = (c.score as u128) << 96;
        key |= field((15 - level) as u128, LEVEL_BITS, &mut at);
        key |= field(!(near as u128), NEAR_BITS, &mut at);
        key |= field(!(c.k as u128), K_BITS, &mut at);
        key |= field(!((c.dx + SHIFT_BIAS) as u128), SHIFT_BITS, &mut at);
        key |= field(!((c.dy + SHIFT_BIAS) as u128), SHIFT_BITS, &mut at);
        Node(key)
    }

    fn level(&self) -> usize {
        15 - ((self.0 >> (96 - LEVEL_BITS)) & mask(LEVEL_BITS)) as usize
    }

    fn candidate(&self) -> Candidate {
        let field = |at: u32, bits: u32| (!(self.0 >> at) & mask(bits)) as i32;
        let dy_at = 96 - LEVEL_BITS - NEAR_BITS - K_BITS - 2 * SHIFT_BITS;
        Candidate {
            k: field(dy_at + 2 * SHIFT_BITS, K_BITS),
            dx: field(dy_at + SHIFT_BITS, SHIFT_BITS) - SHIFT_BIAS,
            dy: field(dy_at, SHIFT_BITS) - SHIFT_BIAS,
            score: (self.0 >> 96) as u32,
        }
    }
}

/// The search tree of one correlative search: the padded raster pyramid, the cells
/// of the rotated current points, and the window.
pub(super) struct Tree<'a> {
    /// Padded rasters, level by level ([`Raster`]).
    pub(super) levels: &'a [Vec<u8>],
    /// Per rotation, the padded-raster indices of the current points' cells.
    pub(super) cells: &'a [u32],
    /// Current points per rotation.
    pub(super) n: usize,
    /// Rotations `0..=2·kmax`; `kmax` is the guess's heading.
    pub(super) kmax: i32,
    /// Shifts `−wmax..=wmax` cells in x and y.
    pub(super) wmax: i32,
    /// The rasters' geometry.
    pub(super) raster: &'a Raster,
}

impl Tree<'_> {
    /// The cells of rotation `k`.
    pub(super) fn cells(&self, k: i32) -> &[u32] {
        &self.cells[k as usize * self.n..(k as usize + 1) * self.n]
    }

    fn near(&self, c: &Candidate) -> u32 {
        ((c.k - self.kmax).abs() + c.dx.abs() + c.dy.abs()) as u32
    }

    fn node(&self, c: &Candidate, level: usize) -> Node {
        Node::new(c, level, self.near(c))
    }

    /// The top-level blocks (`level`, of 2^level cells) of every rotation with their
    /// bounds, into `out`.
    pub(super) fn top(&self, level: usize, out: &mut Vec<Candidate>) {
        let block = 1i32 << level;
        let grid = &self.levels[level];
        out.clear();
        let along: Vec<i32> = (0..)
            .map(|i| -self.wmax + i * block)
            .take_while(|&d| d <= self.wmax)
            .collect();
        for k in 0..(2 * self.kmax + 1) {
            let cells = self.cells(k);
            for &dy in &along {
                // Four neighbouring blocks along a row share cache lines.
                let mut quads = along.chunks_exact(4);
                for q in quads.by_ref() {
                    let off = [0, 1, 2, 3].map(|i| self.raster.offset(q[i], dy));
                    let s = score4(grid, cells, off);
                    for (&dx, score) in q.iter().zip(s) {
                        out.push(Candidate { k, dx, dy, score });
                    }
                }
                for &dx in quads.remainder() {
                    let score = score(grid, cells, self.raster.offset(dx, dy));
                    out.push(Candidate { k, dx, dy, score });
                }
            }
        }
    }

    /// The children (level `h − 1`) of the block `c` of level `h > 0` that start
    /// within the window, with their bounds; their number.
    fn children(&self, c: &Candidate, h: usize, out: &mut [Candidate; 4]) -> usize {
        let half = 1i32 << (h - 1);
        let grid = &self.levels[h - 1];
        let cells = self.cells(c.k);
        let r = self.raster;
        let (x1, y1) = (c.dx + half <= self.wmax, c.dy + half <= self.wmax);
        let kid = |dx: i32, dy: i32, score: u32| Candidate {
            k: c.k,
            dx,
            dy,
            score,
        };
        if x1 && y1 {
            let s = score4(
                grid,
                cells,
                [
                    r.offset(c.dx, c.dy),
                    r.offset(c.dx, c.dy + half),
                    r.offset(c.dx + half, c.dy),
                    r.offset(c.dx + half, c.dy + half),
                ],
            );
            out[0] = kid(c.dx, c.dy, s[0]);
            out[1] = kid(c.dx, c.dy + half, s[1]);
            out[2] = kid(c.dx + half, c.dy, s[2]);
            out[3] = kid(c.dx + half, c.dy + half, s[3]);
            return 4;
        }
        let mut m = 0;
        for dx in [c.dx, c.dx + half] {
            for dy in [c.dy, c.dy + half] {
                if dx > self.wmax || dy > self.wmax {
                    continue;
                }
                out[m] = kid(dx, dy, score(grid, cells, r.offset(dx, dy)));
                m += 1;
            }
        }
        m
    }

    /// The exact node reached from `c` (of level `h`) by the best child at every level.
    /// Its score, a floor of the best exact score.
    fn dive(&self, mut c: Candidate, h: usize) -> Option<u32> {
        let mut kids = [Candidate::default(); 4];
        for l in (1..=h).rev() {
            let m = self.children(&c, l, &mut kids);
            // A block starting within the window has its first child there.
            c = *kids[..m]
                .iter()
                .max_by(|a, b| self.node(a, l - 1).cmp(&self.node(b, l - 1)))?;
        }
        Some(c.score)
    }

    /// The best exact node scoring at least `min` (the first popped by best-first
    /// search over `top`, the blocks of level `top_level`), or `None`.
    pub(super) fn best(
        &self,
        top: &[Candidate],
        top_level: usize,
        min: u32,
        heaps: &mut [BinaryHeap<Node>; 2],
    ) -> Option<Candidate> {
        let start = top
            .iter()
            .filter(|c| c.score >= min)
            .max_by(|a, b| self.node(a, top_level).cmp(&self.node(b, top_level)))?;
        // No node bounded below an exact score pops before the result.
        let mut floor = min.max(self.dive(*start, top_level).unwrap_or(0));
        // The top-level blocks in one heap (built at once), their descendants in
        // another: the next node is the larger of the two tops.
        let mut open = std::mem::take(&mut heaps[0]).into_vec();
        open.clear();
        open.extend(
            top.iter()
                .filter(|c| c.score >= floor)
                .map(|c| self.node(c, top_level)),
        );
        heaps[0] = BinaryHeap::from(open);
        let [tops, below] = heaps;
        below.clear();
        let mut kids = [Candidate::default(); 4];
        loop {
            let node = match (tops.peek(), below.peek()) {
                (Some(a), Some(b)) if a > b => tops.pop(),
                (_, Some(_)) => below.pop(),
                _ => tops.pop(),
            };
            let node = node?;
            let h = node.level();
            if h == 0 {
                return Some(node.candidate());
            }
            let m = self.children(&node.candidate(), h, &mut kids);
            for kid in &kids[..m] {
                if kid.score >= floor {
                    if h == 1 {
                        floor = kid.score;
                    }
                    below.push(self.node(kid, h - 1));
                }
            }
        }
    }

    /// [`Tree::best`] without pruning: every node scoring at least `min` is pushed
    /// (the reference the pruned search must equal).
    #[cfg(test)]
    pub(super) fn best_unpruned(
        &self,
        top: &[Candidate],
        top_level: usize,
        min: u32,
    ) -> Option<Candidate> {
        use std::cmp::Reverse;
        // The order of a node's key, spelt out field by field.
        type Key = (
            u32,
            Reverse<usize>,
            Reverse<u32>,
            Reverse<i32>,
            Reverse<i32>,
            Reverse<i32>,
        );
        let key = |c: &Candidate, level: usize| -> Key {
            (
                c.score,
                Reverse(level),
                Reverse(self.near(c)),
                Reverse(c.k),
                Reverse(c.dx),
                Reverse(c.dy),
            )
        };
        let mut heap: BinaryHeap<Key> = top
            .iter()
            .filter(|c| c.score >= min)
            .map(|c| key(c, top_level))
            .collect();
        while let Some(node) = heap.pop() {
            let (bound, Reverse(h), _, Reverse(k), Reverse(dx0), Reverse(dy0)) = node;
            if h == 0 {
                return Some(Candidate {
                    k,
                    dx: dx0,
                    dy: dy0,
                    score: bound,
                });
            }
            let half = 1i32 << (h - 1);
            for dx in [dx0, dx0 + half] {
                for dy in [dy0, dy0 + half] {
                    if dx > self.wmax || dy > self.wmax {
                        continue;
                    }
                    let score = score(
                        &self.levels[h - 1],
                        self.cells(k),
                        self.raster.offset(dx, dy),
                    );
                    if score >= min {
                        heap.push(key(&Candidate { k, dx, dy, score }, h - 1));
                    }
                }
            }
        }
        None
    }
}

/// Σ of the padded `grid` at the cells shifted by `offset` ([`Raster::offset`]).
#[inline]
pub(super) fn score(grid: &[u8], cells: &[u32], offset: isize) -> u32 {
    cells
        .iter()
        .map(|&c| grid[(c as isize + offset) as usize] as u32)
        .sum()
}

/// [`score`] at four offsets in one pass over the cells.
#[inline]
fn score4(grid: &[u8], cells: &[u32], offset: [isize; 4]) -> [u32; 4] {
    let mut s = [0u32; 4];
    for &c in cells {
        let c = c as isize;
        for (t, &o) in s.iter_mut().zip(&offset) {
            *t += grid[(c + o) as usize] as u32;
        }
    }
    s
}
