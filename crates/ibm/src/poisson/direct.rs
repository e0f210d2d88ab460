//! Reference solver: faer sparse Cholesky of the same 7-point matrix the spectral solver
//! diagonalises. Factorised once at construction; for grids up to about 48³.

use super::line::LineOperator;
use super::{check_definite, Operator, PoissonError, PoissonSolver, Problem, SolveInfo};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};
use std::collections::BTreeMap;

/// Largest number of unknowns accepted (48³ ≈ 110 000 plus margin).
pub const DIRECT_MAX_UNKNOWNS: usize = 150_000;

pub struct DirectSolver {
    problem: Problem,
    op: Operator,
    factor: Llt<usize, f64>,
    /// The factorised matrix is `sign · V (σ I + c ∇²_h)`, chosen positive (semi)definite.
    sign: f64,
    singular: bool,
    /// Control-volume size of every unknown (m³), x fastest.
    volumes: Vec<f64>,
}

impl DirectSolver {
    pub fn new(problem: Problem, op: Operator) -> Result<Self, PoissonError> {
        check_definite(op)?;
        let len = problem.len();
        if len > DIRECT_MAX_UNKNOWNS {
            return Err(PoissonError::TooLarge {
                max: DIRECT_MAX_UNKNOWNS,
                got: len,
            });
        }
        let singular = problem.is_singular(op);
        let sign = if op.scale > 0.0 || op.shift < 0.0 {
            -1.0
        } else {
            1.0
        };
        let entries = assemble(&problem, op, sign, singular)?;
        let matrix = SparseColMat::<usize, f64>::try_new_from_triplets(len, len, &entries)
            .map_err(|e| PoissonError::Factorisation(format!("{e:?}")))?;
        let factor = matrix
            .sp_cholesky(Side::Lower)
            .map_err(|e| PoissonError::Factorisation(format!("{e:?}")))?;
        let [lx, ly, lz] = [0, 1, 2].map(|a| problem.line_operator(a));
        let lines = [lx?, ly?, lz?];
        let [nx, ny, nz] = problem.shape;
        let volumes = (0..nz)
            .flat_map(|k| (0..ny).flat_map(move |j| (0..nx).map(move |i| [i, j, k])))
            .map(|idx| volume_weight(&lines, idx))
            .collect();
        Ok(DirectSolver {
            problem,
            op,
            factor,
            sign,
            singular,
            volumes,
        })
    }
}

/// Triplets of `sign V (σ I + c ∇²_h)`, summed per entry, with `V` the diagonal of the
/// control-volume sizes (which makes the stretched operator symmetric; 1-D operators from
/// `line.rs`, the same the spectral solver diagonalises). When singular, row and column 0
/// are replaced by the identity (the value there is pinned, then the mean removed).
fn assemble(
    problem: &Problem,
    op: Operator,
    sign: f64,
    singular: bool,
) -> Result<Vec<Triplet<usize, usize, f64>>, PoissonError> {
    let [nx, ny, nz] = problem.shape;
    let lines = [0, 1, 2].map(|a| problem.line_operator(a));
    let [lx, ly, lz] = lines;
    let lines = [lx?, ly?, lz?];
    let index = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    let mut entries: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut add = |r: usize, c: usize, v: f64| *entries.entry((r, c)).or_insert(0.0) += v;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let row = index(i, j, k);
                let idx = [i, j, k];
                let volume = sign * volume_weight(&lines, idx);
                add(row, row, volume * op.shift);
                for (a, line) in lines.iter().enumerate() {
                    let n = problem.shape[a];
                    let m = idx[a];
                    add(row, row, volume * op.scale * line.diag[m]);
                    let mut neighbour = |to: usize, coefficient: f64| {
                        if coefficient != 0.0 && n > 1 {
                            let mut nb = idx;
                            nb[a] = to;
                            add(
                                row,
                                index(nb[0], nb[1], nb[2]),
                                volume * op.scale * coefficient,
                            );
                        }
                    };
                    neighbour((m + n - 1) % n.max(1), line.lower[m]);
                    neighbour((m + 1) % n.max(1), line.upper[m]);
                }
            }
        }
    }
    Ok(entries
        .into_iter()
        .filter(|&((r, c), _)| !singular || (r != 0 && c != 0))
        .map(|((r, c), v)| Triplet::new(r, c, v))
        .chain(singular.then(|| Triplet::new(0, 0, 1.0)))
        .collect())
}

/// The control-volume size of unknown `idx` (m³).
fn volume_weight(lines: &[LineOperator; 3], idx: [usize; 3]) -> f64 {
    (0..3).map(|a| lines[a].weights[idx[a]]).product()
}

impl PoissonSolver for DirectSolver {
    fn problem(&self) -> &Problem {
        &self.problem
    }
    fn operator(&self) -> Operator {
        self.op
    }
    fn solve(&mut self, rhs: &mut [f64]) -> Result<SolveInfo, PoissonError> {
        let len = self.problem.len();
        if rhs.len() != len {
            return Err(PoissonError::Length {
                expected: len,
                got: rhs.len(),
            });
        }
        let mut info = SolveInfo::default();
        let total: f64 = self.volumes.iter().sum();
        let weighted_mean =
            |x: &[f64]| x.iter().zip(&self.volumes).map(|(v, w)| v * w).sum::<f64>() / total;
        if self.singular {
            let mean = weighted_mean(rhs);
            rhs.iter_mut().for_each(|v| *v -= mean);
            info = SolveInfo {
                zero_mean_gauge: true,
                rhs_mean: mean,
            };
        }
        for (v, w) in rhs.iter_mut().zip(&self.volumes) {
            *v *= self.sign * w;
        }
        if self.singular {
            rhs[0] = 0.0;
        }
        self.factor
            .solve_in_place(MatMut::from_column_major_slice_mut(rhs, len, 1));
        if self.singular {
            let mean = weighted_mean(rhs);
            rhs.iter_mut().for_each(|v| *v -= mean);
        }
        Ok(info)
    }
}
