//! How a periodic array decides that its loads have converged: steady flows report the
//! last step, unsteady ones the time mean over the second half of the run.

use ibm::arrays::{periodic_array, Lattice};

/// A dilute square array of cylinders at Re 100 sheds vortices (K swings by ~20 % over a
/// period): the report must be the time mean with its confidence interval, and the mean
/// loads must balance the mean driving pressure gradient, which the last step's do not.
#[test]
fn unsteady_array_reports_time_means() {
    let r = periodic_array(Lattice::Square, 0.05, 100.0, 8.0).unwrap();
    assert!(
        !r.steady,
        "phi 0.05 Re 100 settled (residual {})",
        r.residual
    );
    let [start, end] = r.averaging_window.expect("an unsteady run has a window");
    assert!(
        (end - r.time).abs() < 1e-9 && start >= 0.5 * end && start < 0.6 * end,
        "window [{start}, {end}] is not the second half of {}",
        r.time
    );
    assert!(end >= 100.0, "averaging began before 100 d/U_s: {end}");
    assert!(
        r.k_total_ci95 > 0.0 && r.k_total_ci95 <= 0.01 * r.k_total,
        "ci95 {} of K {}",
        r.k_total_ci95,
        r.k_total
    );
    // The force balance holds step by step (the bulk velocity is held fixed), so it holds
    // for the time means to the O(Δt) of integrating end-of-step loads.
    let balance = (r.k_pressure_gradient - r.k_total).abs() / r.k_total;
    assert!(
        balance < 1e-4,
        "mean loads off the mean force balance by {balance}"
    );
}

/// Stokes flow through a simple cubic array is steady: the last step's loads, no window.
#[test]
fn steady_array_reports_the_last_step() {
    let r = periodic_array(Lattice::SimpleCubic, 0.125, 0.0, 8.0).unwrap();
    assert!(r.steady && r.residual < 1e-7);
    assert_eq!((r.k_total_ci95, r.averaging_window), (0.0, None));
    assert!((r.k_pressure_gradient - r.k_total).abs() < 1e-9 * r.k_total);
}
