//! A uniform grid over the mesh's faces projected to the canvas plane that is *updated* as the
//! vertices move instead of rebuilt: the layering search asks "which faces lie under this
//! contour vertex" every depth frame, and between two frames of a drag most faces stay in the
//! same cells. Rebuilding a CSR grid over all faces was ~60 % of the search (measured on the
//! quadruped); an update finds each point's cell, recomputes the cell range of the faces with a
//! corner that changed cell, and moves only the faces whose range changed.
//!
//! The grid covers the points' bounding box padded on every side, so faces can move a while
//! before the grid must be rebuilt (when a point leaves it or the points' extent doubles).
//! Candidate order within a cell is not the rebuild's order (faces are swapped out on removal);
//! the search breaks ties by face index, so what it finds does not depend on it.
//!
//! Positions are model-space px (canvas x right, y down).

use glam::DVec2;

/// Cells at most (bounds memory for absurd extents).
const MAX_CELLS: f64 = 1.0e6;

/// A face's cell range, inclusive: (c0, r0, c1, r1); `EMPTY` when a corner is not finite.
type Range = [u32; 4];
const EMPTY: Range = [u32::MAX, u32::MAX, 0, 0];
/// A point that is in no cell (not finite).
const NO_CELL: [u32; 2] = [u32::MAX, u32::MAX];

#[derive(Debug, Clone, Default)]
pub struct FaceGrid {
    origin: DVec2,
    cell: f64,
    /// 1 / `cell`: cells are found by multiplying, in `find_point_cells` and `candidates`
    /// alike, so a point inside a face's box always falls in one of the face's cells (both
    /// round the same monotonic way).
    inv_cell: f64,
    /// The last column and row, as floats (cell coordinates are clamped to them).
    last_cell: DVec2,
    cols: usize,
    rows: usize,
    cells: Vec<Vec<u32>>,
    range: Vec<Range>,
    /// Per point, its cell (column, row), clamped to the grid; `NO_CELL` where the point is not
    /// finite. Found once per point, so that a face's range is three lookups, not three
    /// conversions (a vertex is a corner of about six faces).
    point_cell: Vec<[u32; 2]>,
    /// Per point, whether its cell changed at the last update (or the grid was rebuilt).
    moved: Vec<bool>,
    /// The cell size asked for (the grid may use a larger one for huge extents).
    wanted_cell: f64,
    /// The points' extent at the last rebuild: a grid far larger than the points is rebuilt.
    built_extent: DVec2,
    /// Full rebuilds so far (the first update is one).
    pub rebuilds: usize,
}

impl FaceGrid {
    /// Brings the grid up to date with `points` (px) for `faces` (index triples into `points`),
    /// `cell` px a side. Rebuilds only when the points leave the covered area or the face set
    /// or cell size changed.
    pub fn update(&mut self, points: &[DVec2], faces: &[[u32; 3]], cell: f64) {
        let cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            8.0
        };
        let (lo, hi) = bounds(points);
        let fits = lo.x <= hi.x
            && lo.cmpge(self.origin).all()
            && hi
                .cmplt(self.origin + DVec2::new(self.cols as f64, self.rows as f64) * self.cell)
                .all();
        // A grid whose cells were enlarged for a huge extent is rebuilt once the points are
        // back together.
        let coarse = self.cell != cell && (hi - lo).cmplt(self.built_extent * 0.5).any();
        if self.range.len() != faces.len() || self.wanted_cell != cell || !fits || coarse {
            self.rebuild(points, faces, cell, lo, hi);
            return;
        }
        self.find_point_cells(points);
        for (f, t) in faces.iter().enumerate() {
            // Most points stay in their cells from one frame to the next: a face none of whose
            // corners changed cell keeps its range.
            let moved = |v: u32| self.moved.get(v as usize).copied().unwrap_or(false);
            if !(moved(t[0]) || moved(t[1]) || moved(t[2])) {
                continue;
            }
            let new = self.range_of(t);
            let old = self.range[f];
            if new == old {
                continue;
            }
            for_cells(old, self.cols, |c| {
                let items = &mut self.cells[c];
                if let Some(k) = items.iter().position(|&x| x == f as u32) {
                    items.swap_remove(k);
                }
            });
            for_cells(new, self.cols, |c| self.cells[c].push(f as u32));
            self.range[f] = new;
        }
    }

    fn rebuild(&mut self, points: &[DVec2], faces: &[[u32; 3]], cell: f64, lo: DVec2, hi: DVec2) {
        self.rebuilds += 1;
        self.wanted_cell = cell;
        self.cells.iter_mut().for_each(Vec::clear);
        self.range.clear();
        // A new origin and cell size: every point's cell is found afresh.
        self.point_cell.clear();
        if faces.is_empty() || lo.x > hi.x {
            self.cols = 0;
            self.rows = 0;
            self.built_extent = DVec2::ZERO;
            self.range.resize(faces.len(), EMPTY);
            return;
        }
        let extent = hi - lo;
        self.built_extent = extent;
        // Room to move: a quarter of the extent and four cells on every side.
        let pad = extent * 0.25 + DVec2::splat(4.0 * cell);
        let (lo, size) = (lo - pad, extent + 2.0 * pad);
        let mut cell = cell;
        while (size.x / cell + 1.0) * (size.y / cell + 1.0) > MAX_CELLS {
            cell *= 2.0;
        }
        self.origin = lo;
        self.cell = cell;
        self.inv_cell = 1.0 / cell;
        self.cols = (size.x / cell) as usize + 1;
        self.rows = (size.y / cell) as usize + 1;
        self.last_cell = DVec2::new((self.cols - 1) as f64, (self.rows - 1) as f64);
        self.cells.resize(self.cols * self.rows, Vec::new());
        self.cells.truncate(self.cols * self.rows);
        self.find_point_cells(points);
        for (f, t) in faces.iter().enumerate() {
            let r = self.range_of(t);
            for_cells(r, self.cols, |c| self.cells[c].push(f as u32));
            self.range.push(r);
        }
    }

    /// Every point's cell, the coordinates clamped as floats (monotonic, so the smallest and
    /// largest corner cells of a face are the cells of its box's corners).
    fn find_point_cells(&mut self, points: &[DVec2]) {
        let (origin, inv_cell, last) = (self.origin, self.inv_cell, self.last_cell);
        let cell_of = |p: DVec2| {
            if p.is_finite() {
                let q = ((p - origin) * inv_cell).clamp(DVec2::ZERO, last);
                [q.x as u32, q.y as u32]
            } else {
                NO_CELL
            }
        };
        if self.point_cell.len() != points.len() {
            self.point_cell.clear();
            self.point_cell.extend(points.iter().map(|&p| cell_of(p)));
            self.moved.clear();
            self.moved.resize(points.len(), true);
            return;
        }
        for ((c, m), &p) in self.point_cell.iter_mut().zip(&mut self.moved).zip(points) {
            let new = cell_of(p);
            *m = new != *c;
            *c = new;
        }
    }

    /// The face's cell range from its corners' cells (this runs for every face every depth
    /// frame).
    #[inline]
    fn range_of(&self, t: &[u32; 3]) -> Range {
        let cell = |v: u32| self.point_cell.get(v as usize).copied().unwrap_or(NO_CELL);
        let (a, b, c) = (cell(t[0]), cell(t[1]), cell(t[2]));
        if a == NO_CELL || b == NO_CELL || c == NO_CELL {
            return EMPTY;
        }
        [
            a[0].min(b[0]).min(c[0]),
            a[1].min(b[1]).min(c[1]),
            a[0].max(b[0]).max(c[0]),
            a[1].max(b[1]).max(c[1]),
        ]
    }

    /// The faces whose bounding boxes share `p`'s cell (candidates only; any order).
    pub fn candidates(&self, p: DVec2) -> &[u32] {
        if self.cols == 0 || !p.is_finite() {
            return &[];
        }
        let q = (p - self.origin) * self.inv_cell;
        if q.x < 0.0 || q.y < 0.0 || q.x >= self.cols as f64 || q.y >= self.rows as f64 {
            return &[];
        }
        let cell = q.y as usize * self.cols + q.x as usize;
        self.cells.get(cell).map_or(&[], Vec::as_slice)
    }
}

/// Bounding box of the finite points (all of them: one pass over the vertices is cheaper
/// than three reads per face, and a vertex outside every face only makes the grid larger).
fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for &p in points {
        if p.is_finite() {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    (lo, hi)
}

fn for_cells(r: Range, cols: usize, mut f: impl FnMut(usize)) {
    if r == EMPTY {
        return;
    }
    for row in r[1]..=r[3] {
        for col in r[0]..=r[2] {
            f(row as usize * cols + col as usize);
        }
    }
}
