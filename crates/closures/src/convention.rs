//! Conventions and conversions between the forms in which drag laws are published.
//!
//! Notation: d diameter, μ viscosity, ρ fluid density, ε fluid fraction, φ = 1 − ε,
//! u interstitial slip |⟨u⟩_f − ⟨u⟩_p|, U_s = ε u superficial slip.
//!
//! The catalogue's canonical output is the **drag-only force normalised by the Stokes
//! drag at the superficial slip**, `F_drag = F_d / (3πμ d U_s)`, at
//! **Re_s = ρ d U_s / μ** (diameter, superficial). The other published forms:
//!
//! - *total* force (drag plus the mean-pressure-gradient share), as reported by Tenneti,
//!   Koch–Hill and Zick–Homsy: `F_total = F_drag / ε`;
//! - momentum-exchange coefficient β (kg m⁻³ s⁻¹): `β = 18 μ ε φ F_drag / d²`;
//! - single-particle drag coefficient: `F_drag = C_d Re / 24` (φ = 0);
//! - Reynolds numbers on the interstitial slip (`Re_i = Re_s / ε`) or on the radius
//!   (`Re_a = Re / 2`, Hill–Koch–Ladd).

use serde::Serialize;

/// Which slip velocity a number is based on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Slip {
    /// U_s = ε |⟨u⟩_f − ⟨u⟩_p| (volume flux per unit area).
    Superficial,
    /// |⟨u⟩_f − ⟨u⟩_p|.
    Interstitial,
}

/// Which force a normalised drag includes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Force {
    /// The drag alone (what a CFD-DEM code applies besides −V_p ∇p).
    DragOnly,
    /// Drag plus the mean-pressure-gradient share V_p ∇p: F_total = F_drag / ε.
    Total,
}

/// Which length a Reynolds number is based on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Length {
    Diameter,
    Radius,
}

/// `F_total = F_drag / ε`.
pub fn total_from_drag(f_drag: f64, phi: f64) -> f64 {
    f_drag / (1.0 - phi)
}

/// `F_drag = ε F_total`.
pub fn drag_from_total(f_total: f64, phi: f64) -> f64 {
    f_total * (1.0 - phi)
}

/// β (kg m⁻³ s⁻¹) from the drag-only F: `β = 18 μ ε φ F / d²`.
pub fn beta_from_drag(f_drag: f64, phi: f64, viscosity: f64, diameter: f64) -> f64 {
    18.0 * viscosity * (1.0 - phi) * phi * f_drag / (diameter * diameter)
}

/// Drag-only F from β (φ > 0).
pub fn drag_from_beta(beta: f64, phi: f64, viscosity: f64, diameter: f64) -> f64 {
    beta * diameter * diameter / (18.0 * viscosity * (1.0 - phi) * phi)
}

/// `F = C_d Re / 24` (single particle; Re on the slip velocity and the diameter).
pub fn drag_from_cd(cd: f64, re: f64) -> f64 {
    cd * re / 24.0
}

/// `C_d = 24 F / Re` (Re > 0).
pub fn cd_from_drag(f: f64, re: f64) -> f64 {
    24.0 * f / re
}

/// The same normalised drag expressed with the interstitial instead of the superficial
/// slip in the Stokes scale 3πμ d U: `F_interstitial = ε F_superficial`.
pub fn interstitial_from_superficial(f: f64, phi: f64) -> f64 {
    f * (1.0 - phi)
}

pub fn superficial_from_interstitial(f: f64, phi: f64) -> f64 {
    f / (1.0 - phi)
}

/// Convert a Reynolds number between conventions.
pub fn convert_re(re: f64, phi: f64, from: (Slip, Length), to: (Slip, Length)) -> f64 {
    let eps = 1.0 - phi;
    // to superficial, diameter
    let mut r = re;
    if from.0 == Slip::Interstitial {
        r *= eps;
    }
    if from.1 == Length::Radius {
        r *= 2.0;
    }
    if to.0 == Slip::Interstitial {
        r /= eps;
    }
    if to.1 == Length::Radius {
        r /= 2.0;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        for &phi in &[0.0, 0.1, 0.35, 0.6] {
            for &f in &[1.0, 3.7, 120.0] {
                assert!((drag_from_total(total_from_drag(f, phi), phi) - f).abs() < 1e-12 * f);
                assert!(
                    (superficial_from_interstitial(interstitial_from_superficial(f, phi), phi) - f)
                        .abs()
                        < 1e-12 * f
                );
                if phi > 0.0 {
                    let b = beta_from_drag(f, phi, 1.8e-5, 1e-3);
                    assert!((drag_from_beta(b, phi, 1.8e-5, 1e-3) - f).abs() < 1e-12 * f);
                }
                for re in [0.5, 20.0, 700.0] {
                    assert!((drag_from_cd(cd_from_drag(f, re), re) - f).abs() < 1e-12 * f);
                    for from in [
                        (Slip::Superficial, Length::Diameter),
                        (Slip::Interstitial, Length::Radius),
                        (Slip::Interstitial, Length::Diameter),
                    ] {
                        for to in [
                            (Slip::Superficial, Length::Radius),
                            (Slip::Interstitial, Length::Diameter),
                        ] {
                            let there = convert_re(re, phi, from, to);
                            assert!((convert_re(there, phi, to, from) - re).abs() < 1e-12 * re);
                        }
                    }
                }
            }
        }
        // Known relations
        assert_eq!(
            convert_re(
                10.0,
                0.5,
                (Slip::Superficial, Length::Diameter),
                (Slip::Interstitial, Length::Radius)
            ),
            10.0
        );
        assert!((beta_from_drag(1.0, 0.2, 1.0, 1.0) - 18.0 * 0.8 * 0.2).abs() < 1e-15);
    }
}
