//! Single-particle drag: C_d(Re), Re = ρ d U / μ, reported as F = C_d Re / 24.

use super::{DragModel, Kind, ModelInfo, Range};

const SINGLE: &str = "native: C_d(Re) of an isolated sphere, Re = rho d U/mu; reported f_drag = f_total = C_d Re/24 (phi = 0)";

fn info(name: &'static str, citation: &'static str, range: Range) -> ModelInfo {
    ModelInfo {
        name,
        kind: Kind::SingleParticleDrag,
        citation,
        range,
        convention: SINGLE,
    }
}

/// Schiller & Naumann (1933): C_d = 24/Re (1 + 0.15 Re^0.687) for Re ≤ 1000, 0.44 above,
/// as F = C_d Re / 24 (→ 1 as Re → 0).
pub fn schiller_naumann_f(re: f64) -> f64 {
    if re <= 1000.0 {
        1.0 + 0.15 * re.powf(0.687)
    } else {
        0.44 * re / 24.0
    }
}

/// Clift, Grace & Weber (1978), Table 5.2 (piecewise, w = log10 Re), up to Re = 1500.
fn clift_grace_weber_f(re: f64) -> f64 {
    let w = re.log10();
    if re < 0.01 {
        1.0 + 3.0 / 16.0 * re / 24.0
    } else if re <= 20.0 {
        1.0 + 0.1315 * re.powf(0.82 - 0.05 * w)
    } else if re <= 260.0 {
        1.0 + 0.1935 * re.powf(0.6305)
    } else {
        10f64.powf(1.6435 - 1.1242 * w + 0.1558 * w * w) * re / 24.0
    }
}

/// Clift & Gauvin (1971): C_d = 24/Re (1 + 0.15 Re^0.687) + 0.42 / (1 + 42500 Re^−1.16).
fn clift_gauvin_f(re: f64) -> f64 {
    1.0 + 0.15 * re.powf(0.687) + 0.42 / (1.0 + 42500.0 * re.powf(-1.16)) * re / 24.0
}

/// Haider & Levenspiel (1989), sphere: C_d = 24/Re (1 + 0.1806 Re^0.6459) + 0.4251 / (1 + 6880.95/Re).
fn haider_levenspiel_f(re: f64) -> f64 {
    1.0 + 0.1806 * re.powf(0.6459) + 0.4251 / (1.0 + 6880.95 / re) * re / 24.0
}

/// Morsi & Alexander (1972): C_d = a1/Re + a2/Re² + a3 per range, up to Re = 1000.
fn morsi_alexander_f(re: f64) -> f64 {
    let (a1, a2, a3) = if re < 0.1 {
        return 1.0;
    } else if re < 1.0 {
        (22.73, 0.0903, 3.69)
    } else if re < 10.0 {
        (29.1667, -3.8889, 1.222)
    } else if re < 100.0 {
        (46.5, -116.67, 0.6167)
    } else {
        (98.33, -2778.0, 0.3644)
    };
    (a1 / re + a2 / (re * re) + a3) * re / 24.0
}

pub fn models() -> Vec<DragModel> {
    vec![
        DragModel {
            info: info("stokes", "G. G. Stokes (1851), Trans. Camb. Phil. Soc. 9:8; C_d = 24/Re", Range::re(0.0, 0.1)),
            f_drag: |_, _| 1.0,
        },
        DragModel {
            info: info("oseen", "C. W. Oseen (1910); C_d = (24/Re)(1 + 3Re/16)", Range::re(0.0, 1.0)),
            f_drag: |re, _| 1.0 + 3.0 * re / 16.0,
        },
        DragModel {
            info: info(
                "schiller-naumann",
                "L. Schiller & A. Naumann (1933), Z. Ver. Dtsch. Ing. 77:318; C_d = (24/Re)(1 + 0.15 Re^0.687), 0.44 above Re = 1000",
                Range::re(0.0, 2.0e5),
            ),
            f_drag: |re, _| schiller_naumann_f(re),
        },
        DragModel {
            info: info(
                "clift-grace-weber",
                "R. Clift, J. R. Grace & M. E. Weber (1978), Bubbles, Drops, and Particles, Academic Press, Table 5.2 (pieces up to Re = 1500)",
                Range::re(0.0, 1500.0),
            ),
            f_drag: |re, _| clift_grace_weber_f(re),
        },
        DragModel {
            info: info(
                "clift-gauvin",
                "R. Clift & W. H. Gauvin (1971), Can. J. Chem. Eng. 49:439; C_d = (24/Re)(1 + 0.15 Re^0.687) + 0.42/(1 + 42500 Re^-1.16)",
                Range::re(0.0, 3.0e5),
            ),
            f_drag: |re, _| clift_gauvin_f(re),
        },
        DragModel {
            info: info(
                "haider-levenspiel",
                "A. Haider & O. Levenspiel (1989), Powder Technol. 58:63, sphere: C_d = (24/Re)(1 + 0.1806 Re^0.6459) + 0.4251/(1 + 6880.95/Re)",
                Range::re(0.0, 2.6e5),
            ),
            f_drag: |re, _| haider_levenspiel_f(re),
        },
        DragModel {
            info: info(
                "morsi-alexander",
                "S. A. Morsi & A. J. Alexander (1972), J. Fluid Mech. 55:193; C_d = a1/Re + a2/Re^2 + a3 per range (pieces up to Re = 1000; 24/Re below 0.1)",
                Range::re(0.0, 1000.0),
            ),
            f_drag: |re, _| morsi_alexander_f(re),
        },
    ]
}
