//! The nonlinear wheel/rail element per call (`WheelRailLaw::forces`, the inner loop of a
//! simulator): the linear element's numbers with linear creep; a per-wheel S1002-type table
//! (CONE_1_20 on CROWNED_RAIL) with Shen–Hedrick–Elkins; the same with Kalker coefficients and
//! Polach at each wheel's Hertz ellipse; and a FASTSIM creep table.

use criterion::{criterion_group, Criterion};
use freightdyn_contact::geometry::{Geometry, SearchOptions, Track};
use freightdyn_contact::profile::builtin;
use freightdyn_core::elements::wheel_rail::{
    TrackInputs, WheelRailLaw, WheelRailParams, WheelsetForces, WheelsetState,
};
use freightdyn_core::model::{
    ConstraintFunctions, CreepCoefficients, CreepLaw, CreepTableTheory, EllipseSemiAxes,
    WheelRailContact,
};
use std::hint::black_box;

fn params(tabulated: bool) -> WheelRailParams {
    let n = |x: f64| if tabulated { 0.0 } else { x };
    WheelRailParams {
        creep: CreepCoefficients {
            f11: 9.0e6,
            f22: 8.0e6,
            f23: 1.5e4,
            f33: 60.0,
        },
        conicity: n(0.05),
        rolling_radius: 0.4191,
        contact_half_spacing: 0.75,
        gravitational_stiffness: n(2.0e5),
        gravitational_yaw_stiffness: -3.0e4,
        contact_angle_slope: n(9.0),
        roll_slope: n(-0.07),
    }
}

fn contact(law: CreepLaw, at_ellipse: bool) -> WheelRailContact {
    WheelRailContact {
        creep_law: law,
        friction_coefficient: Some(0.3),
        axle_load: Some(1.4e5),
        ellipse: Some(EllipseSemiAxes { a: 6e-3, b: 4e-3 }),
        creep_at_ellipse: at_ellipse,
        ..WheelRailContact::default()
    }
}

fn bench(c: &mut Criterion) {
    let w = builtin("CONE_1_20").expect("profile");
    let r = builtin("CROWNED_RAIL").expect("profile");
    let geo = Geometry::new(&w, &w, &r, &r, &Track::default(), &SearchOptions::default())
        .expect("geometry");
    let table = geo.table_range(-0.012, 0.012, 0.0005).expect("table");
    let g = ConstraintFunctions::from_table(&table, 1.4e5, true);
    let mut tp = params(true);
    tp.rolling_radius = table.states[table.len() / 2].right.radius;
    let fastsim = CreepLaw::Table {
        theory: CreepTableTheory::Fastsim,
        ellipse_ratios: None,
        points: Some(15),
        range: None,
        grid: Some(16),
    };
    let cases = [
        ("linear_numbers", params(false), None, None),
        (
            "table_shen_hedrick_elkins",
            tp,
            Some(g.clone()),
            Some(contact(CreepLaw::ShenHedrickElkins, false)),
        ),
        (
            "table_hertz_kalker_polach",
            tp,
            Some(g.clone()),
            Some(contact(CreepLaw::Polach { k_a: 1.0, k_s: 1.0 }, true)),
        ),
        (
            "numbers_fastsim_table",
            params(false),
            None,
            Some(contact(fastsim, false)),
        ),
    ];
    let mut group = c.benchmark_group("wheel_rail");
    for (name, p, geometry, ct) in cases {
        let law =
            WheelRailLaw::new(p, geometry.map(Box::new), ct.as_ref(), 1.0, name).expect("element");
        let state = WheelsetState::from_array([3.1e-3, 1.2e-3, 0.0, 0.05, -0.02, 0.0]);
        let mut out = WheelsetForces::default();
        let inputs = TrackInputs::default();
        group.bench_function(name, |b| {
            b.iter(|| {
                law.forces(black_box(&state), black_box(30.0), &inputs, &mut out)
                    .expect("forces");
                black_box(out.generalised)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
