//! Growable bit sets over `u64` words, for sets of map lines: whole sets
//! ([`BitSet`]) and the per-point masks WSAC-GE keeps in one flat buffer (a fixed
//! number of words per point, iterated with [`ones`]). Growing allocates; clearing
//! and reuse do not.

/// The indices of the set bits of `words`, ascending (bit b of word k is index
/// 64k + b).
#[inline]
pub(crate) fn ones(words: &[u64]) -> Ones<'_> {
    Ones {
        words,
        base: 0,
        cur: words.first().copied().unwrap_or(0),
    }
}

/// Whether any bit of `words` is set.
#[inline]
pub(crate) fn any(words: &[u64]) -> bool {
    words.iter().any(|&w| w != 0)
}

/// Iterator of [`ones`].
pub(crate) struct Ones<'a> {
    words: &'a [u64],
    base: usize,
    cur: u64,
}

impl Iterator for Ones<'_> {
    type Item = usize;

    #[inline]
    fn next(&mut self) -> Option<usize> {
        loop {
            if self.cur != 0 {
                let b = self.cur.trailing_zeros() as usize;
                self.cur &= self.cur - 1;
                return Some(self.base + b);
            }
            if self.words.len() <= 1 {
                return None;
            }
            self.words = &self.words[1..];
            self.base += 64;
            self.cur = self.words[0];
        }
    }
}

/// A set of small indices, one bit each, that grows on insertion.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct BitSet {
    words: Vec<u64>,
}

impl BitSet {
    /// Removes every index, keeping the storage.
    pub(crate) fn clear(&mut self) {
        self.words.fill(0);
    }

    /// Makes room for indices below `n` (never shrinks).
    pub(crate) fn reserve(&mut self, n: usize) {
        let w = n.div_ceil(64);
        if self.words.len() < w {
            self.words.resize(w, 0);
        }
    }

    #[inline]
    pub(crate) fn insert(&mut self, i: usize) {
        self.reserve(i + 1);
        self.words[i / 64] |= 1 << (i % 64);
    }

    #[inline]
    pub(crate) fn remove(&mut self, i: usize) {
        if let Some(w) = self.words.get_mut(i / 64) {
            *w &= !(1 << (i % 64));
        }
    }

    #[cfg(test)]
    pub(crate) fn contains(&self, i: usize) -> bool {
        self.words
            .get(i / 64)
            .is_some_and(|w| w & (1 << (i % 64)) != 0)
    }

    /// How many indices are in the set.
    pub(crate) fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    #[cfg(test)]
    pub(crate) fn is_empty(&self) -> bool {
        !any(&self.words)
    }

    /// The smallest index not in the set.
    pub(crate) fn first_absent(&self) -> usize {
        for (k, &w) in self.words.iter().enumerate() {
            if w != u64::MAX {
                return 64 * k + (!w).trailing_zeros() as usize;
            }
        }
        64 * self.words.len()
    }

    /// The indices, ascending.
    #[inline]
    pub(crate) fn iter(&self) -> Ones<'_> {
        ones(&self.words)
    }

    /// The smallest index ≥ `from` in the set.
    #[inline]
    pub(crate) fn next_from(&self, from: usize) -> Option<usize> {
        let mut k = from / 64;
        let mut w = self.words.get(k)? & (u64::MAX << (from % 64));
        loop {
            if w != 0 {
                return Some(64 * k + w.trailing_zeros() as usize);
            }
            k += 1;
            w = *self.words.get(k)?;
        }
    }

    /// The `k`-th smallest index (k < count).
    pub(crate) fn nth(&self, k: usize) -> Option<usize> {
        self.iter().nth(k)
    }

    /// Copies `other` into `self` (keeping the storage).
    pub(crate) fn copy_from(&mut self, other: &BitSet) {
        self.reserve(64 * other.words.len());
        self.words.fill(0);
        self.words[..other.words.len()].copy_from_slice(&other.words);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grows_and_iterates_in_order() {
        let mut s = BitSet::default();
        for i in [3, 64, 200, 0, 127] {
            s.insert(i);
        }
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![0, 3, 64, 127, 200]);
        assert_eq!(s.count(), 5);
        assert_eq!(s.nth(2), Some(64));
        assert_eq!(s.first_absent(), 1);
        assert_eq!(s.next_from(4), Some(64));
        assert_eq!(s.next_from(65), Some(127));
        assert_eq!(s.next_from(201), None);
        assert_eq!(s.next_from(1000), None);
        s.remove(64);
        assert!(!s.contains(64) && s.contains(127));
        let full = BitSet {
            words: vec![u64::MAX],
        };
        assert_eq!(full.first_absent(), 64);
        s.clear();
        assert!(s.is_empty());
        assert_eq!(ones(&[0, 0, 1 << 5]).collect::<Vec<_>>(), vec![133]);
        assert_eq!(ones(&[]).count(), 0);
    }
}
