//! Manchester contact benchmark (S1002 on UIC60 canted 1:40 inside the file, gauge 1435 mm at
//! 14 mm, flange backs 1360 mm, r0 = 460 mm) against CONTACT's results in
//! `tests/data/refdata/contact/mbench_yaw0.csv` (in the repository; `tests/data/README.md` gives
//! the sources). Missing data is a failure, not a skip.

use freightdyn_contact::geometry::{ElasticOptions, Geometry, SearchOptions, Track};
use freightdyn_contact::profile::{read_path, ProfileKind, ReadOptions};
use freightdyn_contact::Elastic;
use std::path::PathBuf;

/// The repository's test data folder (`tests/data`); panics, naming it, when it is absent.
fn data() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data");
    assert!(p.is_dir(), "test data folder {} is missing", p.display());
    p
}

struct Ref {
    y: f64,
    left: [f64; 5],
    right: [f64; 5],
    roll: f64,
}

fn reference(dir: &std::path::Path) -> Vec<Ref> {
    let text = std::fs::read_to_string(dir.join("refdata/contact/mbench_yaw0.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let (cy, cs, cyr, cyw, crr, cd, croll) = (
        col("y_ws_mm"),
        col("side"),
        col("ycp_r_mm"),
        col("ycp_w_mm"),
        col("r_roll_mm"),
        col("contact_angle_deltcp_tr_rad"),
        col("roll_ws_rad"),
    );
    let cpen = col("pen_mm");
    let mut out: Vec<Ref> = Vec::new();
    for l in lines {
        let v: Vec<&str> = l.split(',').collect();
        let y: f64 = v[cy].parse().unwrap();
        let f = |c: usize| v[c].parse::<f64>().unwrap();
        // CONTACT: left rail/wheel lateral axes point to the track centre (−canonical), contact
        // angle negative on the right for a normal pointing to the centre.
        let (sgn, side) = if v[cs] == "left" { (-1.0, 0) } else { (1.0, 1) };
        let vals = [
            sgn * f(cyr),
            sgn * f(cyw),
            f(crr),
            if side == 0 { f(cd) } else { -f(cd) },
            f(cpen),
        ];
        if out.last().is_none_or(|r| (r.y - y).abs() > 1e-9) {
            out.push(Ref {
                y,
                left: [f64::NAN; 5],
                right: [f64::NAN; 5],
                roll: f(croll),
            });
        }
        let r = out.last_mut().unwrap();
        if side == 0 {
            r.left = vals;
        } else {
            r.right = vals;
        }
    }
    out
}

#[test]
fn manchester_benchmark_yaw0() {
    let dir = data();
    let o = ReadOptions::default();
    let w = read_path(
        &dir.join("profiles/MBench_S1002_v3.prw"),
        Some(ProfileKind::Wheel),
        &o,
    )
    .unwrap();
    let mut w = w;
    w.flange_back = Some(-0.070);
    let r = read_path(
        &dir.join("profiles/MBench_UIC60_v3.prr"),
        Some(ProfileKind::Rail),
        &o,
    )
    .unwrap();
    assert!(r.canted, "the file says it is already canted");
    let track = Track {
        gauge: 1.435,
        gauge_height: 0.014,
        cant: 0.0,
        flange_back_distance: 1.360,
        nominal_radius: 0.46,
    };
    // Two rigid candidate points whose gaps differ by less than CONTACT's approach (≤ 0.04 mm)
    // lie in one elastic patch: there the patch's reference point is not a rigid contact point.
    let opts = SearchOptions {
        two_point_tolerance: 4e-5,
        ..SearchOptions::default()
    };
    let g = Geometry::new(&w.mirrored_y().mirrored_y(), &w, &r, &r, &track, &opts).unwrap();
    let refs = reference(&dir);
    let ys: Vec<f64> = refs.iter().map(|r| r.y * 1e-3).collect();
    let t = g.table(&ys).unwrap();
    let mut worst_pos: f64 = 0.0;
    let mut worst_rad: f64 = 0.0;
    let mut worst_roll: f64 = 0.0;
    let mut worst_flange_rad: f64 = 0.0;
    let mut compared = 0;
    let mut worst_all: f64 = 0.0;
    for (k, rf) in refs.iter().enumerate() {
        let s = &t.states[k];
        for (ours, theirs) in [(&s.left, &rf.left), (&s.right, &rf.right)] {
            let tread = theirs[3].abs() < 0.2; // contact angle below ~11°: on the tread
            let dyr = (ours.rail_y * 1e3 - theirs[0]).abs();
            let dyw = (ours.wheel_y * 1e3 - theirs[1]).abs();
            // CONTACT's reference point lies on the rail surface, pen/cos δ (vertically) inside
            // the undeformed wheel: its r_roll is the rigid wheel radius minus that.
            let dr = (ours.radius * 1e3 - (theirs[2] + theirs[4] / theirs[3].cos())).abs();
            eprintln!(
                "y={:6.2} rail {:8.3} vs {:8.3}  wheel {:8.3} vs {:8.3}  r {:9.4} vs {:9.4}  delta {:7.4} vs {:7.4} n={}",
                rf.y, ours.rail_y * 1e3, theirs[0], ours.wheel_y * 1e3, theirs[1], ours.radius * 1e3, theirs[2], ours.angle, theirs[3], ours.n_contacts
            );
            if tread {
                worst_all = worst_all.max(dyr).max(dyw);
            }
            // The rigid point is not CONTACT's elastic reference point (docs/validation/geometry.md):
            // for |y| <= 1 mm the gap is nearly conformal (up to 2.5 mm apart) and at |y| = 6.5 mm
            // the roll differs by the flank's elastic approach (0.27 mm); those rows are reported
            // here and met by the elastic reference point (the test below).
            if tread && ours.n_contacts == 1 && rf.y.abs() >= 1.5 && rf.y.abs() <= 6.0 {
                worst_pos = worst_pos.max(dyr).max(dyw);
                worst_rad = worst_rad.max(dr);
                compared += 1;
            }
            if !tread {
                worst_flange_rad = worst_flange_rad.max(dr);
            }
        }
        worst_roll = worst_roll.max((s.roll - rf.roll).abs());
    }
    eprintln!("worst tread position error {worst_pos:.4} mm, radius error {worst_rad:.5} mm over {compared} contacts; flange radius error {worst_flange_rad:.4} mm; all tread rows {worst_all:.3} mm; roll error {worst_roll:.2e} rad");
    // the jumps to the flange: ours happen between the same 0.5 mm steps as CONTACT's
    for (k, rf) in refs.iter().enumerate().skip(1) {
        let theirs = (rf.left[3] > 0.2) != (refs[k - 1].left[3] > 0.2);
        let ours = (t.states[k].left.angle > 0.2) != (t.states[k - 1].left.angle > 0.2);
        assert_eq!(
            theirs,
            ours,
            "left flange jump mismatch between y = {} and {} mm",
            refs[k - 1].y,
            rf.y
        );
    }
    assert!(worst_pos < 0.25, "position error {worst_pos} mm");
    assert!(worst_rad < 0.02, "radius error {worst_rad} mm");
}

/// The elastic contact reference point (CONTACT's definition, our approach for 10 kN) against
/// CONTACT on all 41 rows.
#[test]
fn manchester_benchmark_elastic_reference_point() {
    let dir = data();
    let o = ReadOptions::default();
    let mut w = read_path(
        &dir.join("profiles/MBench_S1002_v3.prw"),
        Some(ProfileKind::Wheel),
        &o,
    )
    .unwrap();
    w.flange_back = Some(-0.070);
    let r = read_path(
        &dir.join("profiles/MBench_UIC60_v3.prr"),
        Some(ProfileKind::Rail),
        &o,
    )
    .unwrap();
    let track = Track {
        gauge: 1.435,
        gauge_height: 0.014,
        cant: 0.0,
        flange_back_distance: 1.360,
        nominal_radius: 0.46,
    };
    let g = Geometry::new(&w, &w, &r, &r, &track, &SearchOptions::default()).unwrap();
    let refs = reference(&dir);
    let ys: Vec<f64> = refs.iter().map(|r| r.y * 1e-3).collect();
    // CONTACT's material: G = 82 GPa, nu = 0.28
    let steel = Elastic::new(2.0 * 82e9 * 1.28, 0.28).unwrap();
    let eo = ElasticOptions {
        wheel_load: 1e4,
        wheel: steel,
        rail: steel,
        patch_separation: 8e-3,
    };
    let t = g.table_elastic(&ys, &eo).unwrap();
    let rigid = g.table(&ys).unwrap();
    let mut worst = [0.0f64; 4]; // position |y|<=1, position other tread, radius all tread, pen
    let mut worst_roll: f64 = 0.0;
    let mut worst_rigid_roll = [0.0f64; 2]; // |y| <= 1 mm, other rows
                                            // the rigid contacts at CONTACT's roll, per range: |y| <= 1, 1.5..6, 6.5, 7..10 mm (tread)
    let mut worst_at_their_roll = [0.0f64; 4];
    let mut worst_flange: f64 = 0.0;
    for (k, rf) in refs.iter().enumerate() {
        let s = &t[k];
        for (ours, theirs) in [(&s.left, &rf.left), (&s.right, &rf.right)] {
            let tread = theirs[3].abs() < 0.2;
            let dyr = (ours.rail_y * 1e3 - theirs[0]).abs();
            let dyw = (ours.wheel_y * 1e3 - theirs[1]).abs();
            let dr = (ours.radius * 1e3 - theirs[2]).abs();
            let dp = (ours.normal_approach * 1e3 - theirs[4]).abs();
            eprintln!(
                "y={:6.2} rail {:8.3} vs {:8.3}  wheel {:8.3} vs {:8.3}  r {:9.4} vs {:9.4}  pen {:7.4} vs {:7.4} width {:6.2} np={}",
                rf.y, ours.rail_y * 1e3, theirs[0], ours.wheel_y * 1e3, theirs[1], ours.radius * 1e3, theirs[2], ours.normal_approach * 1e3, theirs[4], ours.width * 1e3, ours.n_patches
            );
            if tread {
                let i = if rf.y.abs() <= 1.0 { 0 } else { 1 };
                worst[i] = worst[i].max(dyr).max(dyw);
                worst[2] = worst[2].max(dr);
                worst[3] = worst[3].max(dp / theirs[4]);
            } else {
                worst_flange = worst_flange.max(dyr).max(dyw);
            }
        }
        let at = g.solve_at_roll(rf.y * 1e-3, rf.roll).unwrap();
        for (ours, theirs) in [(&at.left, &rf.left), (&at.right, &rf.right)] {
            if theirs[3].abs() < 0.2 {
                let a = rf.y.abs();
                let i = if a <= 1.0 {
                    0
                } else if a <= 6.0 {
                    1
                } else if a <= 6.5 {
                    2
                } else {
                    3
                };
                let e = (ours.wheel_y * 1e3 - theirs[1])
                    .abs()
                    .max((ours.rail_y * 1e3 - theirs[0]).abs());
                worst_at_their_roll[i] = worst_at_their_roll[i].max(e);
            }
        }
        worst_roll = worst_roll.max((s.roll - rf.roll).abs());
        let i = if rf.y.abs() <= 1.0 { 0 } else { 1 };
        worst_rigid_roll[i] = worst_rigid_roll[i].max((rigid.states[k].roll - rf.roll).abs());
    }
    eprintln!(
        "elastic reference point: tread positions |y|<=1 mm {:.4} mm, other tread rows {:.4} mm; flange positions {:.4} mm; radius {:.5} mm; approach {:.4} (relative); roll {:.2e} rad (rigid roll: {:.2e} rad at |y|<=1 mm, {:.2e} elsewhere)",
        worst[0], worst[1], worst_flange, worst[2], worst[3], worst_roll, worst_rigid_roll[0], worst_rigid_roll[1]
    );
    eprintln!(
        "rigid contacts at CONTACT's roll, tread positions: |y|<=1 {:.4}, 1.5..6 {:.4}, 6.5 {:.4}, 7..10 {:.4} mm",
        worst_at_their_roll[0], worst_at_their_roll[1], worst_at_their_roll[2], worst_at_their_roll[3]
    );
    // acceptance of issue 6 on every tread row, with the elastic reference point
    assert!(
        worst[0].max(worst[1]) < 0.25,
        "tread position error {worst:?} mm"
    );
    assert!(worst[2] < 0.02, "rolling radius error {} mm", worst[2]);
    // our own approach (equivalent Hertz ellipse) against CONTACT's non-Hertzian solution: 5 %
    assert!(worst[3] < 0.05, "approach error {}", worst[3]);
    assert!(worst_roll < 5e-5, "roll error {worst_roll} rad");
}
