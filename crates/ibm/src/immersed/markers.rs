//! Lagrangian markers on a body surface, retracted inward by r_d.
//!
//! Sphere (Breugem 2012): N = round(π(12(R_L/h)² + 1)/3) markers of a Fibonacci lattice on
//! the sphere of radius R_L = R − r_d, each carrying ΔV = V_shell / N with
//! V_shell = (π h / 3)(12 R_L² + h²), the volume of a shell of thickness h (so ΔV ≈ h³).
//! Circle (2-D, nz = 1): N = round(2π R_L / h) evenly spaced markers, ΔV = 2π R_L h² / N.

use std::f64::consts::PI;

/// Marker positions relative to the body centre (m) and the volume of each (m³).
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerSet {
    pub offsets: Vec<[f64; 3]>,
    pub volume: f64,
    /// Radius of the marker surface R_L = R − r_d (m).
    pub marker_radius: f64,
}

/// Default retraction r_d / h.
pub const DEFAULT_RETRACTION: f64 = 0.3;

pub fn sphere(radius: f64, h: f64, retraction: f64) -> MarkerSet {
    let rl = radius - retraction * h;
    let n = ((PI * (12.0 * (rl / h).powi(2) + 1.0) / 3.0).round() as usize).max(1);
    let golden = PI * (3.0 - 5f64.sqrt());
    let offsets = (0..n)
        .map(|k| {
            let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * k as f64;
            [rl * r * phi.cos(), rl * r * phi.sin(), rl * z]
        })
        .collect();
    MarkerSet {
        offsets,
        volume: PI * h / 3.0 * (12.0 * rl * rl + h * h) / n as f64,
        marker_radius: rl,
    }
}

pub fn circle(radius: f64, h: f64, retraction: f64) -> MarkerSet {
    let rl = radius - retraction * h;
    let n = ((2.0 * PI * rl / h).round() as usize).max(1);
    let offsets = (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            [rl * t.cos(), rl * t.sin(), 0.0]
        })
        .collect();
    MarkerSet {
        offsets,
        volume: 2.0 * PI * rl * h * h / n as f64,
        marker_radius: rl,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marker_count_and_volume() {
        let h = 1.0;
        for d_over_h in [8.0, 16.0, 24.0] {
            let m = sphere(d_over_h / 2.0, h, DEFAULT_RETRACTION);
            let rl = d_over_h / 2.0 - 0.3;
            let expected = (PI * (12.0 * rl * rl + 1.0) / 3.0).round() as usize;
            assert_eq!(m.offsets.len(), expected);
            // ΔV = shell / N ≈ h³ (within the rounding of N).
            assert!(
                (m.volume - 1.0).abs() < 0.5 / expected as f64 * 12.0,
                "ΔV = {}",
                m.volume
            );
            assert!(
                (m.volume * m.offsets.len() as f64 - PI / 3.0 * (12.0 * rl * rl + 1.0)).abs()
                    < 1e-9
            );
            for o in &m.offsets {
                assert!(((o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt() - rl).abs() < 1e-12);
            }
            // Evenly spread: the centroid is the centre.
            let c: Vec<f64> = (0..3)
                .map(|a| m.offsets.iter().map(|o| o[a]).sum::<f64>() / m.offsets.len() as f64)
                .collect();
            assert!(c.iter().all(|v| v.abs() < 1e-2 * rl), "centroid {c:?}");
        }
        let c = circle(8.0, 1.0, 0.3);
        assert_eq!(c.offsets.len(), (2.0 * PI * 7.7f64).round() as usize);
        assert!((c.volume * c.offsets.len() as f64 - 2.0 * PI * 7.7).abs() < 1e-9);
    }
}
