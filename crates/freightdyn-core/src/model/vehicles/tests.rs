use super::*;
use crate::model::Element;

#[test]
fn every_built_in_vehicle_builds_with_its_dofs() {
    for (model, n) in MODELS {
        for b in BUILT_IN.iter().filter(|b| b.freight_car) {
            for config in 1..=b.configurations {
                let m = vehicle(b.name, config, model).unwrap();
                assert_eq!(m.compile().unwrap().n(), n, "{} {config} {model}", b.name);
            }
        }
    }
    for (name, n) in [
        ("restrained-wheelset", 2),
        ("rigid-truck", 2),
        ("interconnected-truck", 4),
        ("cooperrider", 7),
    ] {
        assert_eq!(vehicle(name, 1, "").unwrap().compile().unwrap().n(), n);
    }
}

#[test]
fn unknown_names_are_clear_errors() {
    let msg = vehicle("ln-hoper", 6, "17dof").unwrap_err().to_string();
    assert!(
        msg.contains("ln-hoper") && msg.contains("ln-hopper"),
        "{msg}"
    );
    let msg = vehicle("ln-hopper", 9, "17dof").unwrap_err().to_string();
    assert!(msg.contains("1..8"), "{msg}");
    let msg = vehicle("ln-hopper", 6, "12dof").unwrap_err().to_string();
    assert!(msg.contains("12dof") && msg.contains("23dof"), "{msg}");
    assert!(vehicle("cooperrider", 1, "9dof").is_err());
    assert!(car_params("cooperrider", 1).is_err());
    assert!(report_case("d").is_err());
    for e in [vehicle("x", 1, "").unwrap_err(), ln_hopper(0).unwrap_err()] {
        assert_eq!(e.kind(), crate::ErrorKind::InvalidInput);
    }
}

#[test]
fn params_round_trip_through_json() {
    let p = ln_hopper(6).unwrap();
    assert!(p.wheelset.geometry.is_some());
    let q = FreightCarParams::from_json(&p.to_json().unwrap()).unwrap();
    // serde_json's float parser may be 1 ulp off: compare to 1e-15.
    let (a, b) = (p.wheelset.geometry.unwrap(), q.wheelset.geometry.unwrap());
    for (x, y) in a.lateral_force.iter().zip(&b.lateral_force) {
        assert!((x - y).abs() <= 1e-15 * x.abs());
    }
    assert!((p.wheelset.f22 - q.wheelset.f22).abs() <= 1e-15 * p.wheelset.f22);
    assert!((p.truck.side_bearing_preload - q.truck.side_bearing_preload).abs() <= 1e-12);
    assert!(FreightCarParams::from_json("{\"name\": 1}").is_err());
}

#[test]
fn two_mass_body_needs_a_consistent_offset() {
    let mut p = ln_hopper(6).unwrap();
    p.body.half_mass_offset = 10.0;
    let msg = build_car(&p, "19dof").unwrap_err().to_string();
    assert!(msg.contains("half_mass_offset"), "{msg}");
}

#[test]
fn case_c_imposes_its_conicity_and_keeps_the_other_gains() {
    let p = ln_hopper(6).unwrap();
    let c = report_case("c").unwrap();
    let q = c.apply(&p).unwrap();
    assert!((q.wheelset.conicity - 0.2).abs() < 1e-15);
    assert!(q.wheelset.geometry.is_none());
    // A restoring lateral gravitational stiffness, as the tabulated geometry gives.
    assert!(q.wheelset.gravitational_stiffness > 0.0);
    assert_eq!(report_case("a").unwrap().apply(&p).unwrap(), p);
}

#[test]
fn half_centerplate_load_is_half_the_body_weight() {
    // Independent of the builder: W = m_body·g/2, break-out (2/3)·μ·W·R.
    let p = ln_hopper(2).unwrap();
    let m = build_car(&p, "9dof").unwrap();
    let cp = m
        .elements
        .iter()
        .find(|e| e.name() == "front_truck.centerplate")
        .unwrap();
    let Element::CenterplateFriction { load, .. } = cp else {
        panic!("not a centerplate: {cp:?}");
    };
    assert!((load - 0.5 * 19_500.0 * 9.80665).abs() < 1e-9);
}

#[test]
fn wheelsets_sit_at_the_truck_centres_plus_or_minus_half_the_wheelbase() {
    use crate::model::compile::Resolved;
    let p = presets::ln_hopper(6).unwrap();
    let (l, b) = (p.body.truck_half_spacing, p.truck.half_wheelbase);
    for model in ["9dof", "17dof", "23dof"] {
        let c = vehicle("ln-hopper", 6, model).unwrap().compile().unwrap();
        let mut x: Vec<f64> = c
            .elements
            .iter()
            .filter_map(|e| match e {
                Resolved::WheelRail { position, .. } => Some(*position),
                _ => None,
            })
            .collect();
        x.sort_by(|a, b| b.total_cmp(a));
        let expected = [l + b, l - b, -l + b, -l - b];
        assert_eq!(x.len(), 4, "{model}");
        for (got, want) in x.iter().zip(expected) {
            assert!((got - want).abs() < 1e-12, "{model}: {got} vs {want}");
        }
    }
    let c = vehicle("restrained-wheelset", 1, "")
        .unwrap()
        .compile()
        .unwrap();
    assert!(c
        .elements
        .iter()
        .all(|e| !matches!(e, Resolved::WheelRail { position, .. } if *position != 0.0)));
}
