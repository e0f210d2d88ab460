//! Verlet neighbour lists built from cell lists, with a skin, in a box that may be
//! periodic in any direction. Lists are *full* (each pair appears in both particles'
//! lists), so that forces accumulate per particle in a fixed order: results do not
//! depend on the number of threads.

use rayon::prelude::*;

/// One entry of particle i's list, with the contact history of the directed pair (i, j).
#[derive(Clone, Copy, Debug, Default)]
pub struct Neighbour {
    pub j: u32,
    pub state: crate::system::ContactState,
}

/// Periodic box: `Some(length)` per periodic axis, domain [0, length).
pub type Periodicity = [Option<f64>; 3];

/// Minimum-image separation `a − b` of two positions wrapped into the periodic box
/// (so that |a_k − b_k| < L and one shift suffices).
#[inline(always)]
pub fn separation(a: [f64; 3], b: [f64; 3], periodic: &Periodicity) -> [f64; 3] {
    let mut d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    for k in 0..3 {
        if let Some(l) = periodic[k] {
            if d[k] > 0.5 * l {
                d[k] -= l;
            } else if d[k] < -0.5 * l {
                d[k] += l;
            }
        }
    }
    d
}

/// CSR neighbour lists.
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    pub offsets: Vec<usize>,
    pub entries: Vec<Neighbour>,
    /// Positions at the last build (to decide when to rebuild).
    pub reference: Vec<[f64; 3]>,
    pub builds: u64,
}

impl NeighbourList {
    /// Rebuild for cut-off `cutoff(i, j)` (m), keeping the history of pairs that stay.
    pub fn build(
        &mut self,
        pos: &[[f64; 3]],
        radius: &[f64],
        skin: f64,
        periodic: &Periodicity,
        extra_range: f64,
    ) {
        let n = pos.len();
        let r_max = radius.iter().cloned().fold(0.0, f64::max);
        let reach = |i: usize, j: usize| {
            radius[i] + radius[j] + skin + extra_range * (radius[i] + radius[j])
        };
        let cell = 2.0 * r_max * (1.0 + extra_range) + skin;
        // Box of the cell grid.
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in pos {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let mut dims = [1usize; 3];
        for k in 0..3 {
            if let Some(l) = periodic[k] {
                lo[k] = 0.0;
                hi[k] = l;
                dims[k] = ((l / cell).floor() as usize).max(1);
            } else {
                // Cells at least one cut-off wide (the last cell absorbs the remainder).
                dims[k] = (((hi[k] - lo[k]) / cell).floor() as usize).max(1);
            }
        }
        let brute = n < 64 || (0..3).any(|k| periodic[k].is_some() && dims[k] < 3);
        let old = (
            std::mem::take(&mut self.offsets),
            std::mem::take(&mut self.entries),
        );
        let carry = |i: usize, j: u32| -> crate::system::ContactState {
            if old.0.len() == n + 1 {
                let list = &old.1[old.0[i]..old.0[i + 1]];
                if let Ok(k) = list.binary_search_by_key(&j, |e| e.j) {
                    return list[k].state;
                }
            }
            Default::default()
        };
        let within = |i: usize, j: usize| {
            let d = separation(pos[i], pos[j], periodic);
            let r = reach(i, j);
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < r * r
        };
        let finish = |i: usize, mut js: Vec<u32>| -> Vec<Neighbour> {
            js.sort_unstable();
            js.into_iter()
                .map(|j| Neighbour {
                    j,
                    state: carry(i, j),
                })
                .collect()
        };
        let lists: Vec<Vec<Neighbour>> = if brute {
            (0..n)
                .into_par_iter()
                .map(|i| {
                    finish(
                        i,
                        (0..n as u32)
                            .filter(|&j| j as usize != i && within(i, j as usize))
                            .collect(),
                    )
                })
                .collect()
        } else {
            let cell_of = |p: [f64; 3]| -> [usize; 3] {
                let mut c = [0usize; 3];
                for k in 0..3 {
                    let w = (hi[k] - lo[k]).max(cell) / dims[k] as f64;
                    c[k] = (((p[k] - lo[k]) / w).floor().max(0.0) as usize).min(dims[k] - 1);
                }
                c
            };
            let flat = |c: [usize; 3]| c[0] + dims[0] * (c[1] + dims[1] * c[2]);
            // Counting sort of particles into cells.
            let ncell = dims[0] * dims[1] * dims[2];
            let mut start = vec![0usize; ncell + 1];
            let cells: Vec<usize> = pos.iter().map(|&p| flat(cell_of(p))).collect();
            for &c in &cells {
                start[c + 1] += 1;
            }
            for c in 0..ncell {
                start[c + 1] += start[c];
            }
            let mut fill = start.clone();
            let mut sorted = vec![0u32; n];
            for (i, &c) in cells.iter().enumerate() {
                sorted[fill[c]] = i as u32;
                fill[c] += 1;
            }
            (0..n)
                .into_par_iter()
                .map(|i| {
                    let c = cell_of(pos[i]);
                    let mut js = Vec::new();
                    for dz in -1i64..=1 {
                        for dy in -1i64..=1 {
                            for dx in -1i64..=1 {
                                let mut nc = [0usize; 3];
                                let mut valid = true;
                                for (k, d) in [dx, dy, dz].into_iter().enumerate() {
                                    let v = c[k] as i64 + d;
                                    if periodic[k].is_some() {
                                        nc[k] = v.rem_euclid(dims[k] as i64) as usize;
                                    } else if v < 0 || v >= dims[k] as i64 {
                                        valid = false;
                                    } else {
                                        nc[k] = v as usize;
                                    }
                                }
                                if !valid {
                                    continue;
                                }
                                let f = flat(nc);
                                js.extend(
                                    sorted[start[f]..start[f + 1]]
                                        .iter()
                                        .filter(|&&j| j as usize != i && within(i, j as usize)),
                                );
                            }
                        }
                    }
                    finish(i, js)
                })
                .collect()
        };
        let mut new_offsets = Vec::with_capacity(n + 1);
        let mut new_entries = Vec::with_capacity(lists.iter().map(Vec::len).sum());
        new_offsets.push(0);
        for l in lists {
            new_entries.extend(l);
            new_offsets.push(new_entries.len());
        }
        self.offsets = new_offsets;
        self.entries = new_entries;
        self.reference = pos.to_vec();
        self.builds += 1;
    }

    /// True when some particle moved more than half the skin since the last build.
    pub fn needs_rebuild(&self, pos: &[[f64; 3]], skin: f64, periodic: &Periodicity) -> bool {
        if self.reference.len() != pos.len() {
            return true;
        }
        let limit = 0.25 * skin * skin;
        pos.par_iter().zip(&self.reference).any(|(a, b)| {
            let d = separation(*a, *b, periodic);
            d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > limit
        })
    }
}
