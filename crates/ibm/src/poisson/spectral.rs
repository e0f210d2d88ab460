//! Transform–transform–tridiagonal solver (the CaNS recipe), with dense transforms on
//! stretched x and y lines (fast diagonalisation).
//!
//! 1. per z-plane (parallel over planes): forward transform of every x-row, then of every
//!    y-column (gathered in blocks of [`BLOCK`] columns while the plane is in cache; a
//!    dense transform is one matrix product for the whole plane);
//! 2. per block of (x, y) modes (parallel over blocks): the z-line is solved — by a
//!    Thomas sweep of `σ + c(λ_x + λ_y + L_z)` when z is bounded (any spacing), or by a
//!    third transform and a division when z is periodic (uniform);
//! 3. per z-plane: backward transforms in y then x.
//!
//! Plans and per-thread scratch are created at construction; a solve allocates nothing
//! but rayon's per-task scratch handles.

use super::line::{DenseTransform, LineOperator};
use super::transform::{LineScratch, LineTransform};
use super::{check_definite, Operator, PoissonError, PoissonSolver, Problem, SolveInfo};
use faer::linalg::matmul::matmul;
use faer::{Accum, MatMut, MatRef, Par};
use rayon::prelude::*;
use std::marker::PhantomData;

/// Columns gathered together in the y and z stages.
const BLOCK: usize = 16;

/// How the x or y lines are diagonalised.
enum LineSolve {
    /// A fast transform (uniform spacing).
    Fast(LineTransform),
    /// The dense eigenvector transform of the stretched line's operator.
    Dense(DenseTransform),
}

impl LineSolve {
    fn new(problem: &Problem, a: usize) -> Result<Self, PoissonError> {
        Ok(match problem.uniform_width(a) {
            Some(h) => LineSolve::Fast(LineTransform::new(problem.lines[a], problem.shape[a], h)?),
            None => LineSolve::Dense(DenseTransform::new(&problem.line_operator(a)?)?),
        })
    }
    fn eigenvalues(&self) -> &[f64] {
        match self {
            LineSolve::Fast(t) => &t.eigenvalues,
            LineSolve::Dense(t) => &t.eigenvalues,
        }
    }
    fn round_trip(&self) -> f64 {
        match self {
            LineSolve::Fast(t) => t.round_trip,
            LineSolve::Dense(_) => 1.0,
        }
    }
    /// κ in `forward(f)[0] = κ Σ_i w_i f_i` for a line whose first mode is constant (the
    /// singular lines): the fast transforms' zero coefficient is the plain sum, the dense
    /// one's the first row of `Qᵀ W^{1/2}` (∝ w_i).
    fn zero_mode_scale(&self, op: &LineOperator) -> f64 {
        match self {
            LineSolve::Fast(_) => 1.0 / op.weights[0],
            LineSolve::Dense(t) => t.forward[(0, 0)] / op.weights[0],
        }
    }
    fn scratch(&self) -> Option<LineScratch> {
        match self {
            LineSolve::Fast(t) => Some(t.scratch()),
            LineSolve::Dense(_) => None,
        }
    }
}

enum ZSolve {
    /// Periodic (uniform) z.
    Transform(LineTransform),
    /// Bounded z, any spacing.
    Tridiagonal(LineOperator),
}

/// Per-thread scratch of the plane stage.
struct PlaneScratch {
    x: Option<LineScratch>,
    y: Option<LineScratch>,
    columns: Vec<f64>,
    /// The product of a dense transform (one plane).
    product: Vec<f64>,
}

/// Fast solver of `σ x + c ∇²_h x = f`; see the module documentation.
pub struct SpectralSolver {
    /// The problem as given.
    given: Problem,
    /// The problem as solved: a flat (2-D) problem, one unknown in z, is solved with y
    /// and z swapped — the same memory layout — so that y gets the tridiagonal solve
    /// (no transform at all, whatever its spacing) instead of a transform.
    problem: Problem,
    op: Operator,
    x: LineSolve,
    y: LineSolve,
    z: ZSolve,
    /// λ_x[i] + λ_y[j] (1/m²), x fastest.
    eig_xy: Vec<f64>,
    /// Product of the x and y round-trip factors.
    xy_round_trip: f64,
    /// Control-volume lengths of the z unknowns (m).
    z_weights: Vec<f64>,
    /// κ_x κ_y W_x W_y: the (0,0) coefficient of the x–y transform of f, per unit of its
    /// x–y volume-weighted mean (W the line lengths).
    zero_mode_norm: f64,
    /// The product of a dense x transform (the whole array; empty when x is uniform).
    x_product: Vec<f64>,
}

impl SpectralSolver {
    pub fn new(given: Problem, op: Operator) -> Result<Self, PoissonError> {
        check_definite(op)?;
        let mut problem = given.clone();
        if problem.shape[2] == 1 && problem.shape[1] > 1 {
            problem.shape.swap(1, 2);
            problem.lines.swap(1, 2);
            problem.widths.swap(1, 2);
        }
        let [nx, ny, _] = problem.shape;
        let x = LineSolve::new(&problem, 0)?;
        let y = LineSolve::new(&problem, 1)?;
        let z_op = problem.line_operator(2)?;
        let z_weights = z_op.weights.clone();
        let z = if problem.lines[2].is_periodic() {
            let h = problem
                .uniform_width(2)
                .ok_or(PoissonError::StretchedPeriodicZ)?;
            ZSolve::Transform(LineTransform::new(problem.lines[2], problem.shape[2], h)?)
        } else {
            ZSolve::Tridiagonal(z_op)
        };
        let mut eig_xy = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                eig_xy.push(x.eigenvalues()[i] + y.eigenvalues()[j]);
            }
        }
        let xy_round_trip = x.round_trip() * y.round_trip();
        let (x_op, y_op) = (problem.line_operator(0)?, problem.line_operator(1)?);
        let zero_mode_norm = x.zero_mode_scale(&x_op)
            * y.zero_mode_scale(&y_op)
            * x_op.weights.iter().sum::<f64>()
            * y_op.weights.iter().sum::<f64>();
        let x_product = match x {
            LineSolve::Dense(_) => vec![0.0; problem.len()],
            LineSolve::Fast(_) => Vec::new(),
        };
        Ok(SpectralSolver {
            x_product,
            given,
            problem,
            op,
            x,
            y,
            z,
            eig_xy,
            xy_round_trip,
            z_weights,
            zero_mode_norm,
        })
    }

    /// Change σ and c (e.g. the Helmholtz coefficient when Δt changes); no re-planning.
    pub fn set_operator(&mut self, op: Operator) -> Result<(), PoissonError> {
        check_definite(op)?;
        self.op = op;
        Ok(())
    }

    /// The x and y transforms (forward: x then y; backward: y then x). A dense x
    /// transform is one matrix product over the whole array (`nx × ny nz`, faer's
    /// parallel GEMM, far more efficient than a product per plane, and the only parallel
    /// form in 2-D); everything else runs per z-plane, the planes in parallel.
    fn transform_xy(&mut self, data: &mut [f64], forward: bool) {
        if !forward {
            self.plane_stage(data, false);
        }
        if let LineSolve::Dense(t) = &self.x {
            let nx = self.problem.shape[0];
            let rest = data.len() / nx;
            let m = if forward { &t.forward } else { &t.backward };
            let out = MatMut::from_column_major_slice_mut(&mut self.x_product, nx, rest);
            let d = MatRef::from_column_major_slice(data, nx, rest);
            matmul(out, Accum::Replace, m, d, 1.0, Par::rayon(0));
            data.copy_from_slice(&self.x_product);
        }
        if forward {
            self.plane_stage(data, true);
        }
    }

    /// Per z-plane (in parallel): the fast x transforms of the rows and the y transform.
    fn plane_stage(&self, data: &mut [f64], forward: bool) {
        let [nx, ny, _] = self.problem.shape;
        let dense_y = matches!(self.y, LineSolve::Dense(_));
        data.par_chunks_mut(nx * ny).for_each_init(
            || PlaneScratch {
                x: self.x.scratch(),
                y: self.y.scratch(),
                columns: vec![0.0; BLOCK * ny],
                product: vec![0.0; if dense_y { nx * ny } else { 0 }],
            },
            |s, plane| {
                if forward {
                    self.transform_x(plane, s, true);
                    self.transform_y(plane, s, true);
                } else {
                    self.transform_y(plane, s, false);
                    self.transform_x(plane, s, false);
                }
            },
        );
    }

    /// The fast x transform of every row of a plane (a dense one runs on the whole
    /// array in [`Self::transform_xy`]).
    fn transform_x(&self, plane: &mut [f64], s: &mut PlaneScratch, forward: bool) {
        let nx = self.problem.shape[0];
        if let LineSolve::Fast(t) = &self.x {
            let sx = s.x.as_mut().expect("fast transform scratch");
            for row in plane.chunks_mut(nx) {
                if forward {
                    t.forward(row, sx)
                } else {
                    t.backward(row, sx)
                }
            }
        }
    }

    /// The y transform of every column of a plane (dense: `P ← P Mᵀ`).
    fn transform_y(&self, plane: &mut [f64], s: &mut PlaneScratch, forward: bool) {
        let [nx, ny, _] = self.problem.shape;
        if ny == 1 {
            return;
        }
        match &self.y {
            LineSolve::Fast(t) => {
                let sy = s.y.as_mut().expect("fast transform scratch");
                self.columns_y(t, plane, sy, &mut s.columns, forward)
            }
            LineSolve::Dense(t) => {
                let m = if forward { &t.forward } else { &t.backward };
                let p = MatRef::from_column_major_slice(plane, nx, ny);
                let out = MatMut::from_column_major_slice_mut(&mut s.product, nx, ny);
                matmul(out, Accum::Replace, p, m.transpose(), 1.0, Par::Seq);
                plane.copy_from_slice(&s.product);
            }
        }
    }

    fn columns_y(
        &self,
        t: &LineTransform,
        plane: &mut [f64],
        s: &mut LineScratch,
        buf: &mut [f64],
        forward: bool,
    ) {
        let [nx, ny, _] = self.problem.shape;
        for i0 in (0..nx).step_by(BLOCK) {
            let b = BLOCK.min(nx - i0);
            for j in 0..ny {
                for c in 0..b {
                    buf[c * ny + j] = plane[j * nx + i0 + c];
                }
            }
            for line in buf[..b * ny].chunks_mut(ny) {
                if forward {
                    t.forward(line, s)
                } else {
                    t.backward(line, s)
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
                    let k_major = matches!(self.z, ZSolve::Tridiagonal(_));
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
                        ZSolve::Tridiagonal(line) => {
                            self.solve_columns_by_thomas(line, buf, b, ij0, zero_mode, sweep)
                        }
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
                // The (0,0) column holds the x–y weighted sums; its z mean is the RHS
                // mean, whose mode is removed (zero-mean gauge).
                removed = Some(line.iter().sum::<f64>() / nz as f64 / self.zero_mode_norm);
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

    /// Bounded z: Thomas sweeps of `σ + c(λ_xy + L_z)` run across the `b` columns of a
    /// k-major block at once (independent recursions, so they vectorise). The singular
    /// (0,0) column is solved alone with its first value pinned, then shifted to zero
    /// (weighted) mean.
    fn solve_columns_by_thomas(
        &self,
        line: &LineOperator,
        buf: &mut [f64],
        b: usize,
        ij0: usize,
        zero_mode: bool,
        sweep: &mut [f64],
    ) -> Option<f64> {
        let nz = self.problem.shape[2];
        let Operator { shift, scale } = self.op;
        let xy = &self.eig_xy[ij0..ij0 + b];
        let inv = 1.0 / self.xy_round_trip;
        let (lower, upper) = (&line.lower, &line.upper);
        let mut removed = None;
        // The (0,0) mode (column 0 of block 0) of a singular problem is solved on its own.
        let first = usize::from(zero_mode);
        if zero_mode {
            let weights = &self.z_weights;
            let total: f64 = weights.iter().sum();
            let weighted_mean =
                |buf: &[f64]| (0..nz).map(|k| weights[k] * buf[k * b]).sum::<f64>() / total;
            let mean = weighted_mean(buf);
            removed = Some(mean / self.zero_mode_norm);
            (0..nz).for_each(|k| buf[k * b] -= mean);
            // Pin the first value, solve rows 1.. (row 0 holds by compatibility), zero the mean.
            buf[0] = 0.0;
            thomas_strided(&mut buf[b..], &mut sweep[b..], b, nz - 1, |k| {
                let k = k + 1;
                (
                    scale * lower[k],
                    shift + scale * line.diag[k],
                    scale * upper[k],
                )
            });
            let m = weighted_mean(buf);
            (0..nz).for_each(|k| buf[k * b] = (buf[k * b] - m) * inv);
        }
        // Forward sweep over the remaining columns, all at once.
        let diag = |k: usize, c: usize| shift + scale * (xy[c] + line.diag[k]);
        for c in first..b {
            let d = diag(0, c);
            sweep[c] = scale * upper[0] / d;
            buf[c] /= d;
        }
        for k in 1..nz {
            let (prev, cur) = buf.split_at_mut(k * b);
            let (sprev, scur) = sweep.split_at_mut(k * b);
            let (prev, sprev) = (&prev[(k - 1) * b..], &sprev[(k - 1) * b..]);
            let (lo, up) = (scale * lower[k], scale * upper[k]);
            for c in first..b {
                let d = diag(k, c) - lo * sprev[c];
                scur[c] = up / d;
                cur[c] = (cur[c] - lo * prev[c]) / d;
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
/// solution); `row(k)` = (lower, diagonal, upper) coefficients of row `k` (the lower one of
/// row 0 and the upper one of row n − 1 are ignored); `sweep` is scratch with the same
/// layout.
fn thomas_strided(
    rhs: &mut [f64],
    sweep: &mut [f64],
    stride: usize,
    n: usize,
    row: impl Fn(usize) -> (f64, f64, f64),
) {
    if n == 0 {
        return;
    }
    let (_, d, up) = row(0);
    sweep[0] = up / d;
    rhs[0] /= d;
    for k in 1..n {
        let (lo, d, up) = row(k);
        let d = d - lo * sweep[(k - 1) * stride];
        sweep[k * stride] = up / d;
        rhs[k * stride] = (rhs[k * stride] - lo * rhs[(k - 1) * stride]) / d;
    }
    for k in (0..n - 1).rev() {
        rhs[k * stride] -= sweep[k * stride] * rhs[(k + 1) * stride];
    }
}

impl PoissonSolver for SpectralSolver {
    fn problem(&self) -> &Problem {
        &self.given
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
        self.transform_xy(rhs, true);
        let removed = self.column_stage(rhs);
        self.transform_xy(rhs, false);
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
