//! Flow diagnostics: divergence, kinetic energy, stability numbers.

use crate::field::Field;
use crate::grid::{Axis, Grid, Location};
use rayon::prelude::*;

/// Largest |∇·u| (1/s) over the cells.
pub fn max_divergence(vel: &[Field; 3], grid: &Grid) -> f64 {
    let mut div = vec![0.0; grid.cells()];
    crate::ops::divergence(vel, &[0, 1, 2].map(|a| grid.metric(a)), 1.0, &mut div);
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

/// Kinetic energy per unit density, ½ Σ |u|² ΔV (m⁵/s²), over the stored faces (ΔV the
/// face's control volume).
pub fn kinetic_energy(vel: &[Field; 3], grid: &Grid) -> f64 {
    let volume = |c: usize, idx: [usize; 3]| {
        grid.control_volume(Location::Face(Axis::ALL[c]), idx.map(|i| i as isize))
    };
    0.5 * vel
        .iter()
        .enumerate()
        .map(|(c, f)| f.reduce_interior(0.0, |v, idx| v * v * volume(c, idx), |a, b| a + b))
        .sum::<f64>()
}

/// `max (|u| + |v| + |w|) / h` (1/s): the convective rate in the CFL number `Δt · rate`
/// (`h` the smallest, core, spacing: conservative on a stretched grid, whose larger outer
/// cells carry the slower far field).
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

/// Time-weighted (trapezoidal) mean of a sampled signal.
pub fn time_mean(times: &[f64], values: &[f64]) -> f64 {
    if times.len() < 2 {
        return values.first().copied().unwrap_or(0.0);
    }
    let integral: f64 = times
        .windows(2)
        .zip(values.windows(2))
        .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
        .sum();
    integral / (times[times.len() - 1] - times[0])
}

/// Times where the signal crosses zero upwards (linear interpolation between samples).
pub fn upward_crossings(times: &[f64], values: &[f64]) -> Vec<f64> {
    times
        .windows(2)
        .zip(values.windows(2))
        .filter(|(_, v)| v[0] < 0.0 && v[1] >= 0.0)
        .map(|(t, v)| t[0] + (t[1] - t[0]) * v[0] / (v[0] - v[1]))
        .collect()
}

/// Mean of a sampled signal and the half-width of its 95 % confidence interval from batch
/// means: one batch per interval between consecutive `edges` (e.g. whole periods), each
/// batch's time mean treated as an independent sample (Student t with n − 1 degrees of
/// freedom). Fewer than two batches give an infinite half-width.
pub fn batch_mean_ci95(times: &[f64], values: &[f64], edges: &[f64]) -> (f64, f64) {
    let batches: Vec<f64> = edges
        .windows(2)
        .filter_map(|e| {
            let lo = times.partition_point(|&t| t < e[0]);
            let hi = times.partition_point(|&t| t <= e[1]);
            (hi > lo + 1).then(|| time_mean(&times[lo..hi], &values[lo..hi]))
        })
        .collect();
    let n = batches.len();
    if n < 2 {
        return (time_mean(times, values), f64::INFINITY);
    }
    let mean = batches.iter().sum::<f64>() / n as f64;
    let variance = batches.iter().map(|b| (b - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    (mean, student_t_975(n - 1) * (variance / n as f64).sqrt())
}

/// Two-sided 95 % quantile of Student's t distribution with `dof` degrees of freedom.
fn student_t_975(dof: usize) -> f64 {
    const TABLE: [f64; 10] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    ];
    match dof {
        0 => f64::INFINITY,
        1..=10 => TABLE[dof - 1],
        11..=20 => 2.228 - (dof - 10) as f64 * (2.228 - 2.086) / 10.0,
        21..=30 => 2.086 - (dof - 20) as f64 * (2.086 - 2.042) / 10.0,
        _ => 1.96 + 2.6 / dof as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sampled sine: its period from the crossings, its mean and a CI that covers it.
    #[test]
    fn signal_statistics_of_a_sine() {
        let times: Vec<f64> = (0..4000).map(|i| i as f64 * 0.01).collect();
        let f = 0.2;
        let values: Vec<f64> = times
            .iter()
            .map(|t| 1.5 + 0.3 * (2.0 * std::f64::consts::PI * f * t).sin())
            .collect();
        let centred: Vec<f64> = values.iter().map(|v| v - 1.5).collect();
        let crossings = upward_crossings(&times, &centred);
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        assert!((period - 5.0).abs() < 1e-4, "{period}");
        let (mean, ci) = batch_mean_ci95(&times, &values, &crossings);
        assert!((mean - 1.5).abs() < 1e-4 && ci < 1e-3, "{mean} ± {ci}");
        assert!((time_mean(&times, &values) - 1.5).abs() < 2e-3);
        assert!(batch_mean_ci95(&times, &values, &[0.0, 39.0])
            .1
            .is_infinite());
    }
}
