//! One-dimensional fast transforms that diagonalise the second difference on a line,
//! with the eigenvalues in the order the transform returns its coefficients.
//!
//! | line | transform (forward / backward) | eigenvalue × h² at index k |
//! |---|---|---|
//! | periodic, n points | real FFT, half-complex packing | −(2 − 2 cos(2π m/n)), m = ⌊(k+1)/2⌋ |
//! | cells, Neumann–Neumann | DCT-II / DCT-III | −(2 − 2 cos(π k/n)) |
//! | cells, Dirichlet–Dirichlet | DST-II / DST-III | −(2 − 2 cos(π (k+1)/n)) |
//! | cells, Neumann–Dirichlet | DCT-IV / DCT-IV | −(2 − 2 cos(π (k+½)/n)) |
//! | cells, Dirichlet–Neumann | DST-IV / DST-IV | −(2 − 2 cos(π (k+½)/n)) |
//! | faces, Dirichlet–Dirichlet (n interior faces) | DST-I / DST-I | −(2 − 2 cos(π (k+1)/(n+1))) |
//!
//! The transforms are unnormalised: `backward(forward(x)) = round_trip · x`.

use super::{End, LineBc, LineLocation, PoissonError};
use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustdct::{DctPlanner, Dst1, TransformType2And3, TransformType4};
use std::f64::consts::PI;
use std::sync::Arc;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Periodic,
    CellNeumannNeumann,
    CellDirichletDirichlet,
    CellNeumannDirichlet,
    CellDirichletNeumann,
    FaceDirichletDirichlet,
}

#[derive(Clone)]
enum Plan {
    Identity,
    Fourier {
        r2c: Arc<dyn RealToComplex<f64>>,
        c2r: Arc<dyn ComplexToReal<f64>>,
    },
    Type23(Arc<dyn TransformType2And3<f64>>),
    Type4(Arc<dyn TransformType4<f64>>),
    Dst1(Arc<dyn Dst1<f64>>),
}

/// Work space of one thread for [`LineTransform`].
pub(crate) struct LineScratch {
    spectrum: Vec<Complex<f64>>,
    complex_scratch: Vec<Complex<f64>>,
    real_scratch: Vec<f64>,
}

/// A planned transform along one line of `n` unknowns.
#[derive(Clone)]
pub(crate) struct LineTransform {
    kind: Kind,
    n: usize,
    plan: Plan,
    /// Eigenvalues of the 1-D second difference (1/m²), in coefficient order.
    pub eigenvalues: Vec<f64>,
    /// `backward(forward(x)) = round_trip · x`.
    pub round_trip: f64,
}

impl LineTransform {
    pub fn new(bc: LineBc, n: usize, h: f64) -> Result<Self, PoissonError> {
        use End::*;
        let kind = match (bc.location, bc.lo, bc.hi) {
            (_, Periodic, Periodic) => Kind::Periodic,
            (LineLocation::Cell, Neumann, Neumann) => Kind::CellNeumannNeumann,
            (LineLocation::Cell, Dirichlet, Dirichlet) => Kind::CellDirichletDirichlet,
            (LineLocation::Cell, Neumann, Dirichlet) => Kind::CellNeumannDirichlet,
            (LineLocation::Cell, Dirichlet, Neumann) => Kind::CellDirichletNeumann,
            (LineLocation::Face, Dirichlet, Dirichlet) => Kind::FaceDirichletDirichlet,
            _ => return Err(PoissonError::UnsupportedBc(bc)),
        };
        let nf = n as f64;
        let theta: Box<dyn Fn(usize) -> f64> = match kind {
            Kind::Periodic => Box::new(move |k| 2.0 * PI * ((k + 1) / 2) as f64 / nf),
            Kind::CellNeumannNeumann => Box::new(move |k| PI * k as f64 / nf),
            Kind::CellDirichletDirichlet => Box::new(move |k| PI * (k + 1) as f64 / nf),
            Kind::CellNeumannDirichlet | Kind::CellDirichletNeumann => {
                Box::new(move |k| PI * (k as f64 + 0.5) / nf)
            }
            Kind::FaceDirichletDirichlet => Box::new(move |k| PI * (k + 1) as f64 / (nf + 1.0)),
        };
        let eigenvalues = (0..n)
            .map(|k| -(2.0 - 2.0 * theta(k).cos()) / (h * h))
            .collect();
        let (plan, round_trip) = if n == 1 {
            (Plan::Identity, 1.0)
        } else {
            let mut dct = DctPlanner::new();
            match kind {
                Kind::Periodic => {
                    let mut fft = RealFftPlanner::<f64>::new();
                    (
                        Plan::Fourier {
                            r2c: fft.plan_fft_forward(n),
                            c2r: fft.plan_fft_inverse(n),
                        },
                        nf,
                    )
                }
                Kind::CellNeumannNeumann => (Plan::Type23(dct.plan_dct2(n)), nf / 2.0),
                Kind::CellDirichletDirichlet => (Plan::Type23(dct.plan_dst2(n)), nf / 2.0),
                Kind::CellNeumannDirichlet => (Plan::Type4(dct.plan_dct4(n)), nf / 2.0),
                Kind::CellDirichletNeumann => (Plan::Type4(dct.plan_dst4(n)), nf / 2.0),
                Kind::FaceDirichletDirichlet => (Plan::Dst1(dct.plan_dst1(n)), (nf + 1.0) / 2.0),
            }
        };
        Ok(LineTransform {
            kind,
            n,
            plan,
            eigenvalues,
            round_trip,
        })
    }

    pub fn scratch(&self) -> LineScratch {
        let (complex_len, real_len) = match &self.plan {
            Plan::Fourier { r2c, c2r } => (r2c.get_scratch_len().max(c2r.get_scratch_len()), 0),
            Plan::Type23(p) => (0, p.get_scratch_len()),
            Plan::Type4(p) => (0, p.get_scratch_len()),
            Plan::Dst1(p) => (0, p.get_scratch_len()),
            Plan::Identity => (0, 0),
        };
        LineScratch {
            spectrum: vec![Complex::default(); self.n / 2 + 1],
            complex_scratch: vec![Complex::default(); complex_len],
            real_scratch: vec![0.0; real_len],
        }
    }

    pub fn forward(&self, line: &mut [f64], s: &mut LineScratch) {
        debug_assert_eq!(line.len(), self.n);
        match &self.plan {
            Plan::Identity => {}
            Plan::Fourier { r2c, .. } => {
                // The input is consumed by the FFT and then overwritten by the packing.
                r2c.process_with_scratch(line, &mut s.spectrum, &mut s.complex_scratch)
                    .expect("buffer sizes are fixed at planning");
                pack_half_complex(&s.spectrum, line);
            }
            Plan::Type23(p) => match self.kind {
                Kind::CellNeumannNeumann => p.process_dct2_with_scratch(line, &mut s.real_scratch),
                _ => p.process_dst2_with_scratch(line, &mut s.real_scratch),
            },
            Plan::Type4(p) => match self.kind {
                Kind::CellNeumannDirichlet => {
                    p.process_dct4_with_scratch(line, &mut s.real_scratch)
                }
                _ => p.process_dst4_with_scratch(line, &mut s.real_scratch),
            },
            Plan::Dst1(p) => {
                // rustdct's DST-I reads its scratch before writing all of it (n = 31, 47:
                // what a call leaves there doubles the next call's error), so it starts
                // from zeros every time.
                s.real_scratch.fill(0.0);
                p.process_dst1_with_scratch(line, &mut s.real_scratch)
            }
        }
    }

    /// `line ← backward(forward(line) / divisor)`, where `divisor(k, λ_k)` is evaluated per
    /// coefficient (an infinite divisor zeroes a mode). For the Fourier transform the
    /// division acts on the complex spectrum directly, skipping the half-complex packing.
    pub fn solve_diagonal(
        &self,
        line: &mut [f64],
        s: &mut LineScratch,
        divisor: impl Fn(usize, f64) -> f64,
    ) {
        match &self.plan {
            Plan::Fourier { r2c, c2r } => {
                r2c.process_with_scratch(line, &mut s.spectrum, &mut s.complex_scratch)
                    .expect("buffer sizes are fixed at planning");
                for (m, c) in s.spectrum.iter_mut().enumerate() {
                    // Half-complex index of mode m (both parts share the eigenvalue).
                    let k = if m == 0 { 0 } else { 2 * m - 1 };
                    *c /= divisor(k, self.eigenvalues[k]);
                }
                let n = self.n;
                s.spectrum[0].im = 0.0;
                if n % 2 == 0 {
                    s.spectrum[n / 2].im = 0.0;
                }
                c2r.process_with_scratch(&mut s.spectrum, line, &mut s.complex_scratch)
                    .expect("imaginary parts of the real modes are zero");
            }
            _ => {
                self.forward(line, s);
                for (k, v) in line.iter_mut().enumerate() {
                    *v /= divisor(k, self.eigenvalues[k]);
                }
                self.backward(line, s);
            }
        }
    }

    pub fn backward(&self, line: &mut [f64], s: &mut LineScratch) {
        debug_assert_eq!(line.len(), self.n);
        match &self.plan {
            Plan::Identity => {}
            Plan::Fourier { c2r, .. } => {
                unpack_half_complex(line, &mut s.spectrum);
                c2r.process_with_scratch(&mut s.spectrum, line, &mut s.complex_scratch)
                    .expect("imaginary parts of the real modes are set to zero");
            }
            Plan::Type23(p) => match self.kind {
                Kind::CellNeumannNeumann => p.process_dct3_with_scratch(line, &mut s.real_scratch),
                _ => p.process_dst3_with_scratch(line, &mut s.real_scratch),
            },
            // DCT-IV, DST-IV and DST-I are their own inverses up to `round_trip`.
            _ => self.forward(line, s),
        }
    }
}

/// `[X0.re, X1.re, X1.im, X2.re, X2.im, …, (X_{n/2}.re if n even)]`: one real per
/// degree of freedom, and both parts of a mode share its eigenvalue.
fn pack_half_complex(spectrum: &[Complex<f64>], line: &mut [f64]) {
    let n = line.len();
    line[0] = spectrum[0].re;
    for m in 1..=(n - 1) / 2 {
        line[2 * m - 1] = spectrum[m].re;
        line[2 * m] = spectrum[m].im;
    }
    if n % 2 == 0 {
        line[n - 1] = spectrum[n / 2].re;
    }
}

fn unpack_half_complex(line: &[f64], spectrum: &mut [Complex<f64>]) {
    let n = line.len();
    spectrum[0] = Complex::new(line[0], 0.0);
    for m in 1..=(n - 1) / 2 {
        spectrum[m] = Complex::new(line[2 * m - 1], line[2 * m]);
    }
    if n % 2 == 0 {
        spectrum[n / 2] = Complex::new(line[n - 1], 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Repeated DST-I transforms through one scratch stay exact (rustdct 0.7's DST-I of
    /// lengths such as 31 and 47 reads the scratch a previous call left: the error doubled
    /// with every call, to 1e29 within a Helmholtz solve of a 48³ walled box).
    #[test]
    fn repeated_dst1_through_one_scratch_is_exact() {
        let face = LineBc::new(LineLocation::Face, End::Dirichlet, End::Dirichlet);
        for n in [9usize, 31, 47, 48, 63] {
            let t = LineTransform::new(face, n, 0.125).unwrap();
            let mut s = t.scratch();
            for call in 0..200 {
                let x: Vec<f64> = (0..n)
                    .map(|i| (((i + call * 13) * 31 + 7) % 97) as f64 / 97.0 - 0.4)
                    .collect();
                let mut y = x.clone();
                t.forward(&mut y, &mut s);
                let worst = (0..n)
                    .map(|k| {
                        let exact: f64 = (0..n)
                            .map(|j| {
                                x[j] * (PI * ((j + 1) * (k + 1)) as f64 / (n + 1) as f64).sin()
                            })
                            .sum();
                        (exact - y[k]).abs()
                    })
                    .fold(0.0, f64::max);
                assert!(worst < 1e-12, "n {n}, call {call}: error {worst:e}");
            }
        }
    }

    /// Apply the 1-D second difference (times h²) with the line's end conditions.
    fn apply_second_difference(bc: LineBc, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        (0..n)
            .map(|i| {
                let mut v = -2.0 * x[i];
                for (nb, end) in [
                    (i.checked_sub(1), bc.lo),
                    ((i + 1 < n).then_some(i + 1), bc.hi),
                ] {
                    v += match (nb, end) {
                        (Some(j), _) => x[j],
                        (None, End::Periodic) => x[if i == 0 { n - 1 } else { 0 }],
                        (None, _) => (bc.end_diagonal(end).unwrap() + 2.0) * x[i],
                    };
                }
                v
            })
            .collect()
    }

    fn all_line_bcs() -> Vec<LineBc> {
        LineBc::supported().to_vec()
    }

    /// backward(λ · forward(x)) / round_trip must equal the second difference of x,
    /// for every line kind and for even, odd and tiny lengths.
    #[test]
    fn transforms_diagonalise_the_second_difference() {
        for bc in all_line_bcs() {
            for n in [1usize, 2, 3, 7, 8, 16, 33] {
                let t = LineTransform::new(bc, n, 1.0).unwrap();
                let mut s = t.scratch();
                let x: Vec<f64> = (0..n).map(|i| ((i * 7 + 3) % 11) as f64 - 4.3).collect();
                let expected = apply_second_difference(bc, &x);
                let mut y = x.clone();
                t.forward(&mut y, &mut s);
                for (v, l) in y.iter_mut().zip(&t.eigenvalues) {
                    *v *= l / t.round_trip;
                }
                t.backward(&mut y, &mut s);
                for i in 0..n {
                    assert!(
                        (y[i] - expected[i]).abs() < 1e-11 * (1.0 + expected[i].abs()),
                        "{bc:?} n = {n} i = {i}: {} vs {}",
                        y[i],
                        expected[i]
                    );
                }
                // and the round trip itself
                let mut z = x.clone();
                t.forward(&mut z, &mut s);
                t.backward(&mut z, &mut s);
                for i in 0..n {
                    assert!((z[i] / t.round_trip - x[i]).abs() < 1e-12 * 10.0);
                }
            }
        }
    }
}
