//! Direct-forcing immersed boundaries (Uhlmann 2005; Breugem 2012): regularised delta
//! kernels, Lagrangian markers, and the interpolation and spreading operators between the
//! staggered grid and the markers.
//!
//! This module provides the building blocks; the forcing loop inside the RK3 stage, the
//! bodies' kinematics and the force decomposition are the next step (issue 3).

pub mod kernel;
pub mod markers;

use crate::field::Field;
use crate::grid::{Grid, Location};
use kernel::Kernel;

/// The stencil of a point for a field at `location`: first node index and weights per
/// axis. On a periodic axis indices wrap; elsewhere the stencil must stay within the
/// field's ghost layers (`None` otherwise).
fn stencil(
    grid: &Grid,
    kernel: Kernel,
    location: Location,
    x: [f64; 3],
    periodic: [bool; 3],
) -> Option<[(isize, [f64; 4]); 3]> {
    let mut out = [(0isize, [0.0; 4]); 3];
    for a in 0..3 {
        if grid.n[a] == 1 {
            // A flat (2-D) direction: all weight on the single layer.
            out[a] = (0, [1.0, 0.0, 0.0, 0.0]);
            continue;
        }
        let offset = match location {
            Location::Face(f) if f.index() == a => 1.0,
            _ => 0.5,
        };
        let s = (x[a] - grid.origin[a]) / grid.h - offset;
        let (first, w) = kernel.stencil(s);
        if !periodic[a] {
            let g = grid.ghost as isize;
            if first < -g || first + kernel.width() as isize > grid.n[a] as isize + g {
                return None;
            }
        }
        out[a] = (first, w);
    }
    Some(out)
}

/// The index of a (possibly wrapped) stencil node.
fn wrap(i: isize, n: usize, periodic: bool) -> isize {
    if periodic {
        i.rem_euclid(n as isize)
    } else {
        i
    }
}

/// Kernel-weighted value of `field` (at `location`) at the point `x` (m).
pub fn interpolate(
    grid: &Grid,
    kernel: Kernel,
    field: &Field,
    location: Location,
    x: [f64; 3],
    periodic: [bool; 3],
) -> Option<f64> {
    let st = stencil(grid, kernel, location, x, periodic)?;
    let w = [0, 1, 2].map(|a| if grid.n[a] == 1 { 1 } else { kernel.width() });
    let mut sum = 0.0;
    for c in 0..w[2] {
        let k = wrap(st[2].0 + c as isize, grid.n[2], periodic[2]);
        for b in 0..w[1] {
            let j = wrap(st[1].0 + b as isize, grid.n[1], periodic[1]);
            let wjk = st[1].1[b] * st[2].1[c];
            for a in 0..w[0] {
                let i = wrap(st[0].0 + a as isize, grid.n[0], periodic[0]);
                sum += st[0].1[a] * wjk * field.at(i, j, k);
            }
        }
    }
    Some(sum)
}

/// Spread a point quantity: `field += value · ΔV / h³ · δ_h(x − x_ijk)` — the adjoint of
/// [`interpolate`] in the inner products Σ_l ΔV_l (·) and Σ_ijk h³ (·).
pub fn spread(
    grid: &Grid,
    kernel: Kernel,
    field: &mut Field,
    location: Location,
    x: [f64; 3],
    value: f64,
    volume: f64,
    periodic: [bool; 3],
) -> Option<()> {
    let st = stencil(grid, kernel, location, x, periodic)?;
    let w = [0, 1, 2].map(|a| if grid.n[a] == 1 { 1 } else { kernel.width() });
    let cell = grid.h.powi(3);
    let scale = value * volume / cell;
    for c in 0..w[2] {
        let k = wrap(st[2].0 + c as isize, grid.n[2], periodic[2]);
        for b in 0..w[1] {
            let j = wrap(st[1].0 + b as isize, grid.n[1], periodic[1]);
            let wjk = st[1].1[b] * st[2].1[c];
            for a in 0..w[0] {
                let i = wrap(st[0].0 + a as isize, grid.n[0], periodic[0]);
                let o = field.idx(i, j, k);
                field.data_mut()[o] += scale * st[0].1[a] * wjk;
            }
        }
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Axis;

    /// ⟨I u, F⟩ = ⟨u, S F⟩ to round-off, for markers straddling the periodic boundary, on
    /// every staggered component and for both kernels; constants and linear fields are
    /// interpolated exactly.
    #[test]
    fn interpolation_and_spreading_are_adjoint_and_exact_for_linear_fields() {
        let grid = Grid::new([12, 10, 8], 0.1)
            .unwrap()
            .with_ghost_layers(3)
            .unwrap();
        let periodic = [true; 3];
        let markers = markers::sphere(0.35, grid.h, 0.3);
        // Centre near a corner: the stencils wrap across three periodic faces.
        let centre = [0.05, 0.97, 0.02];
        for kernel in [Kernel::Roma3, Kernel::Peskin4] {
            for location in [
                Location::Centre,
                Location::Face(Axis::X),
                Location::Face(Axis::Y),
                Location::Face(Axis::Z),
            ] {
                let mut u = Field::zeros(&grid);
                u.set_interior(|i, j, k| ((i * 7 + j * 3 + k * 5) % 11) as f64 - 4.0);
                let mut spread_field = Field::zeros(&grid);
                let mut lhs = 0.0;
                for (l, o) in markers.offsets.iter().enumerate() {
                    let x = [centre[0] + o[0], centre[1] + o[1], centre[2] + o[2]];
                    let f = (l % 5) as f64 - 1.7;
                    lhs += interpolate(&grid, kernel, &u, location, x, periodic).unwrap()
                        * f
                        * markers.volume;
                    spread(
                        &grid,
                        kernel,
                        &mut spread_field,
                        location,
                        x,
                        f,
                        markers.volume,
                        periodic,
                    )
                    .unwrap();
                }
                let rhs = u.reduce_interior(
                    0.0,
                    |v, [i, j, k]| v * spread_field.at(i as isize, j as isize, k as isize),
                    |a, b| a + b,
                ) * grid.h.powi(3);
                assert!(
                    (lhs - rhs).abs() < 1e-12 * lhs.abs().max(1.0),
                    "{kernel:?} {location:?}: {lhs} vs {rhs}"
                );
                // Exact for a linear field (away from the periodic seam).
                let mut lin = Field::zeros(&grid);
                lin.set_interior(|i, j, k| {
                    let x = grid.position(location, i, j, k);
                    2.0 + 3.0 * x[0] - x[1] + 0.5 * x[2]
                });
                let x = [0.6, 0.5, 0.4];
                let v = interpolate(&grid, kernel, &lin, location, x, periodic).unwrap();
                assert!(
                    (v - (2.0 + 1.8 - 0.5 + 0.2)).abs() < 1e-12,
                    "{kernel:?} {location:?}: {v}"
                );
            }
        }
    }

    /// Spreading a unit force conserves its integral (partition of unity).
    #[test]
    fn spreading_conserves_the_total() {
        let grid = Grid::new([10, 10, 10], 0.2).unwrap();
        let mut f = Field::zeros(&grid);
        spread(
            &grid,
            Kernel::Roma3,
            &mut f,
            Location::Face(Axis::X),
            [0.03, 1.13, 1.97],
            2.5,
            0.01,
            [true; 3],
        )
        .unwrap();
        assert!((f.sum() * grid.h.powi(3) - 2.5 * 0.01).abs() < 1e-15);
        // Off a bounded axis beyond the ghost layers: refused, not clipped.
        assert!(spread(
            &grid,
            Kernel::Peskin4,
            &mut f,
            Location::Centre,
            [-0.5, 1.0, 1.0],
            1.0,
            1.0,
            [false, true, true]
        )
        .is_none());
    }
}
