//! Stencils of the regularised delta kernel on the staggered grid: which nodes a point
//! at x reaches for a field at a given location and with what weights (wrapped on periodic
//! axes, renormalised near bounded faces), the interpolation and spreading operators built
//! on them, and the per-body cached stencils the forcing uses.

use super::kernel::Kernel;
use crate::field::Field;
use crate::grid::{Grid, Location};

/// One marker's stencils for every field, kept in the kernel's tensor-product form: per
/// axis the 1-D stencil of the cell-centre location and of the face location (node
/// indices with the ghost shift and the periodic wrap applied, and weights, padded to
/// four). Velocity component c takes the face stencil along axis c and the centre ones
/// on the other axes; the temperature takes the centre ones. 240 bytes for all four
/// fields instead of 27 node offsets and weights (432 bytes) per field.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct MarkerStencil {
    /// `[axis][0 centre, 1 face][node]`.
    index: [[[u16; 4]; 2]; 3],
    weights: [[[f64; 4]; 2]; 3],
}

/// Field index of the temperature in [`Stencils`] (0–2 are the velocity components).
pub(crate) const TEMPERATURE: usize = 3;

impl MarkerStencil {
    /// Which of the two locations field `field` sits at along `axis`.
    #[inline(always)]
    fn location(field: usize, axis: usize) -> usize {
        usize::from(field == axis)
    }

    /// Σ w_x w_y w_z u over the nodes, `width` nodes per axis (constants where the kernel
    /// and the dimension are known, so that the loops unroll).
    #[inline(always)]
    fn interpolate(
        &self,
        width: [usize; 3],
        stride: [usize; 3],
        field: usize,
        data: &[f64],
    ) -> f64 {
        let l = [0, 1, 2].map(|a| Self::location(field, a));
        let (index, weights) = (&self.index, &self.weights);
        let mut sum = 0.0;
        for c in 0..width[2] {
            let mut plane = 0.0;
            for b in 0..width[1] {
                let base =
                    index[1][l[1]][b] as usize * stride[1] + index[2][l[2]][c] as usize * stride[2];
                let mut line = 0.0;
                for a in 0..width[0] {
                    line += weights[0][l[0]][a] * data[base + index[0][l[0]][a] as usize];
                }
                plane += weights[1][l[1]][b] * line;
            }
            sum += weights[2][l[2]][c] * plane;
        }
        sum
    }

    /// Per velocity component, Σ_n w(n) w'(n) over the nodes this stencil and `other`
    /// share: the product over the axes of the 1-D weights' overlaps (nodes matched by
    /// stored index, so periodic wraps count), `width` nodes per axis.
    pub(crate) fn overlap(&self, other: &MarkerStencil, width: [usize; 3]) -> [f64; 3] {
        let mut axis = [[0.0; 2]; 3];
        for a in 0..3 {
            for l in 0..2 {
                let (i, w) = (&self.index[a][l], &self.weights[a][l]);
                let (j, v) = (&other.index[a][l], &other.weights[a][l]);
                for p in 0..width[a] {
                    for q in 0..width[a] {
                        if i[p] == j[q] {
                            axis[a][l] += w[p] * v[q];
                        }
                    }
                }
            }
            if axis[a] == [0.0; 2] {
                return [0.0; 3];
            }
        }
        [0, 1, 2].map(|c| (0..3).map(|a| axis[a][Self::location(c, a)]).product())
    }

    /// u += amount · w_x w_y w_z at the nodes.
    #[inline(always)]
    fn spread(
        &self,
        width: [usize; 3],
        stride: [usize; 3],
        field: usize,
        data: &mut [f64],
        amount: f64,
    ) {
        let l = [0, 1, 2].map(|a| Self::location(field, a));
        let (index, weights) = (&self.index, &self.weights);
        for c in 0..width[2] {
            for b in 0..width[1] {
                let base =
                    index[1][l[1]][b] as usize * stride[1] + index[2][l[2]][c] as usize * stride[2];
                let scale = amount * weights[1][l[1]][b] * weights[2][l[2]][c];
                for a in 0..width[0] {
                    data[base + index[0][l[0]][a] as usize] += scale * weights[0][l[0]][a];
                }
            }
        }
    }
}

/// Cached stencils of one body, for every field.
#[derive(Clone, Debug, Default)]
pub(crate) struct Stencils {
    /// Nodes per axis: the kernel width, 1 on a flat (2-D) axis.
    pub(crate) width: [usize; 3],
    /// Storage strides of the fields (1, row, plane).
    pub(crate) stride: [usize; 3],
    /// One per marker (all-zero weights for an inactive marker).
    pub(crate) markers: Vec<MarkerStencil>,
}

impl Stencils {
    /// Empty stencils for fields on `grid` with `kernel`.
    pub(crate) fn reset(&mut self, grid: &Grid, kernel: Kernel) {
        let ext = grid.n.map(|n| n + 2 * grid.ghost);
        self.width = [0, 1, 2].map(|a| if grid.n[a] == 1 { 1 } else { kernel.width() });
        self.stride = [1, ext[0], ext[0] * ext[1]];
        self.markers.clear();
    }

    /// Kernel-weighted value of field `field` (0–2 velocity components, [`TEMPERATURE`])
    /// stored in `data` at marker `marker`.
    pub(crate) fn interpolate(&self, field: usize, data: &[f64], marker: usize) -> f64 {
        let m = &self.markers[marker];
        match self.width {
            [3, 3, 3] => m.interpolate([3; 3], self.stride, field, data),
            [4, 4, 4] => m.interpolate([4; 3], self.stride, field, data),
            width => m.interpolate(width, self.stride, field, data),
        }
    }

    /// Add `amount` times the kernel weights of marker `marker` to field `field`.
    pub(crate) fn spread(&self, field: usize, data: &mut [f64], marker: usize, amount: f64) {
        let m = &self.markers[marker];
        match self.width {
            [3, 3, 3] => m.spread([3; 3], self.stride, field, data, amount),
            [4, 4, 4] => m.spread([4; 3], self.stride, field, data, amount),
            width => m.spread(width, self.stride, field, data, amount),
        }
    }
}

/// The stencil of a point for a field at `location`: first node index and weights per
/// axis. On a periodic axis indices wrap. On a bounded axis the nodes that are not
/// unknowns of the field (beyond the boundary, or on a boundary face where the normal
/// component is prescribed) get zero weight and the remaining 1-D weights are rescaled to
/// sum to one: the renormalised near-wall kernel, which keeps the partition of unity
/// (interpolation of a constant and the total spread force are exact) and, because
/// interpolation and spreading share the weights, their adjointness; the first moment is
/// only approximate within 1.5 cells of the boundary. `None` if no node remains or the
/// window leaves the ghost layers.
pub(crate) fn stencil(
    grid: &Grid,
    kernel: Kernel,
    location: Location,
    x: [f64; 3],
    periodic: [bool; 3],
) -> Option<[(isize, [f64; 4]); 3]> {
    let mut out = [(0isize, [0.0; 4]); 3];
    for (a, axis) in out.iter_mut().enumerate() {
        let normal = matches!(location, Location::Face(f) if f.index() == a);
        *axis = axis_stencil(grid, kernel, a, normal, x[a], periodic[a])?;
    }
    Some(out)
}

/// The 1-D part of [`stencil`] along axis `a` at coordinate `x` (m), for a field on the
/// faces normal to `a` (`normal`) or at the cell centres along it.
fn axis_stencil(
    grid: &Grid,
    kernel: Kernel,
    a: usize,
    normal: bool,
    x: f64,
    periodic: bool,
) -> Option<(isize, [f64; 4])> {
    if grid.n[a] == 1 {
        // A flat (2-D) direction: all weight on the single layer.
        return Some((0, [1.0, 0.0, 0.0, 0.0]));
    }
    let offset = if normal { 1.0 } else { 0.5 };
    let s = grid.cell_coordinate(a, x) - offset;
    let (first, mut w) = kernel.stencil(s);
    if !periodic {
        let g = grid.ghost as isize;
        if first < -g || first + kernel.width() as isize > grid.n[a] as isize + g {
            return None;
        }
        // Unknowns: faces 0 ..= n − 2 of the normal component, cells 0 ..= n − 1.
        let last = grid.n[a] as isize - if normal { 2 } else { 1 };
        for (k, wk) in w.iter_mut().enumerate() {
            if !(0..=last).contains(&(first + k as isize)) {
                *wk = 0.0;
            }
        }
        let total: f64 = w.iter().sum();
        if !(total > 1e-3) {
            return None;
        }
        w.iter_mut().for_each(|wk| *wk /= total);
    }
    Some((first, w))
}

/// The index of a (possibly wrapped) stencil node.
fn wrap(i: isize, n: usize, periodic: bool) -> isize {
    if periodic {
        i.rem_euclid(n as isize)
    } else {
        i
    }
}

/// Visit the stencil nodes of the point `x`: `f(i, j, k, weight)`.
pub(crate) fn for_each_node(
    grid: &Grid,
    kernel: Kernel,
    location: Location,
    x: [f64; 3],
    periodic: [bool; 3],
    mut f: impl FnMut(isize, isize, isize, f64),
) -> Option<()> {
    let st = stencil(grid, kernel, location, x, periodic)?;
    let w = [0, 1, 2].map(|a| if grid.n[a] == 1 { 1 } else { kernel.width() });
    for c in 0..w[2] {
        let k = wrap(st[2].0 + c as isize, grid.n[2], periodic[2]);
        for b in 0..w[1] {
            let j = wrap(st[1].0 + b as isize, grid.n[1], periodic[1]);
            let wjk = st[1].1[b] * st[2].1[c];
            for a in 0..w[0] {
                f(
                    wrap(st[0].0 + a as isize, grid.n[0], periodic[0]),
                    j,
                    k,
                    st[0].1[a] * wjk,
                );
            }
        }
    }
    Some(())
}

/// The cached stencils of the point `x` for every field, and whether a node of non-zero
/// 1-D weight lies in a boundary layer (conservative: the 3-D weight may still vanish);
/// `None` where [`stencil`] has none for some field. Stencils are rebuilt for every
/// moving body at every stage.
pub(crate) fn marker_stencil(
    grid: &Grid,
    kernel: Kernel,
    x: [f64; 3],
    periodic: [bool; 3],
) -> Option<(MarkerStencil, bool)> {
    let g = grid.ghost as isize;
    let mut out = MarkerStencil::default();
    let mut near = false;
    for a in 0..3 {
        // Index 0 the cell-centre location along a, 1 the face location normal to a.
        for l in 0..2 {
            let (first, w) = axis_stencil(grid, kernel, a, l == 1, x[a], periodic[a])?;
            let width = if grid.n[a] == 1 { 1 } else { kernel.width() };
            for q in 0..width {
                let i = wrap(first + q as isize, grid.n[a], periodic[a]);
                out.index[a][l][q] = (i + g) as u16;
                out.weights[a][l][q] = w[q];
                near |= w[q] != 0.0 && grid.n[a] > 1 && (i < g || i >= grid.n[a] as isize - g);
            }
        }
    }
    Some((out, near))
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
    let mut sum = 0.0;
    for_each_node(grid, kernel, location, x, periodic, |i, j, k, w| {
        sum += w * field.at(i, j, k)
    })?;
    Some(sum)
}

/// Spread a point quantity: `field += value · ΔV / h³ · δ_h(x − x_ijk)` — the adjoint of
/// [`interpolate`] in the inner products Σ_l ΔV_l (·) and Σ_ijk h³ (·).
#[allow(clippy::too_many_arguments)]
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
    let scale = value * volume / grid.h.powi(3);
    for_each_node(grid, kernel, location, x, periodic, |i, j, k, w| {
        let o = field.idx(i, j, k);
        field.data_mut()[o] += scale * w;
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::Axis;
    use crate::immersed::markers;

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

    /// Near a bounded face the renormalised kernel still sums to one, spreading and
    /// interpolation stay adjoint, and no weight lands on a non-unknown node.
    #[test]
    fn renormalised_kernel_near_a_wall() {
        let grid = Grid::new([10, 8, 12], 0.1)
            .unwrap()
            .with_ghost_layers(3)
            .unwrap();
        let periodic = [true, true, false];
        for kernel in [Kernel::Roma3, Kernel::Peskin4] {
            for location in [
                Location::Centre,
                Location::Face(Axis::X),
                Location::Face(Axis::Z),
            ] {
                for z in [0.01, 0.04, 0.07, 0.12, 1.13, 1.19] {
                    let x = [0.43, 0.37, z];
                    let mut sum = 0.0;
                    for_each_node(&grid, kernel, location, x, periodic, |_, _, k, w| {
                        sum += w;
                        let last = if location == Location::Face(Axis::Z) {
                            10
                        } else {
                            11
                        };
                        assert!(
                            w == 0.0 || (0..=last).contains(&k),
                            "{kernel:?} {location:?} z {z}: node k = {k}"
                        );
                    })
                    .unwrap();
                    assert!(
                        (sum - 1.0).abs() < 1e-14,
                        "{kernel:?} {location:?} z {z}: {sum}"
                    );
                    let mut u = Field::zeros(&grid);
                    u.set_interior(|i, j, k| (i + 2 * j + 3 * k) as f64 * 0.1 - 1.0);
                    let mut spread_field = Field::zeros(&grid);
                    spread(
                        &grid,
                        kernel,
                        &mut spread_field,
                        location,
                        x,
                        1.3,
                        0.002,
                        periodic,
                    )
                    .unwrap();
                    let lhs = interpolate(&grid, kernel, &u, location, x, periodic).unwrap()
                        * 1.3
                        * 0.002;
                    let rhs = u.reduce_interior(
                        0.0,
                        |v, [i, j, k]| v * spread_field.at(i as isize, j as isize, k as isize),
                        |a, b| a + b,
                    ) * grid.h.powi(3);
                    assert!(
                        (lhs - rhs).abs() < 1e-14,
                        "{kernel:?} {location:?} z {z}: {lhs} vs {rhs}"
                    );
                }
            }
        }
    }

    /// The cached tensor-product stencils the forcing uses interpolate and spread what the
    /// node-by-node operators do, to round-off, for every field: wrapped across periodic
    /// faces, renormalised at a wall, on a flat axis, for both kernels.
    #[test]
    fn cached_stencils_match_the_node_by_node_operators() {
        let locations = [
            Location::Face(Axis::X),
            Location::Face(Axis::Y),
            Location::Face(Axis::Z),
            Location::Centre,
        ];
        for (n, periodic) in [
            ([12, 10, 8], [true; 3]),
            ([10, 8, 12], [true, true, false]),
            ([10, 8, 1], [true, true, true]),
        ] {
            let grid = Grid::new(n, 0.1).unwrap().with_ghost_layers(3).unwrap();
            for kernel in [Kernel::Roma3, Kernel::Peskin4] {
                let mut u = Field::zeros(&grid);
                u.set_interior(|i, j, k| ((i * 7 + j * 3 + k * 5) % 11) as f64 - 4.0);
                for x in [[0.01, 0.97, 0.02], [0.43, 0.37, 0.04], [0.6, 0.5, 0.05]] {
                    let mut cached = Stencils::default();
                    cached.reset(&grid, kernel);
                    cached.markers.push(
                        marker_stencil(&grid, kernel, x, periodic)
                            .expect("inside")
                            .0,
                    );
                    for (field, &location) in locations.iter().enumerate() {
                        let direct = interpolate(&grid, kernel, &u, location, x, periodic).unwrap();
                        let value = cached.interpolate(field, u.data(), 0);
                        assert!(
                            (value - direct).abs() < 1e-13,
                            "{kernel:?} {location:?} {x:?}: {value} vs {direct}"
                        );
                        let (mut a, mut b) = (Field::zeros(&grid), Field::zeros(&grid));
                        cached.spread(field, a.data_mut(), 0, 0.7);
                        spread(
                            &grid,
                            kernel,
                            &mut b,
                            location,
                            x,
                            0.7,
                            grid.h.powi(3),
                            periodic,
                        )
                        .unwrap();
                        let worst = a
                            .data()
                            .iter()
                            .zip(b.data())
                            .map(|(p, q)| (p - q).abs())
                            .fold(0.0, f64::max);
                        assert!(worst < 1e-15, "{kernel:?} {location:?} {x:?}: {worst}");
                    }
                }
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
