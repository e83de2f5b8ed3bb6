//! Items grouped by a key in `0..keys`, stored compressed (one buffer, one start offset per key):
//! the vertex → face table, a sparse pattern's columns, a vertex's directed edges. Built by
//! counting sort — a count per key, then each item placed — which on 10k-vertex meshes costs a
//! fraction of sorting the items or of one vector per key.

/// Items grouped by key; within a key they keep the order they were emitted in.
#[derive(Debug, Clone, Default)]
pub struct Buckets<T> {
    start: Vec<usize>,
    items: Vec<T>,
}

impl<T: Copy + Default> Buckets<T> {
    /// Groups what `emit` gives its sink, `(key, item)` with `key < keys` (others are dropped).
    /// `emit` is called twice — once to count, once to place — and must give the same items
    /// both times.
    pub fn build(keys: usize, emit: impl Fn(&mut dyn FnMut(usize, T))) -> Self {
        let mut start = vec![0usize; keys + 1];
        emit(&mut |k, _| {
            if k < keys {
                start[k + 1] += 1;
            }
        });
        for k in 0..keys {
            start[k + 1] += start[k];
        }
        let mut items = vec![T::default(); start[keys]];
        let mut fill = start.clone();
        emit(&mut |k, item| {
            if k < keys {
                items[fill[k]] = item;
                fill[k] += 1;
            }
        });
        Buckets { start, items }
    }
}

impl<T> Buckets<T> {
    /// How many keys there are (`keys` given to [`Self::build`]).
    pub fn keys(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// The items of key `k`.
    pub fn of(&self, k: usize) -> &[T] {
        &self.items[self.start[k]..self.start[k + 1]]
    }

    pub fn of_mut(&mut self, k: usize) -> &mut [T] {
        &mut self.items[self.start[k]..self.start[k + 1]]
    }

    /// Start offsets (one per key, then the total) and the items.
    pub fn into_parts(self) -> (Vec<usize>, Vec<T>) {
        (self.start, self.items)
    }
}

#[cfg(test)]
mod tests {
    use super::Buckets;

    #[test]
    fn items_are_grouped_by_key_in_the_order_emitted() {
        let data = [(2, 'a'), (0, 'b'), (2, 'c'), (7, 'x'), (0, 'd')];
        let b = Buckets::build(3, |sink| {
            for &(k, c) in &data {
                sink(k, c);
            }
        });
        assert_eq!(b.of(0), &['b', 'd']);
        assert_eq!(b.of(1), &[] as &[char]);
        assert_eq!(b.of(2), &['a', 'c']);
        let (start, items) = b.into_parts();
        assert_eq!(start, vec![0, 2, 2, 4]);
        assert_eq!(items, vec!['b', 'd', 'a', 'c']);
    }
}
