//! Transform–transform–tridiagonal solver (the CaNS recipe).
//!
//! 1. per z-plane (parallel over planes): forward transform of every x-row, then of every
//!    y-column (gathered in blocks of [`BLOCK`] columns while the plane is in cache);
//! 2. per block of (x, y) modes (parallel over blocks): the z-line is solved — by a
//!    Thomas sweep of `σ + c(λ_x + λ_y + D_zz)` when z is bounded, or by a third
//!    transform and a division when z is periodic;
//! 3. per z-plane: backward transforms in y then x.
//!
//! Plans and per-thread scratch are created at construction; a solve allocates nothing
//! but rayon's per-task scratch handles.

use super::transform::{LineScratch, LineTransform};
use super::{check_definite, Operator, PoissonError, PoissonSolver, Problem, SolveInfo};
use rayon::prelude::*;
use std::marker::PhantomData;

/// Columns gathered together in the y and z stages.
const BLOCK: usize = 16;

enum ZSolve {
    Transform(LineTransform),
    /// Diagonal entries (times h²) at the two ends of the z-line.
    Tridiagonal { diag_lo: f64, diag_hi: f64 },
}

/// Fast solver of `σ x + c ∇²_h x = f`; see the module documentation.
pub struct SpectralSolver {
    problem: Problem,
    op: Operator,
    x: LineTransform,
    y: LineTransform,
    z: ZSolve,
    /// λ_x[i] + λ_y[j] (1/m²), x fastest.
    eig_xy: Vec<f64>,
    /// Product of the x and y round-trip factors.
    xy_round_trip: f64,
}

impl SpectralSolver {
    pub fn new(problem: Problem, op: Operator) -> Result<Self, PoissonError> {
        check_definite(op)?;
        let [nx, ny, nz] = problem.shape;
        let h = problem.h;
        let x = LineTransform::new(problem.lines[0], nx, h)?;
        let y = LineTransform::new(problem.lines[1], ny, h)?;
        let zl = problem.lines[2];
        let z = if zl.is_periodic() {
            ZSolve::Transform(LineTransform::new(zl, nz, h)?)
        } else {
            ZSolve::Tridiagonal {
                diag_lo: zl.end_diagonal(zl.lo)?,
                diag_hi: zl.end_diagonal(zl.hi)?,
            }
        };
        let mut eig_xy = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                eig_xy.push(x.eigenvalues[i] + y.eigenvalues[j]);
            }
        }
        let xy_round_trip = x.round_trip * y.round_trip;
        Ok(SpectralSolver {
            problem,
            op,
            x,
            y,
            z,
            eig_xy,
            xy_round_trip,
        })
    }

    /// Change σ and c (e.g. the Helmholtz coefficient when Δt changes); no re-planning.
    pub fn set_operator(&mut self, op: Operator) -> Result<(), PoissonError> {
        check_definite(op)?;
        self.op = op;
        Ok(())
    }

    fn plane_stage(&self, data: &mut [f64], forward: bool) {
        let [nx, ny, _] = self.problem.shape;
        data.par_chunks_mut(nx * ny).for_each_init(
            || (self.x.scratch(), self.y.scratch(), vec![0.0; BLOCK * ny]),
            |(sx, sy, buf), plane| {
                if forward {
                    for row in plane.chunks_mut(nx) {
                        self.x.forward(row, sx);
                    }
                    self.columns_y(plane, sy, buf, true);
                } else {
                    self.columns_y(plane, sy, buf, false);
                    for row in plane.chunks_mut(nx) {
                        self.x.backward(row, sx);
                    }
                }
            },
        );
    }

    fn columns_y(&self, plane: &mut [f64], s: &mut LineScratch, buf: &mut [f64], forward: bool) {
        let [nx, ny, _] = self.problem.shape;
        if ny == 1 {
            return;
        }
        for i0 in (0..nx).step_by(BLOCK) {
            let b = BLOCK.min(nx - i0);
            for j in 0..ny {
                for c in 0..b {
                    buf[c * ny + j] = plane[j * nx + i0 + c];
                }
            }
            for line in buf[..b * ny].chunks_mut(ny) {
                if forward {
                    self.y.forward(line, s)
                } else {
                    self.y.backward(line, s)
                }
            }
            for j in 0..ny {
                for c in 0..b {
                    plane[j * nx + i0 + c] = buf[c * ny + j];
                }
            }
        }
    }

    /// Solve every z-line of the (x, y)-transformed data; returns the removed RHS mean
    /// if the problem is singular.
    fn column_stage(&self, data: &mut [f64]) -> Option<f64> {
        let [nx, ny, nz] = self.problem.shape;
        let plane = nx * ny;
        let h2 = self.problem.h * self.problem.h;
        let Operator { shift, scale } = self.op;
        let singular = self.problem.is_singular(self.op);
        let total = self.problem.len() as f64;
        let shared = SharedSlice::new(data);
        let blocks = plane.div_ceil(BLOCK);
        let z_scratch = || match &self.z {
            ZSolve::Transform(t) => Some(t.scratch()),
            _ => None,
        };
        (0..blocks)
            .into_par_iter()
            .map_init(
                || (vec![0.0; BLOCK * nz], vec![0.0; nz], z_scratch()),
                |(buf, sweep, zs), block| {
                    let ij0 = block * BLOCK;
                    let b = BLOCK.min(plane - ij0);
                    for k in 0..nz {
                        for c in 0..b {
                            // SAFETY: every block owns the columns ij0..ij0+b exclusively.
                            buf[c * nz + k] = unsafe { shared.read(k * plane + ij0 + c) };
                        }
                    }
                    let mut removed_mean = None;
                    for c in 0..b {
                        let ij = ij0 + c;
                        let line = &mut buf[c * nz..(c + 1) * nz];
                        let xy = self.eig_xy[ij];
                        let zero_mode = singular && ij == 0;
                        match &self.z {
                            ZSolve::Transform(t) => {
                                let zs = zs.as_mut().expect("scratch for the z transform");
                                t.forward(line, zs);
                                let norm = self.xy_round_trip * t.round_trip;
                                let first = if zero_mode {
                                    // Coefficient (0,0,0) is Σ f: remove it (zero-mean gauge).
                                    removed_mean = Some(line[0] / total);
                                    line[0] = 0.0;
                                    1
                                } else {
                                    0
                                };
                                for (k, v) in line.iter_mut().enumerate().skip(first) {
                                    *v /= norm * (shift + scale * (xy + t.eigenvalues[k]));
                                }
                                t.backward(line, zs);
                            }
                            ZSolve::Tridiagonal { diag_lo, diag_hi } => {
                                let off = scale / h2;
                                let diag = |k: usize| {
                                    let d = if nz == 1 {
                                        // A single cell: both ends act on it.
                                        diag_lo + diag_hi + 2.0
                                    } else if k == 0 {
                                        *diag_lo
                                    } else if k == nz - 1 {
                                        *diag_hi
                                    } else {
                                        -2.0
                                    };
                                    shift + scale * (xy + d / h2)
                                };
                                if zero_mode {
                                    let mean = line.iter().sum::<f64>() / nz as f64;
                                    removed_mean = Some(mean * nz as f64 / total);
                                    line.iter_mut().for_each(|v| *v -= mean);
                                    // Pin the first value, solve the rest, shift to zero mean.
                                    line[0] = 0.0;
                                    thomas(&mut line[1..], &mut sweep[1..], |k| diag(k + 1), off);
                                    let m = line.iter().sum::<f64>() / nz as f64;
                                    line.iter_mut().for_each(|v| *v -= m);
                                } else {
                                    thomas(line, sweep, diag, off);
                                }
                                line.iter_mut().for_each(|v| *v /= self.xy_round_trip);
                            }
                        }
                    }
                    for k in 0..nz {
                        for c in 0..b {
                            // SAFETY: as above, disjoint columns per block.
                            unsafe { shared.write(k * plane + ij0 + c, buf[c * nz + k]) };
                        }
                    }
                    removed_mean
                },
            )
            .reduce(|| None, |a, b| a.or(b))
    }
}

/// Thomas algorithm for a tridiagonal system with constant off-diagonal `off` and
/// diagonal `diag(k)`; `rhs` is overwritten with the solution, `sweep` is scratch.
fn thomas(rhs: &mut [f64], sweep: &mut [f64], diag: impl Fn(usize) -> f64, off: f64) {
    let n = rhs.len();
    if n == 0 {
        return;
    }
    let mut d = diag(0);
    sweep[0] = off / d;
    rhs[0] /= d;
    for k in 1..n {
        d = diag(k) - off * sweep[k - 1];
        sweep[k] = off / d;
        rhs[k] = (rhs[k] - off * rhs[k - 1]) / d;
    }
    for k in (0..n - 1).rev() {
        rhs[k] -= sweep[k] * rhs[k + 1];
    }
}

impl PoissonSolver for SpectralSolver {
    fn problem(&self) -> &Problem {
        &self.problem
    }
    fn operator(&self) -> Operator {
        self.op
    }
    fn solve(&mut self, rhs: &mut [f64]) -> Result<SolveInfo, PoissonError> {
        let expected = self.problem.len();
        if rhs.len() != expected {
            return Err(PoissonError::Length { expected, got: rhs.len() });
        }
        self.plane_stage(rhs, true);
        let removed = self.column_stage(rhs);
        self.plane_stage(rhs, false);
        Ok(SolveInfo {
            zero_mean_gauge: removed.is_some(),
            rhs_mean: removed.unwrap_or(0.0),
        })
    }
}

/// A mutable slice shared between rayon tasks that touch disjoint index sets.
struct SharedSlice<'a> {
    ptr: *mut f64,
    len: usize,
    _borrow: PhantomData<&'a mut [f64]>,
}

// SAFETY: access goes through the unsafe `read`/`write`, whose callers guarantee that
// no index is written by one task while another task reads or writes it.
unsafe impl Send for SharedSlice<'_> {}
unsafe impl Sync for SharedSlice<'_> {}

impl<'a> SharedSlice<'a> {
    fn new(data: &'a mut [f64]) -> Self {
        SharedSlice {
            ptr: data.as_mut_ptr(),
            len: data.len(),
            _borrow: PhantomData,
        }
    }
    /// # Safety
    /// No other task may write index `i` concurrently.
    unsafe fn read(&self, i: usize) -> f64 {
        assert!(i < self.len);
        unsafe { *self.ptr.add(i) }
    }
    /// # Safety
    /// No other task may read or write index `i` concurrently.
    unsafe fn write(&self, i: usize, v: f64) {
        assert!(i < self.len);
        unsafe { *self.ptr.add(i) = v }
    }
}
