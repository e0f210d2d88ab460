//! Dense-suspension drag laws. Inputs Re_s = ε ρ d u / μ = ρ d U_s / μ and φ; output the
//! drag-only F = F_d / (3πμ d U_s). Laws published through β use F = β d² / (18 μ ε φ);
//! laws published as a total force use F_drag = ε F_total (see `convention`).

use super::single::schiller_naumann_f;
use super::{DragModel, Kind, ModelInfo, Range};
use std::f64::consts::PI;

fn info(
    name: &'static str,
    citation: &'static str,
    range: Range,
    convention: &'static str,
) -> ModelInfo {
    ModelInfo {
        name,
        kind: Kind::DenseDrag,
        citation,
        range,
        convention,
    }
}

/// Ergun (1952) via β = 150 φ² μ/(ε d²) + 1.75 φ ρ u / d: F = (150/18) φ/ε² + (1.75/18) Re_s/ε².
pub fn ergun(re: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    150.0 / 18.0 * phi / (eps * eps) + 1.75 / 18.0 * re / (eps * eps)
}

/// Wen & Yu (1966) via β = ¾ C_d ρ ε φ u / d · ε^−2.65, C_d Schiller–Naumann at Re_s:
/// F = (C_d Re_s / 24) ε^−3.65.
pub fn wen_yu(re: f64, phi: f64) -> f64 {
    schiller_naumann_f(re) * (1.0 - phi).powf(-3.65)
}

/// Gidaspow (1994): Ergun for ε ≤ 0.8, Wen–Yu above (discontinuous at ε = 0.8, as published).
pub fn gidaspow(re: f64, phi: f64) -> f64 {
    if phi >= 0.2 {
        ergun(re, phi)
    } else {
        wen_yu(re, phi)
    }
}

/// Huilin & Gidaspow (2003) blend: ψ = arctan(150·1.75 (φ − 0.2))/π + ½,
/// β = (1 − ψ) β_Wen–Yu + ψ β_Ergun (F is linear in β at fixed φ).
pub fn gidaspow_blend(re: f64, phi: f64) -> f64 {
    let psi = (150.0 * 1.75 * (phi - 0.2)).atan() / PI + 0.5;
    (1.0 - psi) * wen_yu(re, phi) + psi * ergun(re, phi)
}

/// Di Felice (1994): F = (C_d Re_s / 24) ε^−χ, χ = 3.7 − 0.65 exp[−(1.5 − log10 Re_s)²/2],
/// with the Dallavalle C_d = (0.63 + 4.8/√Re_s)² Di Felice used.
pub fn di_felice(re: f64, phi: f64) -> f64 {
    dallavalle_f(re) * (1.0 - phi).powf(-(3.7 - 0.65 * bell(re)))
}

/// `C_d Re / 24` with the Dallavalle C_d = (0.63 + 4.8/√Re)², i.e. (0.63√Re + 4.8)²/24
/// (finite, 0.96, as Re → 0).
fn dallavalle_f(re: f64) -> f64 {
    (0.63 * re.sqrt() + 4.8).powi(2) / 24.0
}

/// exp[−(1.5 − log10 Re)²/2], → 0 as Re → 0.
fn bell(re: f64) -> f64 {
    if re == 0.0 {
        0.0
    } else {
        (-(1.5 - re.log10()).powi(2) / 2.0).exp()
    }
}

/// Syamlal & O'Brien (1988) as in MFiX: β = ¾ φ ε μ (0.63 √(Re_i/V_r) + 4.8)² / (V_r d²) with
/// Re_i = Re_s/ε, V_r = ½[A − 0.06 Re_i + √((0.06 Re_i)² + 0.12 Re_i (2B − A) + A²)],
/// A = ε^4.14, B = 0.8 ε^1.28 (ε ≤ 0.85) or ε^2.65: F = (0.63 √(Re_i/V_r) + 4.8)² / (24 V_r).
pub fn syamlal_obrien(re: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    let re_i = re / eps;
    let a = eps.powf(4.14);
    let b = if eps <= 0.85 {
        0.8 * eps.powf(1.28)
    } else {
        eps.powf(2.65)
    };
    let vr = 0.5
        * (a - 0.06 * re_i + ((0.06 * re_i).powi(2) + 0.12 * re_i * (2.0 * b - a) + a * a).sqrt());
    (0.63 * (re_i / vr).sqrt() + 4.8).powi(2) / (24.0 * vr)
}

/// Hill, Koch & Ladd (2001) blended over all Re and φ by Benyahia, Syamlal & O'Brien
/// (2006), as MFiX implements it. Native: total force F_HKL at Re_a = Re_s / 2 (radius).
pub fn hill_koch_ladd_total(re: f64, phi: f64) -> f64 {
    let re_a = 0.5 * re;
    if phi == 0.0 {
        return 1.0 + 3.0 / 8.0 * re_a;
    }
    let w = (-10.0 * (0.4 - phi) / phi).exp();
    let dilute = |c: f64, d2: f64, d3: f64| {
        (1.0 + 3.0 * (phi / 2.0).sqrt() + 135.0 / 64.0 * phi * phi.ln() + c * phi)
            / (1.0 + 0.681 * phi - d2 * phi * phi + d3 * phi.powi(3))
    };
    let dense = 10.0 * phi / (1.0 - phi).powi(3);
    let f0 = if phi < 0.4 {
        (1.0 - w) * dilute(17.14, 8.48, 8.16) + w * dense
    } else {
        dense
    };
    let f1 = if phi <= 0.1 {
        (2.0 / phi).sqrt() / 40.0
    } else {
        0.11 + 5.1e-4 * (11.6 * phi).exp()
    };
    let f2 = if phi < 0.4 {
        (1.0 - w) * dilute(17.89, 11.03, 15.41) + w * dense
    } else {
        dense
    };
    let f3 = if phi < 0.0953 {
        0.9351 * phi + 0.03667
    } else {
        0.0673 + 0.212 * phi + 0.0232 / (1.0 - phi).powi(5)
    };
    if phi <= 0.01 {
        let re_t1 = (f2 - 1.0) / (3.0 / 8.0 - f3);
        if re_a <= re_t1 {
            1.0 + 3.0 / 8.0 * re_a
        } else {
            f2 + f3 * re_a
        }
    } else {
        let re_t2 = (f3 + (f3 * f3 - 4.0 * f1 * (f0 - f2)).sqrt()) / (2.0 * f1);
        if re_a <= re_t2 {
            f0 + f1 * re_a * re_a
        } else {
            f2 + f3 * re_a
        }
    }
}

/// Beetstra, van der Hoef & Kuipers (2007), drag-only, monodisperse.
pub fn beetstra(re: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    let stokes = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * phi.sqrt());
    if re == 0.0 {
        return stokes;
    }
    stokes
        + 0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * eps * phi + 8.4 * re.powf(-0.343))
            / (1.0 + 10f64.powf(3.0 * phi) * re.powf(-(0.5 + 2.0 * phi)))
}

/// Beetstra et al. (2007) polydisperse correction for a particle of diameter ratio
/// y_i = d_i / ⟨d⟩ (Re and F on the mean diameter): F_i / F = ε y_i + φ y_i² + 0.064 ε y_i³,
/// the form MFiX implements. Note it gives 1 + 0.064ε at y_i = 1 (the fit targets
/// bidisperse mixtures); check against the paper before relying on the monodisperse limit.
pub fn beetstra_polydisperse_factor(y: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    eps * y + phi * y * y + 0.064 * eps * y.powi(3)
}

/// Tenneti, Garg & Subramaniam (2011), native total force at Re_m = Re_s.
pub fn tenneti_total(re: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    (1.0 + 0.15 * re.powf(0.687)) / eps.powi(3)
        + 5.81 * phi / eps.powi(3)
        + 0.48 * phi.cbrt() / eps.powi(4)
        + phi.powi(3) * re * (0.95 + 0.61 * phi.powi(3) / (eps * eps))
}

/// Tang, Peters, Kuipers, Kriebitzsch & van der Hoef (2015), drag-only.
pub fn tang(re: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    10.0 * phi / (eps * eps)
        + eps * eps * (1.0 + 1.5 * phi.sqrt())
        + (0.169 * eps + 0.0644 / eps.powi(4)) * re.powf(0.657)
        + (0.11 * phi * (1.0 + phi) - 0.00456 / eps.powi(4)) * re
}

/// Rong, Dong & Yu (2013): F = (C_d/24) Re_s ε^−ξ, C_d = (0.63 + 4.8/√Re_s)²,
/// ξ = 2.65(1 + ε) − (5.3 − 3.5ε) ε² exp[−(1.5 − log10 Re_s)²/2].
pub fn rong(re: f64, phi: f64) -> f64 {
    let eps = 1.0 - phi;
    let xi = 2.65 * (1.0 + eps) - (5.3 - 3.5 * eps) * eps * eps * bell(re);
    dallavalle_f(re) * eps.powf(-xi)
}

const BETA: &str = "native: momentum-exchange coefficient beta (interstitial slip u); reported f_drag = beta d^2/(18 mu eps phi), f_total = f_drag/eps, Re_s = eps rho d u/mu";
const DRAG_ONLY: &str = "native: drag-only F/(3 pi mu d U_s) at Re_s = rho d U_s/mu (superficial); reported as is, f_total = f_drag/eps";
const TOTAL: &str = "native: total force (drag + mean-pressure-gradient share)/(3 pi mu d U_s); reported f_drag = eps F_total";

pub fn models() -> Vec<DragModel> {
    vec![
        DragModel {
            info: info("ergun", "S. Ergun (1952), Chem. Eng. Prog. 48:89; beta = 150 phi^2 mu/(eps d^2) + 1.75 phi rho u/d", Range::re_phi((0.0, 1.0e4), (0.2, 0.65)), BETA),
            f_drag: ergun,
        },
        DragModel {
            info: info("wen-yu", "C. Y. Wen & Y. H. Yu (1966), Chem. Eng. Prog. Symp. Ser. 62:100; beta = (3/4) C_d rho eps phi u/d eps^-2.65, C_d Schiller-Naumann at Re_s", Range::re_phi((0.0, 1.0e4), (0.0, 0.2)), BETA),
            f_drag: wen_yu,
        },
        DragModel {
            info: info("gidaspow", "D. Gidaspow (1994), Multiphase Flow and Fluidization, Academic Press: Ergun for eps <= 0.8, Wen-Yu above (switched)", Range::re_phi((0.0, 1.0e4), (0.0, 0.65)), BETA),
            f_drag: gidaspow,
        },
        DragModel {
            info: info("gidaspow-blend", "L. Huilin & D. Gidaspow (2003), Chem. Eng. Sci. 58:3777: psi = arctan(262.5 (phi - 0.2))/pi + 1/2 blend of Wen-Yu and Ergun", Range::re_phi((0.0, 1.0e4), (0.0, 0.65)), BETA),
            f_drag: gidaspow_blend,
        },
        DragModel {
            info: info("di-felice", "R. Di Felice (1994), Int. J. Multiphase Flow 20:153: F = (C_d Re_s/24) eps^-chi, chi = 3.7 - 0.65 exp[-(1.5 - log10 Re_s)^2/2], Dallavalle C_d = (0.63 + 4.8/sqrt(Re_s))^2 (the shared reference notes say Schiller-Naumann; the paper uses Dallavalle)", Range::re_phi((1.0e-2, 1.0e4), (0.0, 0.6)), DRAG_ONLY),
            f_drag: di_felice,
        },
        DragModel {
            info: info("syamlal-obrien", "M. Syamlal & T. J. O'Brien (1988), AIChE Symp. Ser. 85:22; terminal-velocity-ratio form with Dalla Valle C_d, A = eps^4.14, B = 0.8 eps^1.28 (eps <= 0.85) or eps^2.65, as in MFiX", Range::re_phi((0.0, 1.0e4), (0.0, 0.65)), BETA),
            f_drag: syamlal_obrien,
        },
        DragModel {
            info: info("hill-koch-ladd", "R. J. Hill, D. L. Koch & A. J. C. Ladd (2001), J. Fluid Mech. 448:213 & 243, blended by S. Benyahia, M. Syamlal & T. J. O'Brien (2006), Powder Technol. 162:166 (as in MFiX); Re on the radius", Range::re_phi((0.0, 1.0e3), (0.0, 0.64)), "native: total force F_HKL at Re_a = Re_s/2 (radius, superficial); reported f_drag = eps F_HKL"),
            f_drag: |re, phi| (1.0 - phi) * hill_koch_ladd_total(re, phi),
        },
        DragModel {
            info: info("beetstra", "R. Beetstra, M. A. van der Hoef & J. A. M. Kuipers (2007), AIChE J. 53:489 (monodisperse); fitted to lattice-Boltzmann random arrays", Range::re_phi((0.0, 1.0e3), (0.1, 0.6)), DRAG_ONLY),
            f_drag: beetstra,
        },
        DragModel {
            info: info("tenneti", "S. Tenneti, R. Garg & S. Subramaniam (2011), Int. J. Multiphase Flow 37:1072; fitted to PUReIBM random arrays", Range::re_phi((0.01, 300.0), (0.1, 0.5)), TOTAL),
            f_drag: |re, phi| (1.0 - phi) * tenneti_total(re, phi),
        },
        DragModel {
            info: info("tang", "Y. Tang, E. A. J. F. Peters, J. A. M. Kuipers, S. H. L. Kriebitzsch & M. A. van der Hoef (2015), AIChE J. 61:688; random arrays", Range::re_phi((50.0, 1.0e3), (0.1, 0.6)), DRAG_ONLY),
            f_drag: tang,
        },
        DragModel {
            info: info("rong", "L. W. Rong, K. J. Dong & A. B. Yu (2013), Chem. Eng. Sci. 99:44; xi = 2.65(1 + eps) - (5.3 - 3.5 eps) eps^2 exp[-(1.5 - log10 Re_s)^2/2]", Range::re_phi((1.0, 1.0e3), (0.1, 0.6)), DRAG_ONLY),
            f_drag: rong,
        },
    ]
}
