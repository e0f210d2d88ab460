//! The 1-D second difference along one line of a possibly non-uniform grid, and its
//! fast-diagonalisation transform.
//!
//! On cells of widths `w_i`, the staggered second difference of a centred value is
//! `[(x_{i+1} − x_i)/g_i − (x_i − x_{i−1})/g_{i−1}] / w_i` with `g_i = (w_i + w_{i+1})/2`
//! the distance between centres; of a face value (unknown `i` on the face between cells
//! `i` and `i + 1`) it is `[(x_{i+1} − x_i)/w_{i+1} − (x_i − x_{i−1})/w_i] / g_i`. These
//! are the operators CaNS (Costa 2018) writes for its stretched direction. Both are
//! symmetric after multiplying row `i` by its control-volume length (`w_i`, resp. `g_i`):
//! with `W` that diagonal, `S = W^{1/2} L W^{−1/2}` is symmetric, `S = Q Λ Qᵀ`, and
//! `L = (W^{−1/2} Q) Λ (Qᵀ W^{1/2})`. The two bracketed matrices are the forward and
//! backward transforms of the fast-diagonalisation method (Lynch, Rice & Thomas 1964):
//! dense, computed once with faer's symmetric eigensolver, applied as matrix products.

use super::{End, LineBc, LineLocation, PoissonError};
use faer::{Mat, Side};

/// The tridiagonal (periodic: cyclic) 1-D operator `L` (1/m²) and its symmetrising
/// weights.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LineOperator {
    pub diag: Vec<f64>,
    /// Coefficient of the previous unknown (of the last one at `i = 0` when periodic, else 0 there).
    pub lower: Vec<f64>,
    /// Coefficient of the next unknown (of the first one at the end when periodic, else 0 there).
    pub upper: Vec<f64>,
    /// Control-volume length of each unknown (m): `weights[i] L[i][j]` is symmetric.
    pub weights: Vec<f64>,
}

impl LineOperator {
    /// The operator on a line of cells of `widths` (m) with the line's conditions. A
    /// Dirichlet end of a centred line acts through a ghost mirrored a cell width outside
    /// (value `−x_0`), a Neumann end through a ghost equal to `x_0`, a face line's end
    /// through the known (zero) boundary face.
    pub fn new(bc: LineBc, widths: &[f64]) -> Result<Self, PoissonError> {
        bc.validate()?;
        let n = widths.len();
        let periodic = bc.is_periodic();
        let unknowns = bc.unknowns(n);
        let wrap = |i: usize| widths[i % n];
        // (own length, distance to the next unknown, distance to the previous one)
        let geometry = |i: usize| match bc.location {
            LineLocation::Cell => {
                let next = 0.5 * (wrap(i) + wrap(i + 1));
                let prev = 0.5 * (widths[i] + widths[(i + n - 1) % n]);
                (widths[i], next, prev)
            }
            LineLocation::Face => (0.5 * (widths[i] + wrap(i + 1)), wrap(i + 1), widths[i]),
        };
        let mut op = LineOperator {
            diag: vec![0.0; unknowns],
            lower: vec![0.0; unknowns],
            upper: vec![0.0; unknowns],
            weights: vec![0.0; unknowns],
        };
        for i in 0..unknowns {
            let (own, next, prev) = geometry(i);
            op.weights[i] = own;
            for (is_next, distance) in [(true, next), (false, prev)] {
                let at_end = if is_next { i + 1 == unknowns } else { i == 0 };
                let coefficient = 1.0 / (distance * own);
                if !at_end || periodic {
                    op.diag[i] -= coefficient;
                    if unknowns == 1 {
                        op.diag[i] += coefficient; // the neighbour is the point itself
                    } else if is_next {
                        op.upper[i] = coefficient;
                    } else {
                        op.lower[i] = coefficient;
                    }
                    continue;
                }
                let end = if is_next { bc.hi } else { bc.lo };
                op.diag[i] -= match (bc.location, end) {
                    (LineLocation::Cell, End::Neumann) => 0.0,
                    // The ghost −x sits a mirrored cell width away: (−x − x)/w_i.
                    (LineLocation::Cell, End::Dirichlet) => 2.0 / (own * own),
                    // The boundary face (value 0) is a cell width away.
                    (LineLocation::Face, End::Dirichlet) => coefficient,
                    _ => return Err(PoissonError::UnsupportedBc(bc)),
                };
            }
        }
        Ok(op)
    }

    pub fn len(&self) -> usize {
        self.diag.len()
    }

    /// The dense matrix `L`.
    pub fn dense(&self) -> Mat<f64> {
        let n = self.len();
        let mut m = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            m[(i, i)] += self.diag[i];
            if n > 1 {
                m[(i, (i + n - 1) % n)] += self.lower[i];
                m[(i, (i + 1) % n)] += self.upper[i];
            }
        }
        m
    }
}

/// The dense fast-diagonalisation transform of a [`LineOperator`]: `backward · diag(λ) ·
/// forward = L` and `backward · forward = I`, the eigenvalues in decreasing order (the
/// zero eigenvalue of a singular line first, as the fast transforms order theirs).
pub(crate) struct DenseTransform {
    /// `Qᵀ W^{1/2}` (n × n).
    pub forward: Mat<f64>,
    /// `W^{−1/2} Q` (n × n).
    pub backward: Mat<f64>,
    /// Eigenvalues of `L` (1/m²).
    pub eigenvalues: Vec<f64>,
}

impl DenseTransform {
    pub fn new(op: &LineOperator) -> Result<Self, PoissonError> {
        let n = op.len();
        let sqrt_w: Vec<f64> = op.weights.iter().map(|w| w.sqrt()).collect();
        let l = op.dense();
        let symmetric = Mat::<f64>::from_fn(n, n, |i, j| {
            // S = W^{1/2} L W^{−1/2}, averaged with its transpose to remove round-off asymmetry.
            0.5 * (sqrt_w[i] * l[(i, j)] / sqrt_w[j] + sqrt_w[j] * l[(j, i)] / sqrt_w[i])
        });
        let eigen = symmetric
            .self_adjoint_eigen(Side::Lower)
            .map_err(|e| PoissonError::Factorisation(format!("line eigendecomposition: {e:?}")))?;
        let (q, s) = (eigen.U(), eigen.S().column_vector());
        // faer sorts increasingly; the operator is negative semi-definite, so reversing puts
        // the zero mode first.
        let order: Vec<usize> = (0..n).rev().collect();
        Ok(DenseTransform {
            forward: Mat::from_fn(n, n, |k, i| q[(i, order[k])] * sqrt_w[i]),
            backward: Mat::from_fn(n, n, |i, k| q[(i, order[k])] / sqrt_w[i]),
            eigenvalues: order.iter().map(|&k| s[k]).collect(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::AxisSpacing;

    fn widths(n_core: usize) -> Vec<f64> {
        AxisSpacing::stretched(0.1, n_core, 0.9, 1.3, 1.1)
            .unwrap()
            .widths()
            .to_vec()
    }

    /// On uniform widths the operator is the familiar `(1, −2, 1)/h²` with the end
    /// diagonals the fast transforms assume.
    #[test]
    fn uniform_operator_matches_the_end_diagonals() {
        let h = 0.25;
        for bc in LineBc::supported() {
            let op = LineOperator::new(bc, &[h; 6]).unwrap();
            let n = op.len();
            for i in 1..n - 1 {
                assert!((op.diag[i] * h * h + 2.0).abs() < 1e-12, "{bc:?}");
                assert!((op.lower[i] * h * h - 1.0).abs() < 1e-12);
            }
            let lo = op.diag[0] * h * h;
            let hi = op.diag[n - 1] * h * h;
            assert!(
                (lo - bc.end_diagonal(bc.lo).unwrap()).abs() < 1e-12,
                "{bc:?} {lo}"
            );
            assert!(
                (hi - bc.end_diagonal(bc.hi).unwrap()).abs() < 1e-12,
                "{bc:?} {hi}"
            );
        }
    }

    /// The dense transform diagonalises the stretched operator and inverts itself, for
    /// every line kind.
    #[test]
    fn dense_transform_diagonalises_the_stretched_operator() {
        let w = widths(5);
        for bc in LineBc::supported() {
            let op = LineOperator::new(bc, &w).unwrap();
            let t = DenseTransform::new(&op).unwrap();
            let n = op.len();
            let l = op.dense();
            let scale = l.norm_max();
            for i in 0..n {
                for j in 0..n {
                    let (mut rebuilt, mut identity) = (0.0, 0.0);
                    for k in 0..n {
                        rebuilt += t.backward[(i, k)] * t.eigenvalues[k] * t.forward[(k, j)];
                        identity += t.backward[(i, k)] * t.forward[(k, j)];
                    }
                    let expected = if i == j { 1.0 } else { 0.0 };
                    assert!(
                        (rebuilt - l[(i, j)]).abs() < 1e-11 * scale,
                        "{bc:?} ({i},{j})"
                    );
                    assert!((identity - expected).abs() < 1e-12, "{bc:?} ({i},{j})");
                }
            }
            // weights symmetrise: w_i L_ij = w_j L_ji
            for i in 0..n {
                for j in 0..n {
                    let a = op.weights[i] * l[(i, j)];
                    let b = op.weights[j] * l[(j, i)];
                    assert!((a - b).abs() < 1e-12 * scale, "{bc:?}");
                }
            }
            assert!(t.eigenvalues.windows(2).all(|e| e[0] >= e[1]));
        }
    }
}
