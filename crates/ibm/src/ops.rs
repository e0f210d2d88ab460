//! Second-order central operators on the staggered grid, fused where they are used
//! together. All kernels run over interior k-planes in parallel.
//!
//! Advection is in divergence (conservative) form with the interpolations of CaNS
//! (Costa 2018, `mom.f90`): for u at the x-face `(i+½, j, k)`
//! `∂(uu)/∂x ≈ [((u_{i+1}+u_i)/2)² − ((u_i+u_{i−1})/2)²] / h`,
//! `∂(uv)/∂y ≈ [(u_{j+1}+u_j)(v_{i+1}+v_i)/4 − (u_j+u_{j−1})(v_{i+1,j−1}+v_{i,j−1})/4] / h`, …
//! which conserves momentum and, for a solenoidal field, kinetic energy.

use crate::field::Field;
use rayon::prelude::*;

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
pub struct PredictorConstants {
    /// Kinematic viscosity ν (m²/s).
    pub nu: f64,
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// Body force per unit volume (N/m³), including the mean-pressure-gradient drive.
    pub body_force: [f64; 3],
    pub h: f64,
    /// 2 for a 2-D scene (w is identically zero and is not advanced), else 3.
    pub components: usize,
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
    let [u, v, wv] = [&vel[0], &vel[1], &vel[2]];
    let [nx, ny, _] = u.n();
    let g = u.ghost();
    let [_, sy, sz] = u.stride();
    let (ud, vd, wd, pd) = (u.data(), v.data(), wv.data(), p.data());
    let inv_h = 1.0 / c.h;
    let inv_h2 = inv_h * inv_h;
    let inv_rho = 1.0 / c.rho;
    let [s0, s1, s2] = star;
    let [h0, h1, h2] = h_old;
    s0.interior_planes_mut()
        .zip(s1.interior_planes_mut())
        .zip(s2.interior_planes_mut())
        .zip(h0.interior_planes_mut())
        .zip(h1.interior_planes_mut())
        .zip(h2.interior_planes_mut())
        .for_each(|((((((k, su), (_, sv)), (_, sw)), (_, hu)), (_, hv)), (_, hw))| {
            let plane0 = (k + g) * sz;
            for j in 0..ny {
                for i in 0..nx {
                    let po = (i + g) + (j + g) * sy;
                    let o = plane0 + po;
                    let lap = |f: &[f64]| {
                        (f[o + 1] + f[o - 1] + f[o + sy] + f[o - sy] + f[o + sz] + f[o - sz] - 6.0 * f[o]) * inv_h2
                    };
                    // Each component: H, then the predictor.
                    let stage = |d: &[f64], adv: f64, grad_p: f64, force: f64, hh: &mut [f64], ss: &mut [f64]| {
                        let mut hnew = 0.0;
                        let mut l = 0.0;
                        if terms.advection {
                            hnew -= adv;
                        }
                        if terms.diffusion || w.laplacian_dt != 0.0 {
                            l = c.nu * lap(d);
                        }
                        if terms.diffusion {
                            hnew += l;
                        }
                        ss[po] = d[o]
                            + w.gamma_dt * hnew
                            + w.zeta_dt * hh[po]
                            + w.stage_dt * (force - grad_p) * inv_rho
                            + w.laplacian_dt * l;
                        hh[po] = hnew;
                    };
                    let (au, av, aw) = if terms.advection {
                        advection(ud, vd, wd, o, sy, sz, inv_h, c.components)
                    } else {
                        (0.0, 0.0, 0.0)
                    };
                    stage(ud, au, (pd[o + 1] - pd[o]) * inv_h, c.body_force[0], hu, su);
                    stage(vd, av, (pd[o + sy] - pd[o]) * inv_h, c.body_force[1], hv, sv);
                    if c.components == 3 {
                        stage(wd, aw, (pd[o + sz] - pd[o]) * inv_h, c.body_force[2], hw, sw);
                    }
                }
            }
        });
}

/// ∇·(u u) for the three components at offset `o` (see the module documentation).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advection(u: &[f64], v: &[f64], w: &[f64], o: usize, sy: usize, sz: usize, inv_h: f64, components: usize) -> (f64, f64, f64) {
    let sq = |a: f64| a * a;
    // u at the x-face
    let uuip = 0.25 * sq(u[o + 1] + u[o]);
    let uuim = 0.25 * sq(u[o - 1] + u[o]);
    let uvjp = 0.25 * (u[o + sy] + u[o]) * (v[o + 1] + v[o]);
    let uvjm = 0.25 * (u[o - sy] + u[o]) * (v[o + 1 - sy] + v[o - sy]);
    let uwkp = 0.25 * (u[o + sz] + u[o]) * (w[o + 1] + w[o]);
    let uwkm = 0.25 * (u[o - sz] + u[o]) * (w[o + 1 - sz] + w[o - sz]);
    let adv_u = (uuip - uuim + uvjp - uvjm + uwkp - uwkm) * inv_h;
    // v at the y-face
    let uvip = 0.25 * (u[o] + u[o + sy]) * (v[o + 1] + v[o]);
    let uvim = 0.25 * (u[o - 1] + u[o - 1 + sy]) * (v[o - 1] + v[o]);
    let vvjp = 0.25 * sq(v[o + sy] + v[o]);
    let vvjm = 0.25 * sq(v[o - sy] + v[o]);
    let wvkp = 0.25 * (w[o] + w[o + sy]) * (v[o + sz] + v[o]);
    let wvkm = 0.25 * (w[o - sz] + w[o + sy - sz]) * (v[o - sz] + v[o]);
    let adv_v = (uvip - uvim + vvjp - vvjm + wvkp - wvkm) * inv_h;
    if components == 2 {
        return (adv_u, adv_v, 0.0);
    }
    // w at the z-face
    let uwip = 0.25 * (u[o] + u[o + sz]) * (w[o + 1] + w[o]);
    let uwim = 0.25 * (u[o - 1] + u[o - 1 + sz]) * (w[o - 1] + w[o]);
    let vwjp = 0.25 * (v[o] + v[o + sz]) * (w[o + sy] + w[o]);
    let vwjm = 0.25 * (v[o - sy] + v[o - sy + sz]) * (w[o - sy] + w[o]);
    let wwkp = 0.25 * sq(w[o + sz] + w[o]);
    let wwkm = 0.25 * sq(w[o - sz] + w[o]);
    let adv_w = (uwip - uwim + vwjp - vwjm + wwkp - wwkm) * inv_h;
    (adv_u, adv_v, adv_w)
}

/// `out = scale · ∇·u` at cell centres, into a dense array of the interior (x fastest).
pub fn divergence(vel: &[Field; 3], h: f64, scale: f64, out: &mut [f64]) {
    let [u, v, w] = [&vel[0], &vel[1], &vel[2]];
    let [nx, ny, _] = u.n();
    let [_, sy, sz] = u.stride();
    let (ud, vd, wd) = (u.data(), v.data(), w.data());
    let f = scale / h;
    out.par_chunks_mut(nx * ny).enumerate().for_each(|(k, plane)| {
        for j in 0..ny {
            let row = u.idx(0, j as isize, k as isize);
            for i in 0..nx {
                let o = row + i;
                plane[i + nx * j] = f * (ud[o] - ud[o - 1] + vd[o] - vd[o - sy] + wd[o] - wd[o - sz]);
            }
        }
    });
}

/// `u = u* − coef ∇φ` on every stored face `0..n` of each component (on a bounded
/// axis the last one is the boundary face, where the Neumann ghost of φ makes ∇φ = 0).
pub fn project(star: &[Field; 3], phi: &Field, h: f64, coef: f64, vel: &mut [Field; 3], components: usize) {
    let [nx, ny, _] = phi.n();
    let g = phi.ghost();
    let [_, sy, sz] = phi.stride();
    let pd = phi.data();
    let f = coef / h;
    for (c, (s, u)) in star.iter().zip(vel.iter_mut()).enumerate().take(components) {
        let step = [1, sy, sz][c];
        let sd = s.data();
        u.interior_planes_mut().for_each(|(k, plane)| {
            let plane0 = (k + g) * sz;
            for j in 0..ny {
                for i in 0..nx {
                    let po = (i + g) + (j + g) * sy;
                    let o = plane0 + po;
                    plane[po] = sd[o] - f * (pd[o + step] - pd[o]);
                }
            }
        });
    }
}

/// `p += φ − coef ∇²φ` at cell centres (coef = αΔtν for Crank–Nicolson, 0 otherwise).
pub fn update_pressure(p: &mut Field, phi: &Field, h: f64, coef: f64) {
    let [nx, ny, _] = phi.n();
    let g = phi.ghost();
    let [_, sy, sz] = phi.stride();
    let pd = phi.data();
    let f = coef / (h * h);
    p.interior_planes_mut().for_each(|(k, plane)| {
        let plane0 = (k + g) * sz;
        for j in 0..ny {
            for i in 0..nx {
                let po = (i + g) + (j + g) * sy;
                let o = plane0 + po;
                let lap = pd[o + 1] + pd[o - 1] + pd[o + sy] + pd[o - sy] + pd[o + sz] + pd[o - sz] - 6.0 * pd[o];
                plane[po] += pd[o] - f * lap;
            }
        }
    });
}
