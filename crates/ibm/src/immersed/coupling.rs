//! The marker coupling A = I S: what interpolating at marker l the force spread from
//! marker m gives, for every pair of markers whose stencils share a node.
//!
//! A multi-direct forcing pass interpolates u*, sets F = (U − I u*)/Δt and adds the
//! spread Δt S F to u*; since I and S are linear, the next pass's interpolation is
//! I u* + Δt A F without touching the grid. When every body's stencils stay put (fixed
//! and spinning bodies, held free bodies), the correction passes therefore run here, in
//! marker space, and the sum of the passes' forces is spread once per forcing: one
//! interpolation and one spreading per forcing instead of 1 + `corrections` of each (the
//! result equals the grid passes' to round-off: the test
//! `marker_space_corrections_equal_grid_passes`). Memory: 28 bytes per coupling, about
//! 36 per marker of a 3-point kernel (1 kB per marker).
//!
//! With the kernel's tensor-product stencils, A_lm = Π_a Σ_i w_l^a(i) w_m^a(i) (the 1-D
//! weights summed over the nodes the two stencils share along each axis), times the
//! spreading factor ΔV_m / h³.

use rayon::prelude::*;

use super::markers::MarkerSet;
use super::stencil::Stencils;
use crate::body::Body;
use crate::grid::Grid;

/// The coupling matrix in compressed rows (one row per marker, bodies in order), the three
/// velocity components' couplings side by side.
#[derive(Clone, Debug, Default)]
pub(crate) struct MarkerCoupling {
    /// Global index of each body's first marker.
    first: Vec<usize>,
    /// Row r's entries are `row_start[r] .. row_start[r + 1]`.
    row_start: Vec<usize>,
    /// Global marker index of each entry.
    columns: Vec<u32>,
    /// Per entry and component, A_lm = Σ_n w_l(n) w_m(n) ΔV_m / h³ (dimensionless).
    weights: Vec<[f64; 3]>,
    /// The forces of the current pass in global marker order (scratch).
    forces: Vec<[f64; 3]>,
    /// Per body and marker, the forces summed over the passes of the current forcing
    /// (m/s²): what is spread.
    pub(crate) total: Vec<Vec<[f64; 3]>>,
}

impl MarkerCoupling {
    /// The coupling of every pair of markers of `bodies` (with `markers` and their cached
    /// `stencils`, at their current centres) on `grid`, in parallel over rows.
    pub(crate) fn build(
        grid: &Grid,
        periodic: [bool; 3],
        bodies: &[Body],
        markers: &[MarkerSet],
        stencils: &[Stencils],
        cell_volume: f64,
    ) -> Self {
        let mut first = Vec::with_capacity(bodies.len());
        let mut owner = Vec::new();
        for (b, set) in markers.iter().enumerate() {
            first.push(owner.len());
            owner.extend((0..set.offsets.len() as u32).map(|m| (b as u32, m)));
        }
        let Some(width) = stencils.first().map(|s| s.width) else {
            return Self::default();
        };
        let bins = Bins::new(grid, periodic, width, bodies, markers, &owner);
        let rows: Vec<Vec<(u32, [f64; 3])>> = owner
            .par_iter()
            .with_min_len(64)
            .map(|&(b, m)| {
                let stencil = &stencils[b as usize].markers[m as usize];
                let mut row = Vec::new();
                let l = first[b as usize] + m as usize;
                bins.for_each_neighbour(bins.bin_of[l], |j| {
                    if !bins.may_share_nodes(l, j as usize) {
                        return;
                    }
                    let (c, k) = owner[j as usize];
                    let other = &stencils[c as usize].markers[k as usize];
                    let a = stencil.overlap(other, width);
                    if a.iter().any(|&w| w != 0.0) {
                        let scale = markers[c as usize].volume / cell_volume;
                        row.push((j, a.map(|w| w * scale)));
                    }
                });
                row.sort_unstable_by_key(|e| e.0);
                row
            })
            .collect();
        let mut row_start = Vec::with_capacity(rows.len() + 1);
        row_start.push(0);
        let entries: usize = rows.iter().map(Vec::len).sum();
        let (mut columns, mut weights) = (Vec::with_capacity(entries), Vec::with_capacity(entries));
        for row in rows {
            for (j, w) in row {
                columns.push(j);
                weights.push(w);
            }
            row_start.push(columns.len());
        }
        MarkerCoupling {
            first,
            row_start,
            columns,
            weights,
            forces: Vec::with_capacity(owner.len()),
            total: markers
                .iter()
                .map(|s| vec![[0.0; 3]; s.offsets.len()])
                .collect(),
        }
    }

    /// Stored couplings (a measure of the memory and of the work of [`Self::apply`]).
    pub(crate) fn entries(&self) -> usize {
        self.columns.len()
    }

    /// The interpolated velocities after spreading `forces` (per body and marker, m/s²)
    /// over `stage_dt` (s): `velocity += stage_dt A forces`, in parallel over markers.
    pub(crate) fn apply(
        &mut self,
        forces: &[Vec<[f64; 3]>],
        stage_dt: f64,
        velocity: &mut [Vec<[f64; 3]>],
    ) {
        self.forces.clear();
        for f in forces {
            self.forces.extend_from_slice(f);
        }
        let (first, row_start) = (&self.first, &self.row_start);
        let (columns, weights, flat) = (&self.columns, &self.weights, &self.forces);
        velocity.par_iter_mut().enumerate().for_each(|(b, v)| {
            v.par_iter_mut()
                .enumerate()
                .with_min_len(64)
                .for_each(|(m, u)| {
                    let r = first[b] + m;
                    let mut sum = [0.0; 3];
                    for e in row_start[r]..row_start[r + 1] {
                        let (w, f) = (weights[e], flat[columns[e] as usize]);
                        for c in 0..3 {
                            sum[c] += w[c] * f[c];
                        }
                    }
                    for c in 0..3 {
                        u[c] += stage_dt * sum[c];
                    }
                });
        });
    }

    /// Start a forcing: no force summed yet.
    pub(crate) fn clear_total(&mut self) {
        self.total.iter_mut().for_each(|t| t.fill([0.0; 3]));
    }

    /// Add a pass's `forces` to the forcing's total.
    pub(crate) fn add_to_total(&mut self, forces: &[Vec<[f64; 3]>]) {
        for (t, f) in self.total.iter_mut().zip(forces) {
            for (t, f) in t.iter_mut().zip(f) {
                for c in 0..3 {
                    t[c] += f[c];
                }
            }
        }
    }
}

/// Markers binned by position in boxes at least one stencil span wide, so that markers
/// whose stencils can share a node lie in the same or adjacent boxes (wrapped on periodic
/// axes). (`dem::neighbour::NeighbourList` is the project's other cell list; its entries
/// carry a contact history each, about 70 bytes, and a sphere cut-off that covers the
/// per-axis reach would keep several times the candidates: these boxes hold only marker
/// indices.)
struct Bins {
    count: [usize; 3],
    periodic: [bool; 3],
    /// Per marker (global order), its position (wrapped into the box on periodic axes).
    positions: Vec<[f64; 3]>,
    /// The box's lengths on periodic axes (∞ on the others: no image).
    period: [f64; 3],
    /// Per axis, the distance beyond which two stencils share no node (m).
    reach: [f64; 3],
    /// Per marker (global order), its box.
    bin_of: Vec<usize>,
    /// Markers of box k: `members[start[k] .. start[k + 1]]`.
    start: Vec<usize>,
    members: Vec<u32>,
}

impl Bins {
    fn new(
        grid: &Grid,
        periodic: [bool; 3],
        width: [usize; 3],
        bodies: &[Body],
        markers: &[MarkerSet],
        owner: &[(u32, u32)],
    ) -> Self {
        let lengths = grid.lengths();
        let position = |&(b, m): &(u32, u32)| {
            let (body, o) = (&bodies[b as usize], markers[b as usize].offsets[m as usize]);
            [0, 1, 2].map(|a| {
                let x = body.centre[a] + o[a];
                if periodic[a] && grid.n[a] > 1 {
                    grid.origin[a] + (x - grid.origin[a]).rem_euclid(lengths[a])
                } else {
                    x
                }
            })
        };
        let positions: Vec<[f64; 3]> = owner.iter().map(position).collect();
        // A node of a stencil lies within width/2 cells of its point, so two stencils
        // share one only if their points are within `width` cells: a box of width + 1
        // cells leaves a margin for round-off.
        let mut low = [0.0; 3];
        let mut size = [1.0; 3];
        let mut count = [1; 3];
        for a in (0..3).filter(|&a| grid.n[a] > 1) {
            let span = (width[a] + 1) as f64 * grid.h;
            let (lo, extent) = if periodic[a] {
                (grid.origin[a], lengths[a])
            } else {
                let lo = positions.iter().map(|x| x[a]).fold(f64::INFINITY, f64::min);
                let hi = positions
                    .iter()
                    .map(|x| x[a])
                    .fold(f64::NEG_INFINITY, f64::max);
                (lo, hi - lo)
            };
            // Boxes wider than the span are only slower to search: at most about twice
            // the cube root of the markers per axis, so that a large periodic box with few
            // bodies does not get a huge empty box grid.
            let limit = 2 * (positions.len() as f64).cbrt().ceil() as usize + 1;
            count[a] = ((extent / span).floor() as usize).clamp(1, limit);
            low[a] = lo;
            size[a] = extent / count[a] as f64;
        }
        let bin_of: Vec<usize> = positions
            .iter()
            .map(|x| {
                let i = [0, 1, 2].map(|a| {
                    let k = ((x[a] - low[a]) / size[a]).floor().max(0.0) as usize;
                    k.min(count[a] - 1)
                });
                i[0] + count[0] * (i[1] + count[1] * i[2])
            })
            .collect();
        let boxes = count.iter().product::<usize>();
        let mut start = vec![0; boxes + 1];
        for &k in &bin_of {
            start[k + 1] += 1;
        }
        for k in 0..boxes {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut members = vec![0; bin_of.len()];
        for (j, &k) in bin_of.iter().enumerate() {
            members[fill[k]] = j as u32;
            fill[k] += 1;
        }
        let period = [0, 1, 2].map(|a| {
            if periodic[a] {
                lengths[a]
            } else {
                f64::INFINITY
            }
        });
        let reach = [0, 1, 2].map(|a| {
            if grid.n[a] > 1 {
                (width[a] as f64 + 0.5) * grid.h
            } else {
                f64::INFINITY
            }
        });
        Bins {
            count,
            periodic,
            positions,
            period,
            reach,
            bin_of,
            start,
            members,
        }
    }

    /// Whether markers `l` and `m` are close enough (the minimum image on periodic axes)
    /// for their stencils to share a node: a cheap test before the exact overlap.
    fn may_share_nodes(&self, l: usize, m: usize) -> bool {
        let (x, y) = (self.positions[l], self.positions[m]);
        (0..3).all(|a| {
            let d = (x[a] - y[a]).abs();
            d.min(self.period[a] - d) < self.reach[a]
        })
    }

    /// Call `f` with every marker in box `bin` and the boxes next to it (each once).
    fn for_each_neighbour(&self, bin: usize, mut f: impl FnMut(u32)) {
        let [nx, ny, _] = self.count;
        let at = [bin % nx, (bin / nx) % ny, bin / (nx * ny)];
        // Per axis the distinct neighbouring box indices (fewer than three on a short
        // periodic axis).
        let near = |a: usize| {
            let n = self.count[a] as isize;
            let mut out = [usize::MAX; 3];
            let mut len = 0;
            for d in -1..=1isize {
                let k = at[a] as isize + d;
                let k = if self.periodic[a] {
                    k.rem_euclid(n)
                } else if (0..n).contains(&k) {
                    k
                } else {
                    continue;
                } as usize;
                if !out[..len].contains(&k) {
                    out[len] = k;
                    len += 1;
                }
            }
            (out, len)
        };
        let ((x, lx), (y, ly), (z, lz)) = (near(0), near(1), near(2));
        for &k in &z[..lz] {
            for &j in &y[..ly] {
                for &i in &x[..lx] {
                    let b = i + nx * (j + ny * k);
                    for &m in &self.members[self.start[b]..self.start[b + 1]] {
                        f(m);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::kernel::Kernel;
    use super::super::{BodyLoads, ForcingParams, ImmersedBoundaries};
    use crate::bc::{BoundaryConditions, VelocityBc};
    use crate::body::{Body, Shape};
    use crate::field::Field;
    use crate::grid::{Axis, Grid};

    /// One stage's forcing of a smooth u* (`components` of it) from `bodies`, correction
    /// passes in marker space (`on`) or on the grid: the forced field, the step's loads,
    /// the last pass's slip and whether a coupling was built.
    fn force_once(
        grid: &Grid,
        bcs: &BoundaryConditions,
        bodies: &[Body],
        params: ForcingParams,
        corrections: usize,
        components: usize,
    ) -> ([Field; 3], Vec<BodyLoads>, f64, bool) {
        let mut ib = ImmersedBoundaries::new(grid, bodies.to_vec(), params).unwrap();
        ib.attach(grid, bcs).unwrap();
        let mut star = [0, 1, 2].map(|c| {
            let mut u = Field::zeros(grid);
            u.set_interior(|i, j, k| {
                let (x, y, z) = (i as f64, j as f64, k as f64);
                (0.31 * x + 0.17 * y * (c + 1) as f64).sin() + 0.4 * (0.23 * z - 0.11 * x).cos()
            });
            u
        });
        ib.force_stage(&mut star, components, 0.01, 1.0, 1000.0, corrections)
            .unwrap();
        let built = ib.marker_couplings().is_some();
        (star, ib.accumulating.clone(), ib.max_slip, built)
    }

    /// The correction passes in marker space give the grid passes' forcing to round-off
    /// (the two differ only in the order of summation: 1e-12 on a field of order 1, and
    /// relative on the loads and the slip): two spinning spheres whose stencils overlap (a
    /// gap of h/2), a smaller one (other marker volumes) wrapping across two periodic
    /// faces; with no-slip walls close to the first two (the renormalised kernel) and
    /// without; both kernels; 2 and 4 corrections (the explicit and Crank–Nicolson
    /// defaults); and two cylinders on a 2-D grid.
    #[test]
    fn marker_space_corrections_equal_grid_passes() {
        // h = 0.1 m, ghost layers for Peskin's 4-point kernel.
        let grid_of = |n| Grid::new(n, 0.1).unwrap().with_ghost_layers(3).unwrap();
        let grid = grid_of([20, 18, 16]);
        // Radius 0.45 (D/h 9): centres 0.95 apart along x, 0.05 above the z = 0 face.
        let sphere = Shape::Sphere { radius: 0.45 };
        let bodies = [
            Body::fixed(sphere, [0.52, 0.9, 0.5]).with_angular_velocity([0.0, 0.0, 2.0]),
            Body::fixed(sphere, [1.47, 0.8, 0.5]).with_angular_velocity([1.0, 0.0, 0.0]),
            Body::fixed(Shape::Sphere { radius: 0.35 }, [0.03, 0.05, 1.05]),
        ];
        let flat = grid_of([24, 20, 1]);
        let cylinder = Shape::Cylinder { radius: 0.5 };
        let discs = [
            Body::fixed(cylinder, [0.6, 1.0, 0.05]).with_angular_velocity([0.0, 0.0, 1.0]),
            Body::fixed(cylinder, [1.75, 0.9, 0.05]),
        ];
        let cases = [
            (&grid, &bodies[..], false),
            (&grid, &bodies[..], true),
            (&flat, &discs[..], false),
        ];
        for (grid, bodies, walls) in cases {
            let components = if grid.n[2] == 1 { 2 } else { 3 };
            let mut bcs = BoundaryConditions::periodic();
            if walls {
                bcs = bcs.with_both(Axis::Z, VelocityBc::no_slip());
            }
            let case = |kernel, corrections| {
                format!(
                    "{:?} grid, walls {walls}, {kernel:?}, {corrections} corrections",
                    grid.n
                )
            };
            for kernel in [Kernel::Roma3, Kernel::Peskin4] {
                for corrections in [2, 4] {
                    let params = |on| ForcingParams {
                        kernel,
                        marker_space_corrections: on,
                        ..ForcingParams::default()
                    };
                    let run =
                        |on| force_once(grid, &bcs, bodies, params(on), corrections, components);
                    let (coupled, loads, slip, built) = run(true);
                    let (field, grid_loads, grid_slip, _) = run(false);
                    assert!(built);
                    let case = case(kernel, corrections);
                    for c in 0..3 {
                        let diff = coupled[c]
                            .data()
                            .iter()
                            .zip(field[c].data())
                            .map(|(a, b)| (a - b).abs())
                            .fold(0.0, f64::max);
                        assert!(diff < 1e-12, "{case}: component {c} differs by {diff:e}");
                    }
                    for (a, b) in loads.iter().zip(&grid_loads) {
                        let scale = b.force.iter().map(|f| f.abs()).fold(0.0, f64::max);
                        for x in 0..3 {
                            assert!(
                                (a.force[x] - b.force[x]).abs() < 1e-12 * scale
                                    && (a.torque[x] - b.torque[x]).abs() < 1e-12 * scale,
                                "{case}: loads {a:?} against {b:?}"
                            );
                        }
                    }
                    assert!((slip - grid_slip).abs() < 1e-12 * grid_slip, "{case}");
                }
            }
        }
    }

    /// A translating body's stencils move every stage: no coupling is built. A body placed
    /// elsewhere between steps drops the coupling until the next forcing; one given a new
    /// spin where it is keeps it.
    #[test]
    fn moving_stencils_force_on_the_grid() {
        let grid = Grid::new([16, 16, 16], 0.1).unwrap();
        let bcs = BoundaryConditions::periodic();
        let sphere = Shape::Sphere { radius: 0.4 };
        let moving = [Body::fixed(sphere, [0.8, 0.8, 0.8]).with_velocity([1.0, 0.0, 0.0])];
        let (.., built) = force_once(&grid, &bcs, &moving, ForcingParams::default(), 2, 3);
        assert!(!built);
        let mut ib = ImmersedBoundaries::new(
            &grid,
            vec![Body::fixed(sphere, [0.8, 0.8, 0.8])],
            ForcingParams::default(),
        )
        .unwrap();
        ib.attach(&grid, &bcs).unwrap();
        let mut star = [0, 1, 2].map(|_| Field::zeros(&grid));
        ib.force_stage(&mut star, 3, 0.01, 1.0, 1.0, 2).unwrap();
        assert!(ib.marker_couplings().is_some());
        let k = crate::body::Kinematics {
            centre: [0.7, 0.8, 0.8],
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        };
        ib.set_kinematics(0, k, 0.0).unwrap();
        assert!(ib.marker_couplings().is_none());
        ib.force_stage(&mut star, 3, 0.01, 1.0, 1.0, 2).unwrap();
        assert!(ib.marker_couplings().is_some());
        // Spun up where it is: stencils and coupling stay.
        let spun = crate::body::Kinematics {
            angular_velocity: [0.0, 3.0, 0.0],
            ..k
        };
        ib.set_kinematics(0, spun, 0.1).unwrap();
        assert!(ib.marker_couplings().is_some());
    }
}
