//! Uniform staggered (MAC) grid.
//!
//! Cell `(i, j, k)`, 0-based, covers `[i h, (i+1) h] × …` relative to the origin; the
//! pressure sits at its centre. The x-velocity with index `i` sits on the *east* face
//! of cell `i`, i.e. at `x = (i + 1) h` (the CaNS convention), so index `-1` is the
//! west boundary face `x = 0` and index `nx - 1` the east boundary face `x = L_x`.
//! The same holds for v in y and w in z. Every field has `ghost` layers on each side.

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

/// A uniform grid of `n[0] × n[1] × n[2]` cubic cells of side `h` (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    pub n: [usize; 3],
    /// Cell size (m), the same in every direction.
    pub h: f64,
    /// Position of the low corner (m).
    pub origin: [f64; 3],
    /// Ghost layers on every side of every field.
    pub ghost: usize,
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
        })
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
        self.n.map(|n| n as f64 * self.h)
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
        let mut offset = [0.5; 3];
        if let Location::Face(a) = location {
            offset[a.index()] = 1.0;
        }
        let idx = [i, j, k];
        [0, 1, 2].map(|a| self.origin[a] + (idx[a] as f64 + offset[a]) * self.h)
    }
}
