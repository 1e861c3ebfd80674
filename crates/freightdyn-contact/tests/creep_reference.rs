//! Creep theories against the independent reference data in `tests/data/refdata/` (Kalker's
//! table as transcribed there, CONTACT's creep curves; `tests/data/README.md` gives the sources).
//! Missing data is a failure, not a skip.

use freightdyn_contact::creep::fastsim::{
    fastsim_totals, FastsimInput, Flexibility, Grid, TractionBound,
};
use freightdyn_contact::creep::{kalker_coefficients, CreepMaterial, Creepage};
use std::collections::HashMap;
use std::path::PathBuf;

/// The repository's reference data folder (`tests/data/refdata`); panics, naming it, when absent.
fn refdata() -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/refdata");
    assert!(
        p.is_dir(),
        "reference data folder {} is missing",
        p.display()
    );
    p
}

/// Rows of a CSV file with `#` comment lines, as maps from column name to text.
fn read_csv(path: &PathBuf) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(path).expect("read reference csv");
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let head: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            head.iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, k: &str) -> f64 {
    row[k]
        .parse()
        .unwrap_or_else(|_| panic!("{k} = {:?}", row[k]))
}

#[test]
fn table_path_reproduces_kalker_table_exactly() {
    let dir = refdata();
    let rows = read_csv(&dir.join("kalker_coefficients.csv"));
    assert_eq!(rows.len(), 57);
    for r in &rows {
        let mut ab = num(r, "a_over_b");
        if ab > 1.0 {
            // The file lists a/b = 1/g rounded to 6 digits; the table row is g = b/a.
            ab = 1.0 / ((10.0 / ab).round() / 10.0);
        }
        let k = kalker_coefficients(ab, num(r, "nu")).unwrap();
        for (got, col) in [(k.c11, "C11"), (k.c22, "C22"), (k.c23, "C23")] {
            // Exactly the table's numbers (the constants are typed from the same table).
            assert_eq!(
                got.to_bits(),
                num(r, col).to_bits(),
                "{col} at {r:?}: {got}"
            );
        }
    }
}

fn reference_input(r: &HashMap<String, String>, bound: TractionBound, n: usize) -> FastsimInput {
    reference_input_with(r, bound, n, Flexibility::Three)
}

fn reference_input_with(
    r: &HashMap<String, String>,
    bound: TractionBound,
    n: usize,
    flexibility: Flexibility,
) -> FastsimInput {
    let a = num(r, "a_mm") * 1e-3;
    let b = num(r, "b_mm") * 1e-3;
    let mut inp = FastsimInput::new(
        a,
        b,
        num(r, "FN_N"),
        0.3,
        CreepMaterial::equal(82e9, 0.28).unwrap(),
        Creepage {
            longitudinal: num(r, "cx"),
            lateral: num(r, "cy"),
            spin: num(r, "phi_per_m"),
        },
    );
    inp.bound = bound;
    inp.nx = n;
    inp.ny = n;
    inp.flexibility = flexibility;
    // CONTACT's grid: n × n over the ellipse's bounding box widened by n/(n − 4).
    inp.grid = Grid::Rectangular {
        window: n as f64 / (n as f64 - 4.0),
    };
    inp
}

/// Worst |ΔF|/(μN) of our FASTSIM (given flexibility model) against CONTACT's, per sweep.
fn fastsim_differences(
    method: &str,
    bound: TractionBound,
    flexibility: Flexibility,
) -> HashMap<String, f64> {
    let dir = refdata();
    let rows = read_csv(&dir.join("contact/creep_curves_ab1.csv"));
    let mut worst: HashMap<String, f64> = HashMap::new();
    for r in rows.iter().filter(|r| r["method"] == method) {
        let t = fastsim_totals(&reference_input_with(r, bound, 80, flexibility)).unwrap();
        let mun = 0.3 * num(r, "FN_N");
        // CONTACT reports forces on its body 1 with Fx = −G c² C11 ξ at small ξ: the same signs
        // as ours (forces on the wheel opposing the wheel's creepage), so no mapping is needed.
        let dx = (t.fx / mun - num(r, "FX_over_muN")).abs();
        let dy = (t.fy / mun - num(r, "FY_over_muN")).abs();
        let w = worst.entry(r["sweep"].clone()).or_insert(0.0);
        *w = w.max(dx).max(dy);
    }
    eprintln!("{method} {flexibility:?}: worst |dF|/(mu N) per sweep: {worst:?}");
    worst
}

#[test]
fn fastsim_pure_sweeps_match_contact_within_one_percent_of_mu_n() {
    // Pure longitudinal and pure lateral creepage use one flexibility each (L1 or L2), so there
    // the original and CONTACT's blended FASTSIM are the same method: within 1 % of μN.
    for (method, bound) in [
        ("fastsim_ell", TractionBound::Elliptic),
        ("fastsim_par", TractionBound::Parabolic),
    ] {
        let w = fastsim_differences(method, bound, Flexibility::Three);
        assert!(w["cx"] < 0.01, "{method} cx {w:?}");
        assert!(w["cy"] < 0.01, "{method} cy {w:?}");
    }
}

#[test]
fn blended_fastsim_against_contact() {
    // CONTACT's FASTSIM blends the three flexibilities into one at larger creepage
    // (Vollebregt 2022); our implementation of that variant on the same grid and scheme:
    // every sweep within 1 % of μN (measured worst 0.0041, in the combined cases).
    for (method, bound) in [
        ("fastsim_ell", TractionBound::Elliptic),
        ("fastsim_par", TractionBound::Parabolic),
    ] {
        let w = fastsim_differences(method, bound, Flexibility::Blended);
        for (sweep, v) in &w {
            assert!(*v < 0.01, "{method} {sweep}: {v} ({w:?})");
        }
        let three = fastsim_differences(method, bound, Flexibility::Three);
        assert!(
            w["comb"] < 0.5 * three["comb"],
            "{method}: blending must close most of the gap"
        );
    }
}

#[test]
#[ignore = "diagnostic listing, run by hand"]
fn list_fastsim_differences() {
    let dir = refdata();
    let rows = read_csv(&dir.join("contact/creep_curves_ab1.csv"));
    for r in rows.iter().filter(|r| r["method"] == "fastsim_ell") {
        let t = fastsim_totals(&reference_input(r, TractionBound::Elliptic, 80)).unwrap();
        let mun = 0.3 * num(r, "FN_N");
        let c = 0.006;
        eprintln!(
            "{} {} {} {}  fx {:+.4} {:+.4}  fy {:+.4} {:+.4}  mz {:+.4} {:+.4}",
            r["sweep"],
            r["cx"],
            r["cy"],
            r["phi_per_m"],
            t.fx / mun,
            num(r, "FX_over_muN"),
            t.fy / mun,
            num(r, "FY_over_muN"),
            t.mz / (mun * c),
            num(r, "MZ_over_muNc"),
        );
    }
}

#[test]
#[ignore = "study: the exact solver on CONTACT's 80 x 80 grid; run with --release --ignored"]
fn exact_against_contact_80x80() {
    use freightdyn_contact::creep::exact::{exact, ExactInput};
    let dir = refdata();
    let rows = read_csv(&dir.join("contact/creep_curves_ab1.csv"));
    let step: usize = std::env::var("FD_STEP")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut worst: HashMap<String, f64> = HashMap::new();
    for r in rows.iter().filter(|r| r["method"] == "exact").step_by(step) {
        let mut inp = ExactInput::new(
            num(r, "a_mm") * 1e-3,
            num(r, "b_mm") * 1e-3,
            num(r, "FN_N"),
            0.3,
            CreepMaterial::equal(82e9, 0.28).unwrap(),
            Creepage {
                longitudinal: num(r, "cx"),
                lateral: num(r, "cy"),
                spin: num(r, "phi_per_m"),
            },
        );
        inp.nx = 80;
        inp.ny = 80;
        inp.tolerance = 1e-6;
        let t0 = std::time::Instant::now();
        let e = exact(&inp).unwrap();
        let mun = 0.3 * num(r, "FN_N");
        let dx = e.totals.fx / mun - num(r, "FX_over_muN");
        let dy = e.totals.fy / mun - num(r, "FY_over_muN");
        let dm = e.totals.mz / (mun * 0.006) - num(r, "MZ_over_muNc");
        eprintln!(
            "{} {} {} {}: dFx {dx:+.2e} dFy {dy:+.2e} dMz {dm:+.2e}  sweeps {} normal {} {:.2}s",
            r["sweep"],
            r["cx"],
            r["cy"],
            r["phi_per_m"],
            e.totals.tangential_iterations,
            e.totals.normal_iterations,
            t0.elapsed().as_secs_f64()
        );
        let w = worst.entry(r["sweep"].clone()).or_insert(0.0);
        *w = w.max(dx.abs()).max(dy.abs());
    }
    eprintln!("exact: worst |dF|/(mu N) per sweep: {worst:?}");
    for (k, v) in &worst {
        assert!(*v < 0.01, "{k}: {v}");
    }
}
