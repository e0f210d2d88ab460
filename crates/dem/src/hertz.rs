//! Closed forms of the elastic Hertz impact (reference README §8), used for the time
//! step, the collision-time conduction models and the tests.

/// Elastic normal force (N) at overlap δ: F = (4/3) E* √R* δ^{3/2}.
pub fn force(e_star: f64, r_star: f64, overlap: f64) -> f64 {
    let d = overlap.max(0.0);
    4.0 / 3.0 * e_star * r_star.sqrt() * d * d.sqrt()
}

/// Maximum overlap (m) of an elastic impact at normal speed v₀:
/// δ_max = (15 m* v₀² / (16 E* √R*))^{2/5}.
pub fn max_overlap(e_star: f64, r_star: f64, m_star: f64, v0: f64) -> f64 {
    (15.0 * m_star * v0 * v0 / (16.0 * e_star * r_star.sqrt())).powf(0.4)
}

/// Contact duration (s) of an elastic impact: t_c = 2.8683 (m*² / (R* E*² v₀))^{1/5}.
pub fn contact_time(e_star: f64, r_star: f64, m_star: f64, v0: f64) -> f64 {
    2.8683 * (m_star * m_star / (r_star * e_star * e_star * v0)).powf(0.2)
}

/// Largest contact radius (m): a_max = √(R* δ_max).
pub fn max_contact_radius(e_star: f64, r_star: f64, m_star: f64, v0: f64) -> f64 {
    (r_star * max_overlap(e_star, r_star, m_star, v0)).sqrt()
}
