//! The quick tier of `ibmdem validate`, one test per case (so CI runs every one and a
//! failure names its case). Each case asserts its own rows: every check must pass.

use ibmdem::validation::{cases, run_case, Tier};

fn check(name: &str) {
    let rows = run_case(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(!rows.is_empty(), "{name}: no rows");
    let table = ibmdem::validation::markdown(&rows);
    eprintln!("{table}");
    let failed: Vec<_> = rows.iter().filter(|r| !r.pass).collect();
    assert!(
        failed.is_empty(),
        "{name}: {} of {} rows failed:\n{table}",
        failed.len(),
        rows.len()
    );
}

macro_rules! quick_cases {
    ($($test:ident => $name:literal,)*) => {
        $(
            #[test]
            fn $test() {
                check($name);
            }
        )*

        /// Every quick case has a test above, and every test a quick case.
        #[test]
        fn every_quick_case_is_tested() {
            let tested = [$($name),*];
            let quick: Vec<&str> = cases().iter().filter(|c| c.tier == Tier::Quick).map(|c| c.name).collect();
            for name in &quick {
                assert!(tested.contains(name), "quick case `{name}` has no test in tests/validation.rs");
            }
            for name in tested {
                assert!(quick.contains(&name), "`{name}` is not a quick case");
            }
        }
    };
}

quick_cases! {
    poisson_vs_direct => "poisson-vs-direct",
    helmholtz_components => "helmholtz-components",
    poisson_manufactured => "poisson-manufactured",
    taylor_green_stretched => "taylor-green-stretched",
    taylor_green_space => "taylor-green-space",
    taylor_green_time => "taylor-green-time",
    taylor_green_energy => "taylor-green-energy",
    poiseuille => "poiseuille",
    bulk_controller => "bulk-controller",
    cavity_ghia => "cavity-ghia",
    incompressibility => "incompressibility",
    taylor_green_3d => "taylor-green-3d",
    pressure_backends => "pressure-backends",
    sc_stokes_convergence => "sc-stokes-convergence",
    random_array_stokes_convergence => "random-array-stokes-convergence",
    bidisperse_stokes => "bidisperse-stokes",
    rotating_sphere => "rotating-sphere",
    free_rotation_shear => "free-rotation-shear",
    rotating_sphere_finite_re => "rotating-sphere-finite-re",
    lift_conventions => "lift-conventions",
    free_rotation_couette => "free-rotation-couette",
    crank_nicolson_bodies => "crank-nicolson-bodies",
    cylinder_steady => "cylinder-steady",
    cylinder_shedding => "cylinder-shedding",
    sphere_convergence => "sphere-convergence",
    sphere_stretched => "sphere-stretched",
    wall_normal_approach => "wall-normal-approach",
    wall_parallel_translation => "wall-parallel-translation",
    wall_lift_sign => "wall-lift-sign",
    ten_cate_quick => "ten-cate-quick",
    wet_bounce_quick => "wet-bounce-quick",
    settling_array_quick => "settling-array-quick",
    dkt_quick => "dkt-quick",
    conduction_sphere => "conduction-sphere",
    pair_conductance_quick => "pair-conductance-quick",
    heat_energy_balance => "heat-energy-balance",
    array_nusselt_convergence => "array-nusselt-convergence",
    hertz_impact => "hertz-impact",
    restitution => "restitution",
    oblique_impact => "oblique-impact",
    contact_conduction => "contact-conduction",
    rolling_resistance => "rolling-resistance",
    closure_check_values => "closure-check-values",
}
