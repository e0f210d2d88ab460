//! Reference solver: faer sparse Cholesky of the same 7-point matrix the spectral solver
//! diagonalises. Factorised once at construction; for grids up to about 48³.

use super::{check_definite, End, Operator, PoissonError, PoissonSolver, Problem, SolveInfo};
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
    /// The factorised matrix is `sign · (σ I + c ∇²_h)`, chosen positive (semi)definite.
    sign: f64,
    singular: bool,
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
        Ok(DirectSolver {
            problem,
            op,
            factor,
            sign,
            singular,
        })
    }
}

/// Triplets of `sign (σ I + c ∇²_h)`, summed per entry. When singular, row and column 0
/// are replaced by the identity (the value there is pinned, then the mean removed).
fn assemble(
    problem: &Problem,
    op: Operator,
    sign: f64,
    singular: bool,
) -> Result<Vec<Triplet<usize, usize, f64>>, PoissonError> {
    let [nx, ny, nz] = problem.shape;
    let h2 = problem.h * problem.h;
    let index = |i: usize, j: usize, k: usize| i + nx * (j + ny * k);
    let mut entries: BTreeMap<(usize, usize), f64> = BTreeMap::new();
    let mut add = |r: usize, c: usize, v: f64| *entries.entry((r, c)).or_insert(0.0) += v;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let row = index(i, j, k);
                let idx = [i, j, k];
                add(row, row, sign * op.shift);
                for a in 0..3 {
                    let n = problem.shape[a];
                    let line = problem.lines[a];
                    let mut neighbour = |delta: isize| -> Result<(), PoissonError> {
                        let m = idx[a] as isize + delta;
                        let end = if delta < 0 { line.lo } else { line.hi };
                        if (0..n as isize).contains(&m) || end == End::Periodic {
                            let mut nb = idx;
                            nb[a] = m.rem_euclid(n as isize) as usize;
                            add(row, index(nb[0], nb[1], nb[2]), sign * op.scale / h2);
                        } else {
                            // The ghost folds into the diagonal (end_diagonal = −2 + ghost weight).
                            let folded = line.end_diagonal(end)? + 2.0;
                            add(row, row, sign * op.scale * folded / h2);
                        }
                        Ok(())
                    };
                    neighbour(-1)?;
                    neighbour(1)?;
                    add(row, row, -2.0 * sign * op.scale / h2);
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
        if self.singular {
            let mean = rhs.iter().sum::<f64>() / len as f64;
            rhs.iter_mut().for_each(|v| *v -= mean);
            rhs[0] = 0.0;
            info = SolveInfo {
                zero_mean_gauge: true,
                rhs_mean: mean,
            };
        }
        rhs.iter_mut().for_each(|v| *v *= self.sign);
        self.factor
            .solve_in_place(MatMut::from_column_major_slice_mut(rhs, len, 1));
        if self.singular {
            let mean = rhs.iter().sum::<f64>() / len as f64;
            rhs.iter_mut().for_each(|v| *v -= mean);
        }
        Ok(info)
    }
}
