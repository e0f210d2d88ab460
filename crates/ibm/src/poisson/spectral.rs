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
    Tridiagonal {
        diag_lo: f64,
        diag_hi: f64,
    },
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
        let singular = self.problem.is_singular(self.op);
        let shared = SharedSlice::new(data);
        let blocks = plane.div_ceil(BLOCK);
        let z_scratch = || match &self.z {
            ZSolve::Transform(t) => Some(t.scratch()),
            _ => None,
        };
        (0..blocks)
            .into_par_iter()
            .map_init(
                || (vec![0.0; BLOCK * nz], vec![0.0; BLOCK * nz], z_scratch()),
                |(buf, sweep, zs), block| {
                    let ij0 = block * BLOCK;
                    let b = BLOCK.min(plane - ij0);
                    // Thomas sweeps run across columns (k-major, buf[k b + c]); transforms
                    // want each column contiguous (column-major, buf[c nz + k]).
                    let k_major = matches!(self.z, ZSolve::Tridiagonal { .. });
                    let at = |k: usize, c: usize| if k_major { k * b + c } else { c * nz + k };
                    for k in 0..nz {
                        for c in 0..b {
                            // SAFETY: every block owns the columns ij0..ij0+b exclusively.
                            buf[at(k, c)] = unsafe { shared.read(k * plane + ij0 + c) };
                        }
                    }
                    let zero_mode = singular && ij0 == 0;
                    let removed = match &self.z {
                        ZSolve::Transform(t) => self.solve_columns_by_transform(
                            t,
                            &mut buf[..b * nz],
                            ij0,
                            zero_mode,
                            zs.as_mut().expect("z scratch"),
                        ),
                        ZSolve::Tridiagonal { diag_lo, diag_hi } => self.solve_columns_by_thomas(
                            *diag_lo, *diag_hi, buf, b, ij0, zero_mode, sweep,
                        ),
                    };
                    for k in 0..nz {
                        for c in 0..b {
                            // SAFETY: as above, disjoint columns per block.
                            unsafe { shared.write(k * plane + ij0 + c, buf[at(k, c)]) };
                        }
                    }
                    removed
                },
            )
            .reduce(|| None, |a, b| a.or(b))
    }

    /// Periodic z: transform, divide and back-transform each column of a column-major
    /// block of `b` columns starting at mode `ij0`.
    fn solve_columns_by_transform(
        &self,
        t: &LineTransform,
        buf: &mut [f64],
        ij0: usize,
        zero_mode: bool,
        zs: &mut LineScratch,
    ) -> Option<f64> {
        let nz = self.problem.shape[2];
        let Operator { shift, scale } = self.op;
        let norm = self.xy_round_trip * t.round_trip;
        let mut removed = None;
        for (c, line) in buf.chunks_mut(nz).enumerate() {
            let is_zero = zero_mode && c == 0;
            if is_zero {
                // Σ_k of the (0,0) column is Σ f: its mode is removed (zero-mean gauge).
                removed = Some(line.iter().sum::<f64>() / self.problem.len() as f64);
            }
            let xy = self.eig_xy[ij0 + c];
            t.solve_diagonal(line, zs, |k, lz| {
                if is_zero && k == 0 {
                    f64::INFINITY
                } else {
                    norm * (shift + scale * (xy + lz))
                }
            });
        }
        removed
    }

    /// Bounded z: Thomas sweeps of `σ + c(λ_xy + D_zz)` run across the `b` columns of a
    /// k-major block at once (independent recursions, so they vectorise). The singular
    /// (0,0) column is solved alone with its first value pinned, then shifted to zero mean.
    #[allow(clippy::too_many_arguments)]
    fn solve_columns_by_thomas(
        &self,
        diag_lo: f64,
        diag_hi: f64,
        buf: &mut [f64],
        b: usize,
        ij0: usize,
        zero_mode: bool,
        sweep: &mut [f64],
    ) -> Option<f64> {
        let nz = self.problem.shape[2];
        let Operator { shift, scale } = self.op;
        let h2 = self.problem.h * self.problem.h;
        let off = scale / h2;
        let end = |k: usize| {
            if nz == 1 {
                diag_lo + diag_hi + 2.0
            } else if k == 0 {
                diag_lo
            } else if k == nz - 1 {
                diag_hi
            } else {
                -2.0
            }
        };
        let xy = &self.eig_xy[ij0..ij0 + b];
        let inv = 1.0 / self.xy_round_trip;
        let mut removed = None;
        // The (0,0) mode (column 0 of block 0) of a singular problem is solved on its own.
        let first = usize::from(zero_mode);
        if zero_mode {
            let mean = (0..nz).map(|k| buf[k * b]).sum::<f64>() / nz as f64;
            removed = Some(mean * nz as f64 / self.problem.len() as f64);
            (0..nz).for_each(|k| buf[k * b] -= mean);
            // Pin the first value, solve rows 1.. (row 0 holds by compatibility), zero the mean.
            buf[0] = 0.0;
            thomas_strided(
                &mut buf[b..],
                &mut sweep[b..],
                b,
                nz - 1,
                |k| shift + scale * end(k + 1) / h2,
                off,
            );
            let m = (0..nz).map(|k| buf[k * b]).sum::<f64>() / nz as f64;
            (0..nz).for_each(|k| buf[k * b] = (buf[k * b] - m) * inv);
        }
        // Forward sweep over the remaining columns, all at once.
        let dk = |k: usize, c: usize| shift + scale * (xy[c] + end(k) / h2);
        for c in first..b {
            let d = dk(0, c);
            sweep[c] = off / d;
            buf[c] /= d;
        }
        for k in 1..nz {
            let (prev, cur) = buf.split_at_mut(k * b);
            let (sprev, scur) = sweep.split_at_mut(k * b);
            let (prev, sprev) = (&prev[(k - 1) * b..], &sprev[(k - 1) * b..]);
            for c in first..b {
                let d = dk(k, c) - off * sprev[c];
                scur[c] = off / d;
                cur[c] = (cur[c] - off * prev[c]) / d;
            }
        }
        for k in (0..nz - 1).rev() {
            let (cur, next) = buf.split_at_mut((k + 1) * b);
            let cur = &mut cur[k * b..];
            let s = &sweep[k * b..(k + 1) * b];
            for c in first..b {
                cur[c] -= s[c] * next[c];
            }
        }
        for k in 0..nz {
            buf[k * b + first..(k + 1) * b]
                .iter_mut()
                .for_each(|v| *v *= inv);
        }
        removed
    }
}

/// Thomas algorithm for `n` unknowns stored with `stride` in `rhs` (overwritten with the
/// solution), constant off-diagonal `off`, diagonal `diag(k)`; `sweep` is scratch with
/// the same layout.
fn thomas_strided(
    rhs: &mut [f64],
    sweep: &mut [f64],
    stride: usize,
    n: usize,
    diag: impl Fn(usize) -> f64,
    off: f64,
) {
    if n == 0 {
        return;
    }
    let mut d = diag(0);
    sweep[0] = off / d;
    rhs[0] /= d;
    for k in 1..n {
        d = diag(k) - off * sweep[(k - 1) * stride];
        sweep[k * stride] = off / d;
        rhs[k * stride] = (rhs[k * stride] - off * rhs[(k - 1) * stride]) / d;
    }
    for k in (0..n - 1).rev() {
        rhs[k * stride] -= sweep[k * stride] * rhs[(k + 1) * stride];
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
            return Err(PoissonError::Length {
                expected,
                got: rhs.len(),
            });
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
