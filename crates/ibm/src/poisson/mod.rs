//! Pressure Poisson and velocity Helmholtz solvers for the 7-point operator
//! `σ x + c ∇²_h x = f` on a box of unknowns (x fastest), on uniform or stretched lines.
//!
//! Each direction carries a [`LineBc`]: where the unknowns sit (cell centres or faces)
//! and the condition at each end. That one description drives both back-ends:
//!
//! - [`SpectralSolver`]: fast transforms in x and y chosen from the line BCs (real FFT
//!   for periodic, DCT-II/DST-II for cell-centred Neumann/Dirichlet, DCT-IV/DST-IV for
//!   mixed ends, DST-I for face-located unknowns between two known boundary values), and
//!   in z a tridiagonal (Thomas) solve, or a transform when z is periodic. A stretched x
//!   or y line is diagonalised instead by the dense eigenvectors of its symmetrised
//!   operator (fast diagonalisation, `line.rs`), applied as faer matrix products; a
//!   stretched z line needs no transform (its tridiagonal solve takes any spacing).
//! - [`DirectSolver`]: faer sparse Cholesky of the *same* matrix, the reference.
//!
//! Where the operator is singular (σ = 0, no Dirichlet end anywhere) the right-hand side
//! is projected onto zero mean first and the zero-mean solution is returned.

mod direct;
mod line;
mod spectral;
mod transform;

pub use direct::DirectSolver;
pub use spectral::SpectralSolver;

/// Where the unknowns of a line sit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LineLocation {
    /// Cell centres; a boundary condition acts through a ghost half a cell outside.
    Cell,
    /// Cell faces; the two boundary faces carry known values (Dirichlet), so the
    /// unknowns are the `n − 1` interior faces (all `n` faces when periodic).
    Face,
}

/// Condition at one end of a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    Periodic,
    /// Homogeneous Dirichlet (value zero at the boundary).
    Dirichlet,
    /// Homogeneous Neumann (zero normal derivative at the boundary).
    Neumann,
}

/// Location of the unknowns and the end conditions along one direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineBc {
    pub location: LineLocation,
    pub lo: End,
    pub hi: End,
}

impl LineBc {
    pub fn new(location: LineLocation, lo: End, hi: End) -> Self {
        LineBc { location, lo, hi }
    }
    pub fn periodic(location: LineLocation) -> Self {
        LineBc::new(location, End::Periodic, End::Periodic)
    }
    pub fn is_periodic(&self) -> bool {
        self.lo == End::Periodic
    }
    /// Every line kind the solvers handle: periodic, the four Neumann/Dirichlet pairs at
    /// cell centres, and Dirichlet–Dirichlet at faces (a wall-normal velocity component).
    pub fn supported() -> [LineBc; 6] {
        use End::*;
        use LineLocation::*;
        [
            LineBc::periodic(Cell),
            LineBc::new(Cell, Neumann, Neumann),
            LineBc::new(Cell, Dirichlet, Dirichlet),
            LineBc::new(Cell, Neumann, Dirichlet),
            LineBc::new(Cell, Dirichlet, Neumann),
            LineBc::new(Face, Dirichlet, Dirichlet),
        ]
    }
    /// Number of unknowns on a line of `cells` cells.
    pub fn unknowns(&self, cells: usize) -> usize {
        match (self.location, self.is_periodic()) {
            (LineLocation::Face, false) => cells - 1,
            _ => cells,
        }
    }
    /// Diagonal entry (times h²) of the 1-D second difference at an end unknown.
    pub(crate) fn end_diagonal(&self, end: End) -> Result<f64, PoissonError> {
        match (self.location, end) {
            (_, End::Periodic) => Ok(-2.0),
            (LineLocation::Cell, End::Neumann) => Ok(-1.0),
            (LineLocation::Cell, End::Dirichlet) => Ok(-3.0),
            (LineLocation::Face, End::Dirichlet) => Ok(-2.0),
            (LineLocation::Face, End::Neumann) => Err(PoissonError::UnsupportedBc(*self)),
        }
    }
    pub(crate) fn validate(&self) -> Result<(), PoissonError> {
        if (self.lo == End::Periodic) != (self.hi == End::Periodic) {
            return Err(PoissonError::UnsupportedBc(*self));
        }
        self.end_diagonal(self.lo)?;
        self.end_diagonal(self.hi)?;
        Ok(())
    }
}

/// The operator `σ x + c ∇²_h x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Operator {
    /// σ (units of the right-hand side per unit of x).
    pub shift: f64,
    /// c (multiplies the discrete Laplacian, 1/m²).
    pub scale: f64,
}

impl Operator {
    /// `∇²_h x = f`.
    pub const POISSON: Operator = Operator {
        shift: 0.0,
        scale: 1.0,
    };

    /// `(1 − a ∇²_h) x = f`, the Crank–Nicolson Helmholtz operator with `a = α Δt ν` (m²).
    pub fn helmholtz(a: f64) -> Self {
        Operator {
            shift: 1.0,
            scale: -a,
        }
    }
}

/// A box of unknowns: its shape, the line conditions and the cell widths.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// Unknowns per direction (x fastest in the dense arrays).
    pub shape: [usize; 3],
    pub lines: [LineBc; 3],
    /// Widths (m) of the cells along each direction (one per cell, not per unknown).
    pub widths: [Vec<f64>; 3],
}

impl Problem {
    /// The problem on a uniform grid of `cells` of size `h` (m), with the unknown count
    /// implied by the line BCs.
    pub fn new(cells: [usize; 3], lines: [LineBc; 3], h: f64) -> Result<Self, PoissonError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(PoissonError::Shape(format!("h = {h}")));
        }
        Problem::with_widths(lines, cells.map(|n| vec![h; n]))
    }

    /// The problem on the cells of `grid` (uniform or stretched).
    pub fn on_grid(grid: &crate::grid::Grid, lines: [LineBc; 3]) -> Result<Self, PoissonError> {
        Problem::with_widths(lines, [0, 1, 2].map(|a| grid.widths(a)))
    }

    /// The problem on cells of the given widths (m) along each direction.
    pub fn with_widths(lines: [LineBc; 3], widths: [Vec<f64>; 3]) -> Result<Self, PoissonError> {
        for l in &lines {
            l.validate()?;
        }
        if widths
            .iter()
            .flatten()
            .any(|w| !(w.is_finite() && *w > 0.0))
        {
            return Err(PoissonError::Shape(
                "cell widths must be finite and > 0".into(),
            ));
        }
        let shape = [0, 1, 2].map(|a| {
            if widths[a].is_empty() {
                0
            } else {
                lines[a].unknowns(widths[a].len())
            }
        });
        if shape.contains(&0) {
            return Err(PoissonError::Shape(format!("shape {shape:?}")));
        }
        Ok(Problem {
            shape,
            lines,
            widths,
        })
    }

    /// The common width (m) of the cells along `a` when they are all equal.
    pub fn uniform_width(&self, a: usize) -> Option<f64> {
        let w = &self.widths[a];
        let h = w[0];
        w.iter().all(|&x| (x - h).abs() <= 1e-12 * h).then_some(h)
    }

    /// The 1-D operator along direction `a`.
    pub(crate) fn line_operator(&self, a: usize) -> Result<line::LineOperator, PoissonError> {
        line::LineOperator::new(self.lines[a], &self.widths[a])
    }

    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// True when the operator is singular: no shift and no Dirichlet end anywhere.
    pub fn is_singular(&self, op: Operator) -> bool {
        op.shift == 0.0
            && self
                .lines
                .iter()
                .all(|l| l.lo != End::Dirichlet && l.hi != End::Dirichlet)
    }
}

/// What a solve did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveInfo {
    /// The operator was singular and the zero-mean solution was returned (the mean
    /// weighted by cell volume, on a stretched grid).
    pub zero_mean_gauge: bool,
    /// Volume-weighted mean of the right-hand side removed to make a singular problem
    /// solvable (ideally round-off: a large value signals a net boundary flux).
    pub rhs_mean: f64,
}

/// Errors of the Poisson / Helmholtz solvers.
#[derive(Debug, thiserror::Error)]
pub enum PoissonError {
    #[error("unsupported line boundary condition {0:?} (face-located unknowns need Dirichlet ends; periodic must be on both ends)")]
    UnsupportedBc(LineBc),
    #[error("a periodic z line must be uniform (the z transform needs one spacing); stretch x or y, or make z bounded")]
    StretchedPeriodicZ,
    #[error("bad problem shape: {0}")]
    Shape(String),
    #[error("right-hand side has {got} values, the problem has {expected}")]
    Length { expected: usize, got: usize },
    #[error("the direct solver is limited to {max} unknowns (got {got}); use the spectral solver")]
    TooLarge { max: usize, got: usize },
    #[error("operator σ = {shift}, c = {scale} is not definite (need c ≥ 0 with σ ≤ 0, or c ≤ 0 with σ ≥ 0)")]
    Indefinite { shift: f64, scale: f64 },
    #[error("sparse factorisation failed: {0}")]
    Factorisation(String),
}

/// A solver of `σ x + c ∇²_h x = f`, in place on a dense array of [`Problem::shape`].
pub trait PoissonSolver: Send + Sync {
    fn problem(&self) -> &Problem;
    fn operator(&self) -> Operator;
    /// Overwrite `rhs` with the solution.
    fn solve(&mut self, rhs: &mut [f64]) -> Result<SolveInfo, PoissonError>;
}

/// Which back-end solves the pressure equation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PoissonBackend {
    #[default]
    Spectral,
    Direct,
}

/// Build the chosen back-end.
pub fn build_solver(
    backend: PoissonBackend,
    problem: Problem,
    op: Operator,
) -> Result<Box<dyn PoissonSolver>, PoissonError> {
    Ok(match backend {
        PoissonBackend::Spectral => Box::new(SpectralSolver::new(problem, op)?),
        PoissonBackend::Direct => Box::new(DirectSolver::new(problem, op)?),
    })
}

fn check_definite(op: Operator) -> Result<(), PoissonError> {
    let ok = (op.scale >= 0.0 && op.shift <= 0.0) || (op.scale <= 0.0 && op.shift >= 0.0);
    if ok && op.shift.is_finite() && op.scale.is_finite() && (op.shift != 0.0 || op.scale != 0.0) {
        Ok(())
    } else {
        Err(PoissonError::Indefinite {
            shift: op.shift,
            scale: op.scale,
        })
    }
}
