//! Regularised delta kernels (1-D; the 3-D kernel is their tensor product), in units of
//! the grid spacing. Both reproduce constants and linear functions exactly on the
//! lattice: Σ_j φ(r − j) = 1 and Σ_j (r − j) φ(r − j) = 0 for every r.

/// Which regularised delta function spreads and interpolates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kernel {
    /// Roma, Peskin & Berger (1999), J. Comput. Phys. 153:509: support 3 cells.
    #[default]
    Roma3,
    /// Peskin (2002), Acta Numerica 11:479, four-point kernel: support 4 cells.
    Peskin4,
}

impl Kernel {
    /// Half-width of the support (cells).
    pub fn half_width(self) -> f64 {
        match self {
            Kernel::Roma3 => 1.5,
            Kernel::Peskin4 => 2.0,
        }
    }

    /// Number of nodes the kernel touches per direction.
    pub fn width(self) -> usize {
        match self {
            Kernel::Roma3 => 3,
            Kernel::Peskin4 => 4,
        }
    }

    /// Ghost layers needed on each side for a stencil centred on an interior node.
    pub fn ghost_layers(self) -> usize {
        match self {
            Kernel::Roma3 => 2,
            Kernel::Peskin4 => 3,
        }
    }

    /// φ(r), r in cells.
    pub fn value(self, r: f64) -> f64 {
        let a = r.abs();
        match self {
            Kernel::Roma3 => {
                if a <= 0.5 {
                    (1.0 + (1.0 - 3.0 * a * a).sqrt()) / 3.0
                } else if a <= 1.5 {
                    (5.0 - 3.0 * a - (1.0 - 3.0 * (1.0 - a) * (1.0 - a)).max(0.0).sqrt()) / 6.0
                } else {
                    0.0
                }
            }
            Kernel::Peskin4 => {
                if a <= 1.0 {
                    (3.0 - 2.0 * a + (1.0 + 4.0 * a - 4.0 * a * a).sqrt()) / 8.0
                } else if a <= 2.0 {
                    (5.0 - 2.0 * a - (-7.0 + 12.0 * a - 4.0 * a * a).max(0.0).sqrt()) / 8.0
                } else {
                    0.0
                }
            }
        }
    }

    /// First node index and the weights of the stencil for a point at grid coordinate
    /// `s` (position in cells relative to node 0): nodes `first .. first + width`.
    pub fn stencil(self, s: f64) -> (isize, [f64; 4]) {
        let first = match self {
            Kernel::Roma3 => s.round() as isize - 1,
            Kernel::Peskin4 => s.floor() as isize - 1,
        };
        let mut w = [0.0; 4];
        for (k, wk) in w.iter_mut().enumerate().take(self.width()) {
            *wk = self.value(s - (first + k as isize) as f64);
        }
        (first, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partition_of_unity_and_first_moment() {
        for kernel in [Kernel::Roma3, Kernel::Peskin4] {
            for k in 0..=200 {
                let s = 3.0 + k as f64 / 200.0;
                let (first, w) = kernel.stencil(s);
                let sum: f64 = w.iter().sum();
                let moment: f64 = (0..kernel.width())
                    .map(|j| (s - (first + j as isize) as f64) * w[j])
                    .sum();
                assert!((sum - 1.0).abs() < 1e-14, "{kernel:?} s = {s}: Σφ = {sum}");
                assert!(
                    moment.abs() < 1e-14,
                    "{kernel:?} s = {s}: first moment {moment}"
                );
                // The stencil covers the whole support.
                assert!(
                    kernel.value(s - (first - 1) as f64) == 0.0
                        && kernel.value(s - (first + kernel.width() as isize) as f64) == 0.0
                );
            }
        }
    }
}
