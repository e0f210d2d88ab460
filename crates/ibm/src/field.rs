//! Scalar fields on the grid, stored as one `Vec<f64>` with ghost layers, x fastest.

use crate::grid::{Grid, Location};
use rayon::prelude::*;

/// A scalar field of `(n0 + 2g) × (n1 + 2g) × (n2 + 2g)` values, `g` ghost layers.
/// Indices are signed: `-g ..= n + g - 1`, interior `0 .. n`.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    data: Vec<f64>,
    n: [usize; 3],
    ghost: usize,
    /// Stride of j and of k in `data`.
    stride: [usize; 3],
}

/// Offset of (i, j, k) in the storage of a field with these strides and ghost layers.
#[inline(always)]
fn flat_offset(stride: [usize; 3], ghost: usize, [i, j, k]: [isize; 3]) -> usize {
    let g = ghost as isize;
    ((i + g) + (j + g) * stride[1] as isize + (k + g) * stride[2] as isize) as usize
}

/// Storage offset of (i, j, k) in any field on `grid` (without allocating one).
pub fn offset_on(grid: &Grid, index: [isize; 3]) -> usize {
    let ext = grid.n.map(|n| n + 2 * grid.ghost);
    flat_offset([1, ext[0], ext[0] * ext[1]], grid.ghost, index)
}

impl Field {
    pub fn zeros(grid: &Grid) -> Self {
        let g = grid.ghost;
        let ext = grid.n.map(|n| n + 2 * g);
        Field {
            data: vec![0.0; ext[0] * ext[1] * ext[2]],
            n: grid.n,
            ghost: g,
            stride: [1, ext[0], ext[0] * ext[1]],
        }
    }

    /// Interior size.
    pub fn n(&self) -> [usize; 3] {
        self.n
    }
    pub fn ghost(&self) -> usize {
        self.ghost
    }
    /// Strides of (i, j, k) in [`Field::data`].
    pub fn stride(&self) -> [usize; 3] {
        self.stride
    }

    /// Offset of `(i, j, k)` in [`Field::data`].
    #[inline(always)]
    pub fn idx(&self, i: isize, j: isize, k: isize) -> usize {
        let g = self.ghost as isize;
        debug_assert!(
            i >= -g && i < self.n[0] as isize + g,
            "i = {i} out of range"
        );
        debug_assert!(
            j >= -g && j < self.n[1] as isize + g,
            "j = {j} out of range"
        );
        debug_assert!(
            k >= -g && k < self.n[2] as isize + g,
            "k = {k} out of range"
        );
        flat_offset(self.stride, self.ghost, [i, j, k])
    }

    #[inline(always)]
    pub fn at(&self, i: isize, j: isize, k: isize) -> f64 {
        self.data[self.idx(i, j, k)]
    }

    /// The field (at `location` on `grid`, ghosts filled) at the point `x` (m), by
    /// trilinear interpolation between its stored points (uniform or stretched; points
    /// beyond the outermost ghosts take the nearest value). For moving a flow between
    /// grids (grid sequencing), not for the IBM, whose kernels interpolate.
    pub fn sample(&self, grid: &Grid, location: Location, x: [f64; 3]) -> f64 {
        let brackets = [0, 1, 2].map(|a| {
            let n = grid.n[a] as isize;
            if n == 1 {
                return (0, 0.0);
            }
            let point = |i: isize| match location {
                Location::Face(f) if f.index() == a => grid.face(a, i),
                _ => grid.centre(a, i),
            };
            // The last index whose point is at or below x, within the first ghosts.
            let (mut lo, mut hi) = (-1isize, n);
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if point(mid) <= x[a] {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = (x[a] - point(lo)) / (point(lo + 1) - point(lo));
            (lo, t.clamp(0.0, 1.0))
        });
        let mut value = 0.0;
        for corner in 0..8 {
            let mut weight = 1.0;
            let mut idx = [0isize; 3];
            for a in 0..3 {
                let (i0, t) = brackets[a];
                let upper = corner >> a & 1 == 1;
                weight *= if upper { t } else { 1.0 - t };
                idx[a] = i0 + isize::from(upper && t > 0.0);
            }
            if weight != 0.0 {
                value += weight * self.at(idx[0], idx[1], idx[2]);
            }
        }
        value
    }

    #[inline(always)]
    pub fn set(&mut self, i: isize, j: isize, k: isize, value: f64) {
        let o = self.idx(i, j, k);
        self.data[o] = value;
    }

    pub fn data(&self) -> &[f64] {
        &self.data
    }
    pub fn data_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// Parallel iterator over the interior k-planes: `(k, plane)`, where `plane` is the
    /// whole (ghosted) x-y slab of that k, indexed by `(i + g) + (j + g) * stride[1]`.
    pub fn interior_planes_mut(
        &mut self,
    ) -> impl IndexedParallelIterator<Item = (usize, &mut [f64])> + '_ {
        let sz = self.stride[2];
        let g = self.ghost;
        let nz = self.n[2];
        self.data[g * sz..(g + nz) * sz]
            .par_chunks_mut(sz)
            .enumerate()
    }

    /// Offset inside a plane of `(i, j)`.
    #[inline(always)]
    pub fn plane_idx(&self, i: isize, j: isize) -> usize {
        let g = self.ghost as isize;
        ((i + g) + (j + g) * self.stride[1] as isize) as usize
    }

    /// Copy a dense array of the whole interior (x fastest) into the field; ghosts untouched.
    pub fn copy_interior_from(&mut self, dense: &[f64]) {
        let [nx, ny, _] = self.n;
        assert_eq!(dense.len(), nx * ny * self.n[2]);
        let (g, sy) = (self.ghost, self.stride[1]);
        self.interior_planes_mut().for_each(|(k, plane)| {
            for j in 0..ny {
                let po = g + (j + g) * sy;
                let src = nx * (j + ny * k);
                plane[po..po + nx].copy_from_slice(&dense[src..src + nx]);
            }
        });
    }

    /// Fill every value (ghosts included) with `value`.
    pub fn fill(&mut self, value: f64) {
        self.data.fill(value);
    }

    /// Set interior values from a function of the index.
    pub fn set_interior(&mut self, f: impl Fn(isize, isize, isize) -> f64 + Sync) {
        let n = self.n;
        let (sy, g) = (self.stride[1], self.ghost);
        self.interior_planes_mut().for_each(|(k, plane)| {
            for j in 0..n[1] {
                for i in 0..n[0] {
                    plane[(i + g) + (j + g) * sy] = f(i as isize, j as isize, k as isize);
                }
            }
        });
    }

    /// Apply `f(value, (i, j, k))` over the interior and reduce with `reduce`. Each plane
    /// is reduced in order and the planes are combined by [`ordered_reduce`], whose tree
    /// depends only on the plane count, so the result does not depend on the number of
    /// threads (a sum is bit-identical on 1 or 2 threads).
    pub fn reduce_interior<T: Send + Sync + Copy>(
        &self,
        identity: T,
        map: impl Fn(f64, [usize; 3]) -> T + Sync,
        reduce: impl Fn(T, T) -> T + Sync + Send,
    ) -> T {
        let n = self.n;
        let plane = |k: usize| {
            let mut acc = identity;
            for j in 0..n[1] {
                let row = self.idx(0, j as isize, k as isize);
                for (i, &v) in self.data[row..row + n[0]].iter().enumerate() {
                    acc = reduce(acc, map(v, [i, j, k]));
                }
            }
            acc
        };
        ordered_reduce(0..n[2], 1, identity, &plane, &reduce)
    }

    /// Largest |value| over the interior.
    pub fn max_abs(&self) -> f64 {
        self.reduce_interior(0.0, |v, _| v.abs(), f64::max)
    }

    /// Sum over the interior.
    pub fn sum(&self) -> f64 {
        self.reduce_interior(0.0, |v, _| v, |a, b| a + b)
    }

    /// The first non-finite interior value, if any: `(index, value)`.
    pub fn first_non_finite(&self) -> Option<([usize; 3], f64)> {
        self.reduce_interior(
            None,
            |v, idx| (!v.is_finite()).then_some((idx, v)),
            |a: Option<([usize; 3], f64)>, b| match (a, b) {
                (Some(x), Some(y)) => {
                    Some(if (x.0[2], x.0[1], x.0[0]) <= (y.0[2], y.0[1], y.0[0]) {
                        x
                    } else {
                        y
                    })
                }
                (x, None) => x,
                (None, y) => y,
            },
        )
    }
}

/// Reduce `item(i)` over `range` in parallel with a fixed combination tree: halves split
/// at the midpoint down to `leaf` items, each leaf folded in order. The tree depends only
/// on the range, not on the thread count or on work stealing, so a floating-point sum is
/// reproducible bit for bit; nothing is allocated.
pub(crate) fn ordered_reduce<T: Send + Sync + Copy>(
    range: std::ops::Range<usize>,
    leaf: usize,
    identity: T,
    item: &(impl Fn(usize) -> T + Sync),
    reduce: &(impl Fn(T, T) -> T + Sync),
) -> T {
    if range.len() <= leaf.max(1) {
        return range.fold(identity, |acc, i| reduce(acc, item(i)));
    }
    let mid = range.start + range.len() / 2;
    let (a, b) = rayon::join(
        || ordered_reduce(range.start..mid, leaf, identity, item, reduce),
        || ordered_reduce(mid..range.end, leaf, identity, item, reduce),
    );
    reduce(a, b)
}
