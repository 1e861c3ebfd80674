//! The simulate bench's wheel/rail element alone, for counting its instructions per call under
//! `valgrind --tool=callgrind` (issue 15): the L&N hopper's leading wheelset (configuration 6,
//! 9 DOF: the AAR 1:20 difference-column table of 121 rows, linear creep, an axle load) at
//! 20 m/s, evaluated at `calls` states spread over ±3 mm of lateral displacement with yaw and
//! rates. Arguments: the output (`generalised` = `WheelRailLaw::generalised_forces`, the
//! simulator's stages; `loads` = `WheelRailLaw::wheel_loads`, vertical force and L/V for the
//! derailment checks; `details` = `WheelRailLaw::forces`, every contact detail), the number of
//! calls (default 100 000). Run it with two call counts; the difference of the totals over the
//! difference of the counts is one call (`benches/wheel_rail_callgrind.sh`).

use freightdyn_core::elements::wheel_rail::{
    TrackInputs, WheelLoads, WheelRailLaw, WheelsetForces, WheelsetState,
};
use freightdyn_core::model::compile::Resolved;
use freightdyn_core::model::vehicles::vehicle;
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let output = args.get(1).map_or("generalised", String::as_str);
    let calls: usize = args
        .get(2)
        .map_or(100_000, |s| s.parse().expect("number of calls"));
    let model = vehicle("ln-hopper", 6, "9dof")
        .expect("model")
        .compile()
        .expect("model");
    let law: &WheelRailLaw = model
        .elements
        .iter()
        .find_map(|e| match e {
            Resolved::WheelRail { element, .. } => Some(&**element),
            _ => None,
        })
        .expect("a wheel/rail element");
    let inputs = TrackInputs::default();
    let mut details = WheelsetForces::default();
    let mut loads = WheelLoads::default();
    let mut sum = 0.0;
    let states: Vec<WheelsetState> = (0..1000)
        .map(|i| {
            let x = std::f64::consts::TAU * i as f64 / 1000.0;
            WheelsetState {
                y: 3e-3 * x.sin(),
                yaw: 1e-3 * x.cos(),
                torsion: 0.0,
                lateral_rate: 0.05 * x.cos(),
                yaw_rate: -0.03 * x.sin(),
                torsion_rate: 0.0,
            }
        })
        .collect();
    for i in 0..calls {
        let state = black_box(states[i % states.len()]);
        let g = match output {
            "generalised" => law
                .generalised_forces(&state, 20.0, &inputs)
                .expect("forces"),
            "loads" => {
                law.wheel_loads(&state, 20.0, &inputs, &mut loads)
                    .expect("forces");
                black_box(&loads);
                loads.generalised
            }
            "details" => {
                law.forces(&state, 20.0, &inputs, &mut details)
                    .expect("forces");
                black_box(&details);
                details.generalised
            }
            other => panic!("unknown output {other}: generalised, loads or details"),
        };
        sum += g[0] + g[1] + g[2];
    }
    println!("{output}: {calls} calls, sum of the forces {sum:e}");
}
