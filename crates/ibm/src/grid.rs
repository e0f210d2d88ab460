//! Staggered (MAC) grid, uniform or stretched per axis.
//!
//! Cell `(i, j, k)`, 0-based, has its pressure at the centre. The x-velocity with index
//! `i` sits on the *east* face of cell `i` (the CaNS convention), so index `-1` is the
//! west boundary face and index `nx - 1` the east boundary face. The same holds for v in
//! y and w in z. Every field has `ghost` layers on each side.
//!
//! Along each axis the cells are either all of the size `h`, or an [`AxisSpacing`]: a
//! uniform core of cells of size `h` (where immersed bodies live: the IBM kernels need a
//! uniform spacing) with geometrically growing cells outside it. Ghost cells mirror the
//! widths of the cells they reflect, so a ghost value set by reflection (a wall, a
//! symmetry plane) sits exactly where the mirror image of its interior partner does.

use crate::error::{invalid, Error, Result};

/// A coordinate direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    X = 0,
    Y = 1,
    Z = 2,
}

impl Axis {
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];
    pub fn index(self) -> usize {
        self as usize
    }
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self as usize]
    }
}

/// The low (`x = 0`) or high (`x = L`) end of an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    Low = 0,
    High = 1,
}

impl Side {
    pub const BOTH: [Side; 2] = [Side::Low, Side::High];
}

/// Where a field's values live inside a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// Cell centre (pressure, temperature).
    Centre,
    /// Centre of the face normal to the axis (velocity component along that axis).
    Face(Axis),
}

/// Ghost layers needed by the widest immersed-boundary kernel in use: 2 for the
/// Roma et al. 3-point kernel, 3 for Peskin's 4-point kernel. The fluid stencils need 1.
pub const DEFAULT_GHOST_LAYERS: usize = 2;

/// Cell widths along one axis: a uniform core of cells of size `h`, and cells growing
/// by a constant ratio away from it on either side.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisSpacing {
    /// Width (m) of every cell along the axis, low to high.
    widths: Vec<f64>,
    /// The cells of width `h` (indices).
    core: std::ops::Range<usize>,
    /// Face positions (m) from the low boundary: `faces[i]` is the low face of cell `i`.
    faces: Vec<f64>,
}

impl AxisSpacing {
    /// `n` cells of size `h`.
    pub fn uniform(n: usize, h: f64) -> Self {
        AxisSpacing::new(vec![h; n], 0..n)
    }

    fn new(widths: Vec<f64>, core: std::ops::Range<usize>) -> Self {
        let faces = std::iter::once(0.0)
            .chain(widths.iter().scan(0.0, |x, w| {
                *x += w;
                Some(*x)
            }))
            .collect();
        AxisSpacing {
            widths,
            core,
            faces,
        }
    }

    /// `core_cells` cells of size `h` (m), then geometric stretching covering at least
    /// `low` metres below the core and `high` metres above it, with a growth ratio between
    /// neighbouring cells of at most `max_growth` (1 < ratio ≤ 1.5; 1.1 keeps the
    /// first-order error of the plain interpolations below a tenth of the second-order one,
    /// as CaNS and Costa 2018 recommend). The ratio on each side is lowered so that the
    /// stretched cells end exactly at `low`/`high` where that is possible.
    pub fn stretched(
        h: f64,
        core_cells: usize,
        low: f64,
        high: f64,
        max_growth: f64,
    ) -> Result<Self> {
        if !(h.is_finite() && h > 0.0) {
            return Err(invalid("h", h, "a finite cell size > 0 m"));
        }
        if core_cells == 0 {
            return Err(invalid("core_cells", core_cells, "at least 1 cell"));
        }
        if !(max_growth > 1.0 && max_growth <= 1.5) {
            return Err(invalid(
                "growth",
                max_growth,
                "a cell-to-cell ratio in (1, 1.5]",
            ));
        }
        for (name, extent) in [("low_extent", low), ("high_extent", high)] {
            if !(extent.is_finite() && extent >= 0.0) {
                return Err(invalid(name, extent, "a finite length ≥ 0 m"));
            }
        }
        let cells = |extent: f64| geometric_cells(h, extent, max_growth);
        Ok(AxisSpacing::with_stretched_cells(
            h,
            core_cells,
            [cells(low), cells(high)],
            [low, high],
        ))
    }

    /// `core_cells` cells of size `h` (m) and exactly `cells[0]` and `cells[1]` geometric
    /// cells covering `extents[0]` below and `extents[1]` above the core (m), each side's
    /// ratio found by bisection (cells of size h where that already overshoots). Doubling
    /// every count and halving `h` refines one smooth mapping (the ratio tends to its
    /// square root): the family a convergence study needs.
    pub fn with_stretched_cells(
        h: f64,
        core_cells: usize,
        cells: [usize; 2],
        extents: [f64; 2],
    ) -> Self {
        let [below, above] = [0, 1].map(|s| geometric_widths(h, extents[s], cells[s]));
        let mut widths: Vec<f64> = below.iter().rev().copied().collect();
        let first = widths.len();
        widths.extend(std::iter::repeat_n(h, core_cells));
        widths.extend(above);
        AxisSpacing::new(widths, first..first + core_cells)
    }

    pub fn cells(&self) -> usize {
        self.widths.len()
    }
    pub fn widths(&self) -> &[f64] {
        &self.widths
    }
    /// The range of cells of width `h`.
    pub fn core(&self) -> std::ops::Range<usize> {
        self.core.clone()
    }
    /// True when every cell is a core cell.
    pub fn is_uniform(&self) -> bool {
        self.core.len() == self.widths.len()
    }
    /// Largest ratio of neighbouring widths.
    pub fn max_growth(&self) -> f64 {
        self.widths
            .windows(2)
            .map(|w| (w[1] / w[0]).max(w[0] / w[1]))
            .fold(1.0, f64::max)
    }
}

fn geometric_sum(h: f64, r: f64, m: usize) -> f64 {
    (1..=m).map(|k| h * r.powi(k as i32)).sum()
}

/// The fewest cells `h r, h r², …` at ratio `max_growth` that reach `extent` (m).
fn geometric_cells(h: f64, extent: f64, max_growth: f64) -> usize {
    if extent <= 0.0 {
        return 0;
    }
    let mut m = 1;
    while geometric_sum(h, max_growth, m) < extent {
        m += 1;
    }
    m
}

/// Widths `h r, h r², …, h r^m` whose sum is exactly `extent` (m), by bisection on `r`,
/// unless `m` cells of size `h` already overshoot it (then `r` = 1).
fn geometric_widths(h: f64, extent: f64, m: usize) -> Vec<f64> {
    if m == 0 || !(extent > 0.0 && extent.is_finite()) {
        return Vec::new();
    }
    let sum = |r: f64| geometric_sum(h, r, m);
    let ratio = if m as f64 * h >= extent {
        1.0
    } else {
        let mut hi = 2.0;
        while sum(hi) < extent {
            hi *= 2.0;
        }
        let mut lo = 1.0;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if sum(mid) < extent {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    };
    (1..=m).map(|k| h * ratio.powi(k as i32)).collect()
}

/// Inverse distances (1/m) along one axis, including ghosts (entry `i + ghost` for index
/// `i`): of the cell widths and of the gaps between neighbouring centres (the gap across
/// face `i`, between centres `i` and `i + 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct AxisMetric {
    inv_width: Vec<f64>,
    inv_gap: Vec<f64>,
    ghost: usize,
    /// 1/h when every width is h.
    uniform_inverse: Option<f64>,
}

impl AxisMetric {
    /// 1/h (1/m) when the axis is uniform.
    pub fn uniform_inverse(&self) -> Option<f64> {
        self.uniform_inverse
    }

    /// The inverse spacings that the second-order operators need at the points `0..n` of
    /// a field centred along the axis (`normal = false`) or on the faces normal to it:
    /// `[own, forward, backward]`, the inverses of the control-volume length around the
    /// point and of the distances to the next and the previous point. A centred point's
    /// control volume is its cell and its neighbours are a centre gap away; a face's
    /// control volume spans the two half cells beside it and its neighbours are a cell
    /// width away.
    pub fn row(&self, normal: bool, n: usize) -> [&[f64]; 3] {
        let g = self.ghost;
        if normal {
            [
                &self.inv_gap[g..g + n],
                &self.inv_width[g + 1..g + 1 + n],
                &self.inv_width[g..g + n],
            ]
        } else {
            [
                &self.inv_width[g..g + n],
                &self.inv_gap[g..g + n],
                &self.inv_gap[g - 1..g - 1 + n],
            ]
        }
    }
    /// [`AxisMetric::row`] at the single point `i`.
    pub fn at(&self, normal: bool, i: usize) -> [f64; 3] {
        self.row(normal, i + 1).map(|r| r[i])
    }
}

/// A grid of `n[0] × n[1] × n[2]` cells; the core cells are cubes of side `h` (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub n: [usize; 3],
    /// Size (m) of the uniform cells, the same in every direction (the only size unless an
    /// axis is stretched).
    pub h: f64,
    /// Position of the low corner (m).
    pub origin: [f64; 3],
    /// Ghost layers on every side of every field.
    pub ghost: usize,
    /// Per axis: the cell widths when stretched, `None` when uniform.
    stretching: [Option<AxisSpacing>; 3],
}

impl Grid {
    /// A grid of `n` cells of size `h` (m) with its low corner at the origin.
    pub fn new(n: [usize; 3], h: f64) -> Result<Self> {
        for (a, &na) in n.iter().enumerate() {
            if na == 0 {
                return Err(invalid(["nx", "ny", "nz"][a], na, "at least 1 cell"));
            }
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(invalid("h", h, "a finite cell size > 0 m"));
        }
        Ok(Grid {
            n,
            h,
            origin: [0.0; 3],
            ghost: DEFAULT_GHOST_LAYERS,
            stretching: [None, None, None],
        })
    }

    /// A grid whose core cells have size `h` (m) and whose axes follow `spacing`
    /// (each either [`AxisSpacing::uniform`] of size `h` or [`AxisSpacing::stretched`]
    /// with the same `h`).
    pub fn stretched(h: f64, spacing: [AxisSpacing; 3]) -> Result<Self> {
        let mut grid = Grid::new(spacing.each_ref().map(|s| s.cells()), h)?;
        for (a, s) in spacing.into_iter().enumerate() {
            let core_ok = s.widths[s.core.clone()]
                .iter()
                .all(|&w| (w - h).abs() <= 1e-12 * h);
            if !core_ok {
                return Err(invalid(
                    ["spacing_x", "spacing_y", "spacing_z"][a],
                    s.widths[s.core.start],
                    &format!("core cells of the grid's size h = {h} m"),
                ));
            }
            if !s.is_uniform() {
                grid.stretching[a] = Some(s);
            }
        }
        Ok(grid)
    }

    /// True when no axis is stretched.
    pub fn is_uniform(&self) -> bool {
        self.stretching.iter().all(Option::is_none)
    }

    /// True when axis `a` has cells of a single size `h`.
    pub fn is_uniform_along(&self, a: usize) -> bool {
        self.stretching[a].is_none()
    }

    /// The cell widths along axis `a` (m).
    pub fn widths(&self, a: usize) -> Vec<f64> {
        match &self.stretching[a] {
            Some(s) => s.widths.clone(),
            None => vec![self.h; self.n[a]],
        }
    }

    /// Width (m) of cell `i` along axis `a`; a ghost cell mirrors the cell it reflects.
    pub fn cell_width(&self, a: usize, i: isize) -> f64 {
        match &self.stretching[a] {
            None => self.h,
            Some(s) => {
                let n = self.n[a] as isize;
                let m = if i < 0 {
                    -1 - i
                } else if i >= n {
                    2 * n - 1 - i
                } else {
                    i
                };
                s.widths[m.clamp(0, n - 1) as usize]
            }
        }
    }

    /// Distance (m) between the centres of cells `i` and `i + 1` along axis `a`.
    pub fn centre_gap(&self, a: usize, i: isize) -> f64 {
        0.5 * (self.cell_width(a, i) + self.cell_width(a, i + 1))
    }

    /// Coordinate (m) of face `i` along axis `a` (the high face of cell `i`; `-1` is the
    /// low boundary).
    pub fn face(&self, a: usize, i: isize) -> f64 {
        match &self.stretching[a] {
            None => self.origin[a] + (i + 1) as f64 * self.h,
            Some(s) => {
                let n = self.n[a] as isize;
                let inside = s.faces[(i + 1).clamp(0, n) as usize];
                let below: f64 = (i + 1..0).map(|m| self.cell_width(a, m)).sum();
                let above: f64 = (n..=i).map(|m| self.cell_width(a, m)).sum();
                self.origin[a] + inside - below + above
            }
        }
    }

    /// Coordinate (m) of the centre of cell `i` along axis `a`.
    pub fn centre(&self, a: usize, i: isize) -> f64 {
        self.face(a, i) - 0.5 * self.cell_width(a, i)
    }

    /// The cells of size `h` along axis `a`.
    pub fn uniform_core(&self, a: usize) -> std::ops::Range<usize> {
        match &self.stretching[a] {
            Some(s) => s.core(),
            None => 0..self.n[a],
        }
    }

    /// The extent `[low, high]` (m) of the uniform core along axis `a`.
    pub fn uniform_extent(&self, a: usize) -> [f64; 2] {
        let core = self.uniform_core(a);
        [
            self.face(a, core.start as isize - 1),
            self.face(a, core.end as isize - 1),
        ]
    }

    /// The coordinate `x` (m) along axis `a` in cell units, `(x − x_0)/h` for a uniform
    /// axis: cell `i` spans `[i, i + 1]`. Exact inside the uniform core (and its extension
    /// at spacing `h`), where the IBM kernels use it.
    pub fn cell_coordinate(&self, a: usize, x: f64) -> f64 {
        let core = self.uniform_core(a);
        core.start as f64 + (x - self.uniform_extent(a)[0]) / self.h
    }

    /// Volume (m³) of the control volume around the point `idx` of a field at
    /// `location`: the cell for a centred value, the two half cells beside the face for a
    /// face value.
    pub fn control_volume(&self, location: Location, idx: [isize; 3]) -> f64 {
        (0..3)
            .map(|a| match location {
                Location::Face(f) if f.index() == a => self.centre_gap(a, idx[a]),
                _ => self.cell_width(a, idx[a]),
            })
            .product()
    }

    /// Area (m²) of a face normal to axis `a` at index `idx` (the widths of the other two
    /// axes' cells).
    pub fn face_area(&self, a: usize, idx: [isize; 3]) -> f64 {
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        self.cell_width(b, idx[b]) * self.cell_width(c, idx[c])
    }

    /// The inverse spacings of axis `a` the staggered operators use.
    pub fn metric(&self, a: usize) -> AxisMetric {
        let g = self.ghost as isize;
        let range = -g..self.n[a] as isize + g;
        AxisMetric {
            inv_width: range.clone().map(|i| 1.0 / self.cell_width(a, i)).collect(),
            inv_gap: range.map(|i| 1.0 / self.centre_gap(a, i)).collect(),
            ghost: self.ghost,
            uniform_inverse: self.is_uniform_along(a).then_some(1.0 / self.h),
        }
    }

    /// A grid covering the box `lengths` (m) with `n` cells; the spacings `L_i / n_i` must
    /// agree to 1e-10 relative, otherwise [`Error::UnequalSpacing`].
    pub fn from_lengths(lengths: [f64; 3], n: [usize; 3]) -> Result<Self> {
        for (a, &l) in lengths.iter().enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(invalid(["lx", "ly", "lz"][a], l, "a finite length > 0 m"));
            }
        }
        let mut grid = Grid::new(n, 1.0)?;
        let h = [0, 1, 2].map(|a| lengths[a] / n[a] as f64);
        let spread = (h[0] - h[1])
            .abs()
            .max((h[1] - h[2]).abs())
            .max((h[0] - h[2]).abs());
        if spread > 1e-10 * h[0] {
            return Err(Error::UnequalSpacing {
                hx: h[0],
                hy: h[1],
                hz: h[2],
            });
        }
        grid.h = h[0];
        Ok(grid)
    }

    /// The same grid with `ghost` ghost layers (1 to 4).
    pub fn with_ghost_layers(mut self, ghost: usize) -> Result<Self> {
        if !(1..=4).contains(&ghost) {
            return Err(invalid("ghost_layers", ghost, "1 to 4"));
        }
        self.ghost = ghost;
        Ok(self)
    }

    pub fn with_origin(mut self, origin: [f64; 3]) -> Self {
        self.origin = origin;
        self
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }

    /// Domain lengths (m).
    pub fn lengths(&self) -> [f64; 3] {
        [0, 1, 2].map(|a| self.face(a, self.n[a] as isize - 1) - self.origin[a])
    }

    /// Number of directions with more than one cell (2 for a 2-D scene with nz = 1).
    pub fn active_dimensions(&self) -> usize {
        self.n.iter().filter(|&&n| n > 1).count().max(1)
    }

    /// True for a 2-D scene (one cell in z).
    pub fn is_two_dimensional(&self) -> bool {
        self.n[2] == 1
    }

    /// Position (m) of the point with index `(i, j, k)` of a field at `location`.
    pub fn position(&self, location: Location, i: isize, j: isize, k: isize) -> [f64; 3] {
        let idx = [i, j, k];
        [0, 1, 2].map(|a| match location {
            Location::Face(f) if f.index() == a => self.face(a, idx[a]),
            _ => self.centre(a, idx[a]),
        })
    }
}
