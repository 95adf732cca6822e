//! The neighbour table: every slot's neighbours in one flat array.

use rayon::prelude::*;

/// Neighbour lists of every slot in one flat table of slot indices: each slot owns a row, the
/// [`counts`](Self::counts)`[i]` entries of [`indices`](Self::indices) from
/// [`starts`](Self::starts)`[i]` on, sorted by slot (nothing for a dead slot), and a bit mask
/// that marks which of them are its neighbours.
///
/// A row holds every particle within the pair rule of [`crate::neighbour`] and may hold a few
/// more: a search with a skin ([`crate::CellList`]) keeps the particles within a slightly larger
/// radius as candidates, so that most searches need not touch the cells nor rewrite the table,
/// only test the candidates again and mark the neighbours among them. [`NeighbourList::of`]
/// gives the neighbours alone. A bit per entry rather than a second table of neighbours: a few
/// bytes per particle instead of a copy of the lists, and the loops that read the neighbours
/// skip the others without a branch that the processor cannot predict.
///
/// Flat arrays throughout, so that another backend (a GPU) can take them as they are.
#[derive(Debug, Clone, Default)]
pub struct NeighbourList {
    /// Start of each slot's row in `indices`.
    start: Vec<usize>,
    /// Entries in each row.
    count: Vec<u32>,
    /// Room of each row.
    room: Vec<u32>,
    indices: Vec<u32>,
    /// First word of each row's neighbour mask in `masks` (one entry more than slots): bit `k`
    /// of the row's words marks entry `k` of the row.
    mask_start: Vec<u32>,
    masks: Vec<u64>,
    generation: u64,
    /// The search whose candidates the rows hold (0: none).
    owner: u64,
    /// The row length that every thread's row buffer has room for.
    reserved: usize,
}

thread_local! {
    /// A row under construction per thread, kept between builds so that building allocates
    /// nothing once the rows have been seen at their longest.
    static ROW: std::cell::RefCell<Vec<u32>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Storage of the table (rows or masks), shared by the threads that fill disjoint rows of it.
#[derive(Clone, Copy)]
struct RowsPtr<T>(*mut T);
// SAFETY: each thread touches only the rows of the slots it was handed, which are disjoint
// ranges of the allocation, and nothing else reads or writes the table meanwhile.
unsafe impl<T> Sync for RowsPtr<T> {}
unsafe impl<T> Send for RowsPtr<T> {}

impl<T> RowsPtr<T> {
    /// Row `start..start + len`.
    ///
    /// # Safety
    /// The range lies in the allocation and no other live reference overlaps it.
    #[allow(clippy::mut_from_ref)]
    unsafe fn row(&self, start: usize, len: usize) -> &mut [T] {
        std::slice::from_raw_parts_mut(self.0.add(start), len)
    }
}

/// The neighbours of one slot ([`NeighbourList::of`]), in increasing slot order.
#[derive(Debug, Clone)]
pub struct Neighbours<'a> {
    row: &'a [u32],
    words: &'a [u64],
    /// Word being read, and its bits not yet read.
    word: usize,
    bits: u64,
}

impl Iterator for Neighbours<'_> {
    type Item = u32;

    #[inline]
    fn next(&mut self) -> Option<u32> {
        while self.bits == 0 {
            self.word += 1;
            self.bits = *self.words.get(self.word)?;
        }
        let k = self.bits.trailing_zeros() as usize;
        self.bits &= self.bits - 1;
        Some(self.row[self.word * 64 + k])
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.len();
        (n, Some(n))
    }
}

impl ExactSizeIterator for Neighbours<'_> {
    fn len(&self) -> usize {
        let rest: u32 = self.words.get(self.word + 1..).map_or(0, |w| w.iter().map(|x| x.count_ones()).sum());
        (self.bits.count_ones() + rest) as usize
    }
}

impl PartialEq for NeighbourList {
    /// Equal when the slots and their neighbours are (whatever candidates the rows hold, and
    /// wherever in the table each row lies).
    fn eq(&self, other: &Self) -> bool {
        self.generation == other.generation
            && self.len() == other.len()
            && (0..self.len()).all(|i| self.of(i).eq(other.of(i)))
    }
}

/// What a checkpoint keeps of the table: the neighbours, in compressed sparse rows (a search's
/// candidates are its own business, rebuilt by its next search).
#[derive(serde::Serialize, serde::Deserialize)]
struct Stored {
    offsets: Vec<usize>,
    indices: Vec<u32>,
    generation: u64,
}

impl serde::Serialize for NeighbourList {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut offsets = Vec::with_capacity(self.len() + 1);
        let mut indices = Vec::with_capacity(self.total_pairs());
        offsets.push(0);
        for i in 0..self.len() {
            indices.extend(self.of(i));
            offsets.push(indices.len());
        }
        Stored { offsets, indices, generation: self.generation }.serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for NeighbourList {
    fn deserialize<De: serde::Deserializer<'de>>(d: De) -> std::result::Result<Self, De::Error> {
        use serde::de::Error;
        let Stored { offsets, indices, generation } = Stored::deserialize(d)?;
        let n = offsets.len().saturating_sub(1);
        if offsets.first().is_some_and(|&o| o != 0)
            || offsets.windows(2).any(|w| w[1] < w[0] || w[1] - w[0] > u32::MAX as usize)
            || offsets.last().is_some_and(|&o| o != indices.len())
        {
            return Err(De::Error::custom("neighbour table offsets do not fit its indices"));
        }
        let count: Vec<u32> = offsets.windows(2).map(|w| (w[1] - w[0]) as u32).collect();
        if (0..n).any(|i| indices[offsets[i]..offsets[i + 1]].windows(2).any(|w| w[1] <= w[0])) {
            return Err(De::Error::custom("a neighbour row is not sorted by slot"));
        }
        let mut table =
            Self { start: offsets[..n].to_vec(), room: count.clone(), count, indices, generation, ..Self::default() };
        table.mark_all();
        Ok(table)
    }
}

impl NeighbourList {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Neighbours of slot `i` (never `i` itself), in increasing slot order.
    #[inline]
    pub fn of(&self, i: usize) -> Neighbours<'_> {
        let (row, words) = match (self.start.get(i), self.mask_start.get(i..i + 2)) {
            (Some(&a), Some(w)) => {
                (&self.indices[a..a + self.count[i] as usize], &self.masks[w[0] as usize..w[1] as usize])
            }
            _ => (&[][..], &[][..]),
        };
        Neighbours { row, words, word: 0, bits: words.first().copied().unwrap_or(0) }
    }

    /// Everything row `i` holds: its neighbours and a search's candidates, in slot order.
    pub fn row(&self, i: usize) -> &[u32] {
        match (self.start.get(i), self.count.get(i)) {
            (Some(&a), Some(&c)) => &self.indices[a..a + c as usize],
            _ => &[],
        }
    }

    /// Number of slots covered.
    pub fn len(&self) -> usize {
        self.start.len()
    }

    /// Whether no slot is covered.
    pub fn is_empty(&self) -> bool {
        self.start.is_empty()
    }

    /// Total number of (directed) neighbour pairs.
    pub fn total_pairs(&self) -> usize {
        self.masks.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Total number of entries the rows hold, candidates included.
    pub fn total_entries(&self) -> usize {
        self.count.iter().map(|&c| c as usize).sum()
    }

    /// Start of each slot's row in [`indices`](Self::indices).
    pub fn starts(&self) -> &[usize] {
        &self.start
    }

    /// Number of entries in each row.
    pub fn counts(&self) -> &[u32] {
        &self.count
    }

    /// The rows, one after another, with free room between some of them.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// First word of each row's neighbour mask in [`masks`](Self::masks), with one entry more
    /// than slots.
    pub fn mask_starts(&self) -> &[u32] {
        &self.mask_start
    }

    /// The neighbour masks: bit `k` of a row's words (64 entries to a word) marks entry `k` of
    /// the row as a neighbour.
    pub fn masks(&self) -> &[u64] {
        &self.masks
    }

    /// The [`Particles::generation`](crate::Particles::generation) the lists were built for.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Bytes the table holds (its capacity, not only what is in use).
    pub fn heap_bytes(&self) -> usize {
        self.start.capacity() * std::mem::size_of::<usize>()
            + (self.count.capacity() + self.room.capacity() + self.indices.capacity()) * 4
            + self.mask_start.capacity() * 4
            + self.masks.capacity() * 8
    }

    /// Rebuilds the table for `n` slots, for search implementations: `row(i, out)` pushes the
    /// neighbours of slot `i` onto the empty `out`, sorted by slot, and must push the same ones
    /// each time it is called for the same `i`. Rows are built in parallel, each twice (once to
    /// size the table, once to fill it), so that the table is as large as its rows and nothing
    /// is allocated once its capacity has been reached.
    pub fn build(&mut self, n: usize, generation: u64, row: impl Fn(usize, &mut Vec<u32>) + Sync) {
        self.build_rows(n, generation, 0, |i, out, _| row(i, out), |_| 0);
        self.mark_all();
    }

    /// As [`build`](Self::build), marked as the candidates of search `owner` (no neighbour marked
    /// until [`mark`](Self::mark)); `row`'s third argument says that only the row's length is
    /// wanted (it need not be sorted).
    ///
    /// The rows of the slots for which `transposed` holds are not asked of `row`: they are the
    /// transpose of the others (slot `i` lies in row `j` exactly when `j` lies in row `i`, which
    /// `row` must then guarantee, and no such row holds another such slot). Fixed boundary
    /// particles are these: their rows hold only the moving particles around them, and
    /// scanning their cells, mostly other walls, was most of a build where walls are most of the
    /// particles.
    pub(crate) fn build_candidates(
        &mut self,
        n: usize,
        generation: u64,
        owner: u64,
        row: impl Fn(usize, &mut Vec<u32>, bool) + Sync,
        transposed: impl Fn(usize) -> bool + Sync,
    ) {
        self.build_rows(
            n,
            generation,
            owner,
            |i, out, counting| {
                if !transposed(i) {
                    row(i, out, counting)
                }
            },
            |r| r.iter().filter(|&&j| transposed(j as usize)).count(),
        );
        // Each transposed row's length, then its place after all the others, then its entries:
        // the rows are read in slot order, so each transposed row comes out sorted.
        let (start, count, indices) = (&self.start, &mut self.count, &self.indices);
        for i in 0..n {
            if transposed(i) {
                continue;
            }
            let (a, len) = (start[i], count[i] as usize);
            for &j in &indices[a..a + len] {
                if transposed(j as usize) {
                    count[j as usize] += 1;
                }
            }
        }
        let mut total = self.indices.len();
        for i in 0..n {
            if transposed(i) {
                self.start[i] = total;
                total += self.count[i] as usize;
                self.room[i] = 0;
            }
        }
        self.indices.resize(total, 0);
        for i in 0..n {
            if transposed(i) {
                continue;
            }
            let (a, len) = (self.start[i], self.count[i] as usize);
            for k in a..a + len {
                let j = self.indices[k] as usize;
                if transposed(j) {
                    let at = self.start[j] + self.room[j] as usize;
                    self.indices[at] = i as u32;
                    self.room[j] += 1;
                }
            }
        }
    }

    /// Builds the rows; `extra(row)` is room to keep after them for each row's sake (the
    /// transposed rows of [`build_candidates`](Self::build_candidates)), so that the table is
    /// allocated once at its final size.
    fn build_rows(
        &mut self,
        n: usize,
        generation: u64,
        owner: u64,
        row: impl Fn(usize, &mut Vec<u32>, bool) + Sync,
        extra: impl Fn(&[u32]) -> usize + Sync,
    ) {
        (self.generation, self.owner) = (generation, owner);
        let run = |i: usize, counting: bool, f: &mut dyn FnMut(&[u32])| {
            ROW.with_borrow_mut(|buf| {
                buf.clear();
                row(i, buf, counting);
                f(buf);
            })
        };
        self.count.clear();
        self.count.resize(n, 0);
        let extra: usize = self
            .count
            .par_iter_mut()
            .enumerate()
            .map(|(i, c)| {
                let mut more = 0;
                run(i, true, &mut |r| {
                    *c = r.len() as u32;
                    more = extra(r);
                });
                more
            })
            .sum();
        // Every thread's buffer gets room beyond the longest row, so that later builds allocate
        // nothing whichever thread work stealing hands a long row to (and the broadcast, which
        // allocates, runs only when the rows outgrow that room).
        let longest = self.count.iter().copied().max().unwrap_or(0) as usize;
        if longest > self.reserved {
            let room = longest + longest / 2 + 32;
            rayon::broadcast(|_| {
                ROW.with_borrow_mut(|buf| {
                    buf.clear();
                    buf.reserve(room);
                })
            });
            self.reserved = room;
        }
        self.room.clear();
        self.room.extend_from_slice(&self.count);
        self.start.clear();
        let mut total = 0;
        self.start.extend(self.count.iter().map(|&c| {
            total += c as usize;
            total - c as usize
        }));
        self.indices.clear();
        if self.indices.capacity() < total + extra {
            // Dropped first: growing in place would copy the old rows, and hold both, for
            // nothing.
            self.indices = Vec::with_capacity(total + extra);
        }
        self.indices.resize(total, 0);
        let rows = RowsPtr(self.indices.as_mut_ptr());
        let (start, count) = (&self.start, &self.count);
        (0..n).into_par_iter().for_each(|i| {
            let (a, len) = (start[i], count[i] as usize);
            if len == 0 {
                return;
            }
            run(i, false, &mut |r| {
                assert_eq!(r.len(), len, "neighbour row {i} changed between the two passes of a build");
                // SAFETY: row i's range, which no other thread touches.
                unsafe { rows.row(a, len) }.copy_from_slice(r);
            });
        });
    }

    /// Marks every entry of every row as a neighbour.
    fn mark_all(&mut self) {
        self.mark(self.generation, |_, _| true);
    }

    /// Marks the neighbours in every row: `keep(i, j)` tells whether entry `j` of row `i` is one,
    /// and the table is then up to date for the store's `generation`.
    pub(crate) fn mark(&mut self, generation: u64, keep: impl Fn(usize, u32) -> bool + Sync) {
        self.generation = generation;
        let n = self.len();
        self.mask_start.clear();
        let mut words = 0;
        self.mask_start.push(0);
        self.mask_start.extend(self.count.iter().map(|&c| {
            words += c.div_ceil(64);
            words
        }));
        let words = words as usize;
        self.masks.clear();
        self.masks.resize(words, 0);
        let masks = RowsPtr(self.masks.as_mut_ptr());
        let (start, count, mask_start, indices) = (&self.start, &self.count, &self.mask_start, &self.indices);
        (0..n).into_par_iter().for_each(|i| {
            let (w0, w1) = (mask_start[i] as usize, mask_start[i + 1] as usize);
            // SAFETY: row i's words, which no other thread touches.
            let words = unsafe { masks.row(w0, w1 - w0) };
            let row = &indices[start[i]..start[i] + count[i] as usize];
            for (word, chunk) in words.iter_mut().zip(row.chunks(64)) {
                let mut bits = 0u64;
                for (k, &j) in chunk.iter().enumerate() {
                    // Branch-free: whether a candidate is within reach is hard to predict.
                    bits |= u64::from(keep(i, j)) << k;
                }
                *word = bits;
            }
        });
    }

    /// The search whose candidates the rows hold (0: none).
    pub(crate) fn owner(&self) -> u64 {
        self.owner
    }

    /// Resizes to `n` slots, new ones with empty rows.
    pub(crate) fn resize(&mut self, n: usize) {
        let end = self.indices.len();
        self.start.resize(n, end);
        self.count.resize(n, 0);
        self.room.resize(n, 0);
    }

    /// Empties row `i`.
    pub(crate) fn clear_row(&mut self, i: usize) {
        self.count[i] = 0;
    }

    /// Removes `j` from row `i`, if it is there (the masks are stale until the next
    /// [`mark`](Self::mark), as after every change of the rows).
    pub(crate) fn remove(&mut self, i: usize, j: u32) {
        let (a, len) = (self.start[i], self.count[i] as usize);
        let row = &mut self.indices[a..a + len];
        if let Ok(k) = row.binary_search(&j) {
            row.copy_within(k + 1.., k);
            self.count[i] -= 1;
        }
    }

    /// Adds `j` to row `i` in its place, moving the row to the end of the table if it is full.
    pub(crate) fn insert(&mut self, i: usize, j: u32) {
        let Err(k) = self.row(i).binary_search(&j) else { return };
        if self.count[i] == self.room[i] {
            self.grow(i, self.count[i] as usize + 1);
        }
        let (a, len) = (self.start[i], self.count[i] as usize);
        let row = &mut self.indices[a..a + len + 1];
        row.copy_within(k..len, k + 1);
        row[k] = j;
        self.count[i] += 1;
    }

    /// Makes `js` (sorted) row `i`.
    pub(crate) fn set_row(&mut self, i: usize, js: &[u32]) {
        if js.len() > self.room[i] as usize {
            self.grow(i, js.len());
        }
        let a = self.start[i];
        self.indices[a..a + js.len()].copy_from_slice(js);
        self.count[i] = js.len() as u32;
    }

    /// Moves row `i` to the end of the table with room for at least `need` entries (and a quarter
    /// more, so that a row that grows by one at a time moves seldom). The room it leaves is not
    /// reused until the next build.
    fn grow(&mut self, i: usize, need: usize) {
        let room = need + need / 4 + 4;
        let (a, len) = (self.start[i], self.count[i] as usize);
        let end = self.indices.len();
        self.indices.resize(end + room, 0);
        self.indices.copy_within(a..a + len, end);
        self.start[i] = end;
        self.room[i] = room as u32;
    }
}
