//! Second-order central operators on the staggered grid. All kernels run over interior
//! k-planes in parallel and, inside a plane, over x-rows as straight loops on shifted
//! slices (so that they vectorise).
//!
//! Advection is in divergence (conservative) form with the interpolations of CaNS
//! (Costa 2018, `mom.f90`). For component c and direction d (s_c, s_d the index strides)
//!
//!   ∂(u_c u_d)/∂x_d ≈ [F⁺ − F⁻] / h,
//!   F⁺ = ¼ (u_c[o] + u_c[o + s_d]) (u_d[o] + u_d[o + s_c]),
//!   F⁻ = ¼ (u_c[o − s_d] + u_c[o]) (u_d[o − s_d] + u_d[o − s_d + s_c]),
//!
//! which conserves momentum and, for a solenoidal field, kinetic energy. On a stretched
//! axis the interpolations stay plain averages and `1/h` becomes the inverse of the
//! control-volume length around the point (CaNS's `dzf`/`dzc`); the Laplacian is the
//! staggered one of `poisson/line.rs`. Every kernel takes the grid's [`AxisMetric`]s:
//! along x the inverse spacings vary within a row (slices), along y and z only from row
//! to row (scalars), so the inner loops stay straight and vectorise.

use crate::field::Field;
use crate::grid::AxisMetric;
use rayon::prelude::*;

/// An inverse spacing along a row: varying (x) or constant (y, z).
trait RowCoefficient: Copy {
    fn at(self, i: usize) -> f64;
}

impl RowCoefficient for f64 {
    #[inline(always)]
    fn at(self, _: usize) -> f64 {
        self
    }
}

impl RowCoefficient for &[f64] {
    #[inline(always)]
    fn at(self, i: usize) -> f64 {
        self[i]
    }
}

/// The `[own, forward, backward]` inverse spacings of one row of a field, per direction
/// (`X` = `&[f64]` along a stretched x axis, `f64` along a uniform one).
#[derive(Clone, Copy)]
struct RowMetric<X> {
    x: [X; 3],
    y: [f64; 3],
    z: [f64; 3],
}

impl<'a> RowMetric<&'a [f64]> {
    /// Row `j` of plane `k` (interior indices) of a field whose points sit on the faces
    /// normal to the axes where `normal` is true and at cell centres along the others.
    fn new(metrics: &'a [AxisMetric; 3], normal: [bool; 3], nx: usize, j: usize, k: usize) -> Self {
        RowMetric {
            x: metrics[0].row(normal[0], nx),
            y: metrics[1].at(normal[1], j),
            z: metrics[2].at(normal[2], k),
        }
    }
}

impl RowMetric<f64> {
    /// [`RowMetric::new`] when x is uniform (`inv_h` = 1/h): constants along the row, so
    /// that the hottest kernel, the predictor, runs as fast as before stretching existed.
    fn uniform_x(
        metrics: &[AxisMetric; 3],
        inv_h: f64,
        normal: [bool; 3],
        j: usize,
        k: usize,
    ) -> Self {
        RowMetric {
            x: [inv_h; 3],
            y: metrics[1].at(normal[1], j),
            z: metrics[2].at(normal[2], k),
        }
    }
}

/// Where along each axis the points of velocity component `c` sit (faces normal to `c`).
fn component_normals(c: usize) -> [bool; 3] {
    [c == 0, c == 1, c == 2]
}

const CENTRE: [bool; 3] = [false; 3];

/// Which explicit terms the predictor evaluates.
#[derive(Clone, Copy, Debug)]
pub struct ExplicitTerms {
    pub advection: bool,
    /// ν∇²u inside the RK3 right-hand side (explicit diffusion).
    pub diffusion: bool,
}

/// Weights of one low-storage RK3 stage of the predictor
/// `u* = u + γΔt H + ζΔt H_old + 2αΔt (f − ∇p)/ρ + w_L ν∇²u`.
#[derive(Clone, Copy, Debug)]
pub struct PredictorWeights {
    pub gamma_dt: f64,
    pub zeta_dt: f64,
    /// 2αΔt (s).
    pub stage_dt: f64,
    /// Weight of ν∇²u outside H: 2αΔt for Crank–Nicolson's explicit half, 0 otherwise.
    pub laplacian_dt: f64,
}

/// Fluid constants the predictor needs.
#[derive(Clone, Copy, Debug)]
pub struct PredictorConstants<'a> {
    /// Kinematic viscosity ν (m²/s).
    pub nu: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// Body force per unit volume (N/m³), including the mean-pressure-gradient drive.
    pub body_force: [f64; 3],
    /// The grid's inverse spacings.
    pub metrics: &'a [AxisMetric; 3],
    /// 2 for a 2-D scene (w is identically zero and is not advanced), else 3.
    pub components: usize,
}

/// `len` values of `data` starting at `base + shift`.
#[inline(always)]
fn row(data: &[f64], base: usize, shift: isize, len: usize) -> &[f64] {
    &data[(base as isize + shift) as usize..][..len]
}

/// Row scratch of one task.
struct RowScratch {
    h: Vec<f64>,
    lap: Vec<f64>,
}

/// The predictor: evaluates `H = −∇·(uu) [+ ν∇²u]` for every component, writes `u*` and
/// replaces `H_old` by `H`, in one pass over the velocity.
pub fn predict(
    vel: &[Field; 3],
    p: &Field,
    h_old: &mut [Field; 3],
    star: &mut [Field; 3],
    c: PredictorConstants,
    w: PredictorWeights,
    terms: ExplicitTerms,
) {
    let [nx, ..] = vel[0].n();
    match c.metrics[0].uniform_inverse() {
        Some(inv_h) => predict_rows(vel, p, h_old, star, c, w, terms, |normal, j, k| {
            RowMetric::uniform_x(c.metrics, inv_h, normal, j, k)
        }),
        None => predict_rows(vel, p, h_old, star, c, w, terms, |normal, j, k| {
            RowMetric::new(c.metrics, normal, nx, j, k)
        }),
    }
}

/// [`predict`] with the row metrics `metric(normal, j, k)`.
#[allow(clippy::too_many_arguments)]
fn predict_rows<X: RowCoefficient>(
    vel: &[Field; 3],
    p: &Field,
    h_old: &mut [Field; 3],
    star: &mut [Field; 3],
    c: PredictorConstants,
    w: PredictorWeights,
    terms: ExplicitTerms,
    metric: impl Fn([bool; 3], usize, usize) -> RowMetric<X> + Sync,
) {
    let [nx, ny, _] = vel[0].n();
    let g = vel[0].ghost();
    let [_, sy, sz] = vel[0].stride();
    let strides = [1isize, sy as isize, sz as isize];
    let data = [vel[0].data(), vel[1].data(), vel[2].data()];
    let pd = p.data();
    let need_laplacian = terms.diffusion || w.laplacian_dt != 0.0;
    let [s0, s1, s2] = star;
    let [h0, h1, h2] = h_old;
    s0.interior_planes_mut()
        .zip(s1.interior_planes_mut())
        .zip(s2.interior_planes_mut())
        .zip(h0.interior_planes_mut())
        .zip(h1.interior_planes_mut())
        .zip(h2.interior_planes_mut())
        .for_each_init(
            || RowScratch {
                h: vec![0.0; nx],
                lap: vec![0.0; nx],
            },
            |rs, ((((((k, su), (_, sv)), (_, sw)), (_, hu)), (_, hv)), (_, hw))| {
                let mut outputs: [(&mut [f64], &mut [f64]); 3] = [(su, hu), (sv, hv), (sw, hw)];
                for j in 0..ny {
                    let po = g + (j + g) * sy;
                    let base = (k + g) * sz + po;
                    for (comp, (star_plane, hold_plane)) in
                        outputs.iter_mut().enumerate().take(c.components)
                    {
                        let m = metric(component_normals(comp), j, k);
                        let hnew = &mut rs.h[..];
                        hnew.fill(0.0);
                        if terms.advection {
                            for dir in 0..c.components {
                                let ctx = (&data, comp, dir, strides, base);
                                match dir {
                                    0 => subtract_flux_divergence(ctx, m.x[0], hnew),
                                    1 => subtract_flux_divergence(ctx, m.y[0], hnew),
                                    _ => subtract_flux_divergence(ctx, m.z[0], hnew),
                                }
                            }
                        }
                        if need_laplacian {
                            laplacian_row(data[comp], base, strides, c.nu, m, &mut rs.lap);
                            if terms.diffusion {
                                hnew.iter_mut().zip(&rs.lap).for_each(|(hv, l)| *hv += l);
                            }
                        }
                        let update = RowUpdate {
                            now: row(data[comp], base, 0, nx),
                            rhs: hnew,
                            laplacian: need_laplacian.then_some(&rs.lap[..]),
                            p_here: row(pd, base, 0, nx),
                            p_next: row(pd, base, strides[comp], nx),
                            force: w.stage_dt * c.body_force[comp] / c.rho,
                            gradient: w.stage_dt / c.rho,
                            weights: w,
                        };
                        let out = &mut star_plane[po..po + nx];
                        let hold = &mut hold_plane[po..po + nx];
                        // The gap across the face is the face's own length.
                        match comp {
                            0 => update.apply(m.x[0], out, hold),
                            1 => update.apply(m.y[0], out, hold),
                            _ => update.apply(m.z[0], out, hold),
                        }
                    }
                }
            },
        );
}

/// The last stage of the predictor on one row: `u* = u + γΔt H + ζΔt H_old + force
/// − 2αΔt/ρ ∂p/∂x_c + w_L ν∇²u`, then `H_old ← H`.
struct RowUpdate<'a> {
    now: &'a [f64],
    rhs: &'a [f64],
    laplacian: Option<&'a [f64]>,
    p_here: &'a [f64],
    p_next: &'a [f64],
    force: f64,
    /// 2αΔt/ρ.
    gradient: f64,
    weights: PredictorWeights,
}

impl RowUpdate<'_> {
    #[inline(always)]
    fn apply(&self, inv_gap: impl RowCoefficient, out: &mut [f64], hold: &mut [f64]) {
        let n = out.len();
        let (uc, hnew, pc, pn) = (
            &self.now[..n],
            &self.rhs[..n],
            &self.p_here[..n],
            &self.p_next[..n],
        );
        let w = self.weights;
        let hold = &mut hold[..n];
        for i in 0..n {
            let l = self.laplacian.map_or(0.0, |lap| lap[i]);
            out[i] = uc[i] + w.gamma_dt * hnew[i] + w.zeta_dt * hold[i] + self.force
                - self.gradient * inv_gap.at(i) * (pn[i] - pc[i])
                + w.laplacian_dt * l;
            hold[i] = hnew[i];
        }
    }
}

/// `h −= [F⁺ − F⁻] · own` for component `c` and direction `d` (module documentation),
/// `own` the inverse control-volume length along `d`.
#[inline(always)]
fn subtract_flux_divergence(
    (data, c, d, s, base): (&[&[f64]; 3], usize, usize, [isize; 3], usize),
    own: impl RowCoefficient,
    h: &mut [f64],
) {
    let n = h.len();
    let (sc, sd) = (s[c], s[d]);
    let uc0 = row(data[c], base, 0, n);
    let ucp = row(data[c], base, sd, n);
    let ucm = row(data[c], base, -sd, n);
    let ud0 = row(data[d], base, 0, n);
    let udc = row(data[d], base, sc, n);
    let udm = row(data[d], base, -sd, n);
    let udmc = row(data[d], base, sc - sd, n);
    for i in 0..n {
        let plus = (uc0[i] + ucp[i]) * (ud0[i] + udc[i]);
        let minus = (ucm[i] + uc0[i]) * (udm[i] + udmc[i]);
        h[i] -= 0.25 * own.at(i) * (plus - minus);
    }
}

/// `out = coef · ∇²_h f` along one row, the staggered Laplacian
/// `Σ_d [(f₊ − f₀) fwd_d − (f₀ − f₋) back_d] own_d` (coef = ν for ν∇²).
#[inline(always)]
fn laplacian_row<X: RowCoefficient>(
    d: &[f64],
    base: usize,
    s: [isize; 3],
    coef: f64,
    m: RowMetric<X>,
    out: &mut [f64],
) {
    let n = out.len();
    let c = row(d, base, 0, n);
    let (e, wst) = (row(d, base, s[0], n), row(d, base, -s[0], n));
    let (nn, ss) = (row(d, base, s[1], n), row(d, base, -s[1], n));
    let (t, b) = (row(d, base, s[2], n), row(d, base, -s[2], n));
    let [ox, fx, bx] = m.x;
    let [oy, fy, by] = m.y;
    let [oz, fz, bz] = m.z;
    let (oy, oz) = (oy * coef, oz * coef);
    for i in 0..n {
        let along_x = ((e[i] - c[i]) * fx.at(i) - (c[i] - wst[i]) * bx.at(i)) * ox.at(i) * coef;
        let along_y = ((nn[i] - c[i]) * fy - (c[i] - ss[i]) * by) * oy;
        let along_z = ((t[i] - c[i]) * fz - (c[i] - b[i]) * bz) * oz;
        out[i] = along_x + along_y + along_z;
    }
}

/// The predictor of a cell-centred scalar θ (temperature) advected by the face velocity
/// and diffused with diffusivity `diffusivity` (m²/s), for one RK3 stage with the weights
/// of [`PredictorWeights`]: `θ* = θ + γΔt H + ζΔt H_old + w_L κ∇²θ`, `H = −∇·(uθ)
/// [+ κ∇²θ]`, replacing `H_old` by `H`. The advective flux through a face is the face
/// velocity times the mean of the two adjacent values (second-order central, in
/// divergence form, as the momentum's): it conserves Σθ exactly and, for a solenoidal u,
/// Σθ² as well. `decay` = (axis a, λ) adds the scaled periodic temperature's sources
/// λ u_a θ − 2κλ ∂θ/∂x_a + κλ²θ to H (`temperature::HeatFormulation::ScaledPeriodic`;
/// u_a at the centre the mean of its faces, ∂/∂x_a central).
#[allow(clippy::too_many_arguments)]
pub fn predict_scalar(
    vel: &[Field; 3],
    theta: &Field,
    h_old: &mut Field,
    star: &mut Field,
    diffusivity: f64,
    metrics: &[AxisMetric; 3],
    components: usize,
    w: PredictorWeights,
    terms: ExplicitTerms,
    decay: Option<(usize, f64)>,
) {
    let [nx, ny, _] = theta.n();
    let g = theta.ghost();
    let [_, sy, sz] = theta.stride();
    let strides = [1isize, sy as isize, sz as isize];
    let data = [vel[0].data(), vel[1].data(), vel[2].data()];
    let td = theta.data();
    let need_laplacian = terms.diffusion || w.laplacian_dt != 0.0;
    star.interior_planes_mut()
        .zip(h_old.interior_planes_mut())
        .for_each_init(
            || RowScratch {
                h: vec![0.0; nx],
                lap: vec![0.0; nx],
            },
            |rs, ((k, star_plane), (_, hold_plane))| {
                for j in 0..ny {
                    let po = g + (j + g) * sy;
                    let base = (k + g) * sz + po;
                    let m = RowMetric::new(metrics, CENTRE, nx, j, k);
                    let own = |d: usize, i: usize| match d {
                        0 => m.x[0][i],
                        1 => m.y[0],
                        _ => m.z[0],
                    };
                    let hnew = &mut rs.h[..];
                    hnew.fill(0.0);
                    if terms.advection {
                        let t0 = row(td, base, 0, nx);
                        for (d, &sd) in strides.iter().enumerate().take(components) {
                            let (up, um) = (row(data[d], base, 0, nx), row(data[d], base, -sd, nx));
                            let (tp, tm) = (row(td, base, sd, nx), row(td, base, -sd, nx));
                            for i in 0..nx {
                                hnew[i] -= 0.5
                                    * own(d, i)
                                    * (up[i] * (t0[i] + tp[i]) - um[i] * (tm[i] + t0[i]));
                            }
                        }
                    }
                    if need_laplacian {
                        laplacian_row(td, base, strides, diffusivity, m, &mut rs.lap);
                        if terms.diffusion {
                            hnew.iter_mut().zip(&rs.lap).for_each(|(hv, l)| *hv += l);
                        }
                    }
                    if let Some((a, lambda)) = decay {
                        let sa = strides[a];
                        let (up, um) = (row(data[a], base, 0, nx), row(data[a], base, -sa, nx));
                        let t0 = row(td, base, 0, nx);
                        let (tp, tm) = (row(td, base, sa, nx), row(td, base, -sa, nx));
                        // The scaled formulation needs a periodic, hence uniform, axis a:
                        // (θ₊ − θ₋)/(2h) with 1/h its inverse cell width.
                        let gradient = diffusivity * lambda;
                        let growth = diffusivity * lambda * lambda;
                        for i in 0..nx {
                            hnew[i] += lambda * 0.5 * (up[i] + um[i]) * t0[i]
                                - gradient * 0.5 * own(a, i) * (tp[i] - tm[i])
                                + growth * t0[i];
                        }
                    }
                    let t0 = row(td, base, 0, nx);
                    let out = &mut star_plane[po..po + nx];
                    let hold = &mut hold_plane[po..po + nx];
                    for i in 0..nx {
                        let l = if need_laplacian { rs.lap[i] } else { 0.0 };
                        out[i] =
                            t0[i] + w.gamma_dt * hnew[i] + w.zeta_dt * hold[i] + w.laplacian_dt * l;
                        hold[i] = hnew[i];
                    }
                }
            },
        );
}

/// `out = scale · ∇·u` at cell centres, into a dense array of the interior (x fastest).
pub fn divergence(vel: &[Field; 3], metrics: &[AxisMetric; 3], scale: f64, out: &mut [f64]) {
    let [nx, ny, _] = vel[0].n();
    let [_, sy, sz] = vel[0].stride();
    let (ud, vd, wd) = (vel[0].data(), vel[1].data(), vel[2].data());
    out.par_chunks_mut(nx * ny)
        .enumerate()
        .for_each(|(k, plane)| {
            for j in 0..ny {
                let m = RowMetric::new(metrics, CENTRE, nx, j, k);
                let (fx, fy, fz) = (&m.x[0][..nx], scale * m.y[0], scale * m.z[0]);
                let base = vel[0].idx(0, j as isize, k as isize);
                let (u0, uw) = (row(ud, base, 0, nx), row(ud, base, -1, nx));
                let (v0, vs) = (row(vd, base, 0, nx), row(vd, base, -(sy as isize), nx));
                let (w0, wb) = (row(wd, base, 0, nx), row(wd, base, -(sz as isize), nx));
                let out = &mut plane[j * nx..(j + 1) * nx];
                for i in 0..nx {
                    out[i] = scale * fx[i] * (u0[i] - uw[i])
                        + fy * (v0[i] - vs[i])
                        + fz * (w0[i] - wb[i]);
                }
            }
        });
}

/// `u = u* − coef ∇φ` on every stored face `0..n` of each component (on a bounded
/// axis the last one is the boundary face, where the Neumann ghost of φ makes ∇φ = 0).
pub fn project(
    star: &[Field; 3],
    phi: &Field,
    metrics: &[AxisMetric; 3],
    coef: f64,
    vel: &mut [Field; 3],
    components: usize,
) {
    let [nx, ny, _] = phi.n();
    let g = phi.ghost();
    let [_, sy, sz] = phi.stride();
    let pd = phi.data();
    for (c, (s, u)) in star.iter().zip(vel.iter_mut()).enumerate().take(components) {
        let step = [1, sy, sz][c] as isize;
        let sd = s.data();
        u.interior_planes_mut().for_each(|(k, plane)| {
            for j in 0..ny {
                // The gap between the two centres the face separates is the face's own length.
                let m = RowMetric::new(metrics, component_normals(c), nx, j, k);
                let po = g + (j + g) * sy;
                let base = (k + g) * sz + po;
                let (s0, p0, pn) = (
                    row(sd, base, 0, nx),
                    row(pd, base, 0, nx),
                    row(pd, base, step, nx),
                );
                let out = &mut plane[po..po + nx];
                match c {
                    0 => {
                        let f = &m.x[0][..nx];
                        for i in 0..nx {
                            out[i] = s0[i] - coef * f[i] * (pn[i] - p0[i]);
                        }
                    }
                    _ => {
                        let f = coef * if c == 1 { m.y[0] } else { m.z[0] };
                        for i in 0..nx {
                            out[i] = s0[i] - f * (pn[i] - p0[i]);
                        }
                    }
                }
            }
        });
    }
}

/// `p += φ − coef ∇²φ` at cell centres (coef = αΔtν for Crank–Nicolson, 0 otherwise).
pub fn update_pressure(p: &mut Field, phi: &Field, metrics: &[AxisMetric; 3], coef: f64) {
    let [nx, ny, _] = phi.n();
    let g = phi.ghost();
    let [_, sy, sz] = phi.stride();
    let strides = [1isize, sy as isize, sz as isize];
    let pd = phi.data();
    p.interior_planes_mut().for_each_init(
        || vec![0.0; nx],
        |lap, (k, plane)| {
            for j in 0..ny {
                let po = g + (j + g) * sy;
                let base = (k + g) * sz + po;
                let p0 = row(pd, base, 0, nx);
                let out = &mut plane[po..po + nx];
                if coef != 0.0 {
                    let m = RowMetric::new(metrics, CENTRE, nx, j, k);
                    laplacian_row(pd, base, strides, coef, m, lap);
                    for i in 0..nx {
                        out[i] += p0[i] - lap[i];
                    }
                } else {
                    for i in 0..nx {
                        out[i] += p0[i];
                    }
                }
            }
        },
    );
}
