//! Flow diagnostics: divergence, kinetic energy, stability numbers.

use crate::field::Field;
use crate::grid::Grid;
use rayon::prelude::*;

/// Largest |∇·u| (1/s) over the cells.
pub fn max_divergence(vel: &[Field; 3], grid: &Grid) -> f64 {
    let mut div = vec![0.0; grid.cells()];
    crate::ops::divergence(vel, grid.h, 1.0, &mut div);
    div.par_iter()
        .fold(|| 0.0f64, |m, v| m.max(v.abs()))
        .reduce(|| 0.0, f64::max)
}

/// `max|∇·u| h / max|u|`: the divergence relative to the velocity gradients the grid
/// can represent (round-off is ~1e-15 here).
pub fn scaled_divergence(vel: &[Field; 3], grid: &Grid) -> f64 {
    let umax = vel.iter().map(Field::max_abs).fold(0.0, f64::max);
    if umax == 0.0 {
        return 0.0;
    }
    max_divergence(vel, grid) * grid.h / umax
}

/// Kinetic energy per unit density, ½ Σ |u|² h³ (m⁵/s²), over the stored faces.
pub fn kinetic_energy(vel: &[Field; 3], grid: &Grid) -> f64 {
    0.5 * grid.h.powi(3)
        * vel
            .iter()
            .map(|f| f.reduce_interior(0.0, |v, _| v * v, |a, b| a + b))
            .sum::<f64>()
}

/// `max (|u| + |v| + |w|) / h` (1/s): the convective rate in the CFL number `Δt · rate`.
pub fn convective_rate(vel: &[Field; 3], grid: &Grid) -> f64 {
    let [u, v, w] = [&vel[0], &vel[1], &vel[2]];
    let n = grid.n;
    (0..n[2])
        .into_par_iter()
        .map(|k| {
            let mut m = 0.0f64;
            for j in 0..n[1] {
                let row = u.idx(0, j as isize, k as isize);
                for o in row..row + n[0] {
                    m = m.max(u.data()[o].abs() + v.data()[o].abs() + w.data()[o].abs());
                }
            }
            m
        })
        .reduce(|| 0.0, f64::max)
        / grid.h
}
