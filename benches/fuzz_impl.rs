//! The fuzz targets and driver shared by the fuzz bench and the `fuzz_sample` test.

use freightdyn_contact::creep::fastsim::{fastsim_totals, FastsimInput, Grid};
use freightdyn_contact::creep::{kalker_coefficients, CreepMaterial, Creepage};
use freightdyn_contact::geometry::grid_len;
use freightdyn_contact::profile::{read_str, Format, ProfileKind, ReadOptions};
use freightdyn_contact::{hertz_relative, ErrorKind};
use freightdyn_core::analysis::modal::critical_speed_plan;
use freightdyn_core::model::plausible::check_plausible;
use freightdyn_core::model::Model;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, items: &[&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
    /// A float from a mix of ordinary, extreme and special values.
    fn float(&mut self) -> f64 {
        match self.below(8) {
            0 => [0.0, -0.0, f64::NAN, f64::INFINITY, -f64::INFINITY][self.below(5)],
            1 => [
                f64::MIN_POSITIVE,
                5e-324,
                f64::MAX,
                -f64::MAX,
                1e-300,
                1e300,
            ][self.below(6)],
            2 => f64::from_bits(self.next()),
            _ => {
                let m = (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
                m * 10f64.powi(self.below(40) as i32 - 20)
            }
        }
    }
}

const TOKENS: &[&str] = &[
    "0",
    "1",
    "-1",
    "30,98",
    "9,12",
    "1e-3",
    "-1e-3",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "abc",
    ",",
    ";",
    "=",
    "\"",
    "!",
    "%",
    "#",
    "\t",
    "point.begin",
    "point.end",
    "header.begin",
    "header.end",
    "type = 0",
    "type = 1",
    "mirror.y = 1",
    "inversion = 1",
    "units.len.f = 0",
    "units.len.f = 1000",
    "ColumnDef=X,Y,A,C",
    "ColumnDef=A,B",
    "XYPoints=5",
    "XYPoints=-1",
    "XYPoints=99999999999999999999",
    "(Sd/Sh/qR)",
    "spline.begin",
    "spline.end",
    "\u{feff}",
    "\u{0}",
    "é",
    "457.2",
];

/// A valid profile of `n` points in mm (a hump), in one of the text layouts.
fn base_profile(rng: &mut Rng, format: Format) -> String {
    let n = 4 + rng.below(60);
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let y = (i as f64 - n as f64 / 2.0) * 0.7;
            (y, 0.01 * y * y)
        })
        .collect();
    let body = |sep: &str| {
        pts.iter()
            .map(|(y, z)| format!("{y}{sep}{z}"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    match format {
        Format::Csv => body(" "),
        Format::Simpack => format!(
            "header.begin\n type = 1\nheader.end\nspline.begin\n point.begin\n{}\n point.end\nspline.end\n",
            body(" ")
        ),
        Format::MiniprofBan => format!(
            "XYPoints={n}\n\"ColumnDef=X,Y\"\n{}\n",
            body(",")
        ),
        Format::MiniprofWhl => format!("XYPoints={n}\n(Sd/Sh/qR)\n{}\n", body(" ")),
    }
}

/// Mutate text: replace, insert or delete tokens, characters or lines, or truncate it.
fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for _ in 0..1 + rng.below(4) {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let k = rng.below(lines.len());
        match rng.below(7) {
            0 => lines[k] = rng.pick(TOKENS).to_string(),
            1 => lines.insert(k, rng.pick(TOKENS).to_string()),
            2 => {
                lines.remove(k);
            }
            3 => {
                let t = rng.pick(TOKENS);
                lines[k] = format!("{} {t}", lines[k]);
            }
            4 => {
                let cut = rng.below(lines.len() + 1);
                lines.truncate(cut);
            }
            5 => {
                let mut bytes = lines[k].clone().into_bytes();
                if !bytes.is_empty() {
                    let i = rng.below(bytes.len());
                    bytes[i] = b" ,;.-e0123456789=\"\t"[rng.below(19)];
                }
                lines[k] = String::from_utf8_lossy(&bytes).into_owned();
            }
            _ => lines[k] = lines[k].replace('.', ","),
        }
    }
    lines.join("\n")
}

#[derive(Default)]
struct Tally {
    inputs: u64,
    ok: u64,
    errors: u64,
    panics: u64,
    nonsense: u64,
}

impl Tally {
    /// Run one input, counting a panic instead of propagating it.
    fn run(&mut self, f: impl FnOnce() -> Result<bool, ErrorKind>) {
        self.inputs += 1;
        match catch_unwind(AssertUnwindSafe(f)) {
            Ok(Ok(true)) => self.ok += 1,
            Ok(Ok(false)) => self.nonsense += 1,
            Ok(Err(ErrorKind::Internal)) => self.panics += 1,
            Ok(Err(_)) => self.errors += 1,
            Err(_) => self.panics += 1,
        }
    }
}

fn profile_target(rng: &mut Rng, format: Format) -> impl FnOnce() -> Result<bool, ErrorKind> {
    let text = if rng.below(10) == 0 {
        (0..rng.below(20))
            .map(|_| rng.pick(TOKENS))
            .collect::<Vec<_>>()
            .join(if rng.below(2) == 0 { " " } else { "\n" })
    } else {
        let base = base_profile(rng, format);
        mutate(rng, &base)
    };
    let kind = match rng.below(3) {
        0 => Some(ProfileKind::Wheel),
        1 => Some(ProfileKind::Rail),
        _ => None,
    };
    let kind = if format == Format::Csv {
        kind.or(Some(ProfileKind::Rail))
    } else {
        kind
    };
    move || match read_str(&text, "fuzz", format, kind, &ReadOptions::default()) {
        Ok(p) => Ok(p.y.iter().chain(&p.z).all(|v| v.is_finite()) && p.len() >= 2),
        Err(e) => Err(e.kind()),
    }
}

const MODEL: &str = r#"
name = "restrained wheelset"

[[bodies]]
name = "ws"
dofs = [{ kind = "lateral", inertia = 1250.0 }, { kind = "yaw", inertia = 700.0 }]

[[elements]]
type = "spring"
name = "ky"
deflection = { "ws.lateral" = 1.0 }
stiffness = 1.0e6

[[elements]]
type = "wheel_rail"
name = "contact"
lateral = { "ws.lateral" = 1.0 }
yaw = { "ws.yaw" = 1.0 }
creep = { f11 = 1.0e7, f22 = 1.0e7 }
conicity = 0.05
rolling_radius = 0.457
contact_half_spacing = 0.75
"#;

const MODEL_TOKENS: &[&str] = &[
    "457.2",
    "0.0",
    "-1.0",
    "1e308",
    "nan",
    "inf",
    "\"x\"",
    "[]",
    "{}",
    "true",
    "1",
    "[[elements]]",
    "[[bodies]]",
    "type = \"damper\"",
    "type = \"nope\"",
    "name = \"ky\"",
    "= 1",
    "\u{0}",
];

fn model_target(rng: &mut Rng) -> impl FnOnce() -> Result<bool, ErrorKind> {
    let mut text = MODEL.to_string();
    for _ in 0..1 + rng.below(3) {
        // Replace a number, or mutate a line.
        let nums: Vec<(usize, usize)> = text
            .match_indices(|c: char| c.is_ascii_digit())
            .map(|(i, _)| {
                let end = text[i..]
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-'))
                    .map_or(text.len(), |e| i + e);
                (i, end)
            })
            .collect();
        if rng.below(2) == 0 && !nums.is_empty() {
            let (a, b) = nums[rng.below(nums.len())];
            let rep = if rng.below(2) == 0 {
                format!("{:e}", rng.float()).replace("NaN", "nan")
            } else {
                rng.pick(MODEL_TOKENS).to_string()
            };
            text.replace_range(a..b, &rep);
        } else {
            text = mutate_model_line(rng, &text);
        }
    }
    move || {
        let model = Model::from_toml(&text).map_err(|e| e.kind())?;
        let warnings = check_plausible(&model).map_err(|e| e.kind())?;
        let compiled = model.compile().map_err(|e| e.kind())?;
        let lin = Default::default();
        let m = compiled.linear_matrices(10.0, &lin).map_err(|e| e.kind())?;
        let ok = warnings.iter().all(|w| !w.is_empty())
            && m.mass.iter().chain(&m.stiffness).all(|v| v.is_finite());
        if !ok && std::env::var("FD_FUZZ_VERBOSE").is_ok() {
            eprintln!("non-finite matrices from the model:\n{text}");
        }
        Ok(ok)
    }
}

fn mutate_model_line(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let k = rng.below(lines.len());
    match rng.below(3) {
        0 => {
            lines.remove(k);
        }
        1 => lines.insert(k, rng.pick(MODEL_TOKENS).to_string()),
        _ => lines[k] = format!("{} {}", lines[k], rng.pick(MODEL_TOKENS)),
    }
    lines.join("\n")
}

fn numeric_target(rng: &mut Rng) -> impl FnOnce() -> Result<bool, ErrorKind> {
    let x: Vec<f64> = (0..8).map(|_| rng.float()).collect();
    let which = rng.below(4);
    let (nx, ny) = (1 + rng.below(64), 1 + rng.below(64));
    move || {
        let r = numeric_case(which, &x, nx, ny);
        if let Ok(false) = r {
            eprintln!("non-finite result: case {which}, inputs {x:?}, grid {nx}x{ny}");
        }
        r
    }
}

fn numeric_case(which: usize, x: &[f64], nx: usize, ny: usize) -> Result<bool, ErrorKind> {
    match which {
        0 => {
            let h = hertz_relative(x[0].abs(), x[1].abs(), x[2].abs(), x[3].abs())
                .map_err(|e| e.kind())?;
            Ok([h.a, h.b, h.max_pressure, h.approach, h.mean_pressure]
                .iter()
                .all(|v| v.is_finite() && *v > 0.0))
        }
        1 => {
            let k = kalker_coefficients(x[0].abs(), x[1].abs().min(1.0)).map_err(|e| e.kind())?;
            Ok([k.c11, k.c22, k.c23, k.c33].iter().all(|v| v.is_finite()))
        }
        2 => {
            let material = CreepMaterial::equal(8.2e10, 0.28).map_err(|e| e.kind())?;
            let c = Creepage {
                longitudinal: x[4] * 1e-3,
                lateral: x[5] * 1e-3,
                spin: x[6],
            };
            let mut inp = FastsimInput::new(0.006, 0.004, 1e5, 0.3, material, c);
            inp.nx = nx;
            inp.ny = ny;
            if x[7].is_sign_negative() {
                inp.grid = Grid::Rectangular { window: x[0] };
            }
            let t = fastsim_totals(&inp).map_err(|e| e.kind())?;
            Ok([t.fx, t.fy, t.mz].iter().all(|v| v.is_finite())
                && t.fx.hypot(t.fy) <= 0.3 * 1e5 * (1.0 + 1e-9))
        }
        _ => {
            let a = grid_len(x[0], x[1], x[2])
                .map(|_| true)
                .map_err(|e| e.kind());
            let b = critical_speed_plan(x[3], x[4], x[5], x[6])
                .map(|_| true)
                .map_err(|e| e.kind());
            a.and(b)
        }
    }
}

/// Run every target with the case count of the environment (see the bench's docs).
pub fn main() {
    let bench = std::env::args().any(|a| a == "--bench");
    let default = if bench { 25_000 } else { 300 };
    let cases: u64 = std::env::var("FD_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    let seed: u64 = std::env::var("FD_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x9E37_79B9_7F4A_7C15);
    // Panics are counted, not printed.
    std::panic::set_hook(Box::new(|_| {}));
    let mut rng = Rng(seed | 1);
    let started = Instant::now();
    let mut total = Tally::default();
    let targets = [
        "profiles: CSV",
        "profiles: SIMPACK",
        "profiles: MiniProf .ban",
        "profiles: MiniProf .whl",
        "TOML model (read, plausibility, compile, matrices)",
        "Hertz, Kalker, FASTSIM, grids",
    ];
    for (t, name) in targets.iter().enumerate() {
        let mut tally = Tally::default();
        for _ in 0..cases {
            match t {
                0 => tally.run(profile_target(&mut rng, Format::Csv)),
                1 => tally.run(profile_target(&mut rng, Format::Simpack)),
                2 => tally.run(profile_target(&mut rng, Format::MiniprofBan)),
                3 => tally.run(profile_target(&mut rng, Format::MiniprofWhl)),
                4 => tally.run(model_target(&mut rng)),
                _ => tally.run(numeric_target(&mut rng)),
            }
        }
        println!(
            "{name:<52} {:>8} inputs {:>8} ok {:>8} errors {:>3} panics {:>3} non-finite",
            tally.inputs, tally.ok, tally.errors, tally.panics, tally.nonsense
        );
        total.inputs += tally.inputs;
        total.ok += tally.ok;
        total.errors += tally.errors;
        total.panics += tally.panics;
        total.nonsense += tally.nonsense;
    }
    let _ = std::panic::take_hook();
    println!(
        "total: {} inputs in {:.1} s, {} ok, {} typed errors, {} panics, {} non-finite results",
        total.inputs,
        started.elapsed().as_secs_f64(),
        total.ok,
        total.errors,
        total.panics,
        total.nonsense
    );
    if total.panics > 0 || total.nonsense > 0 {
        eprintln!("fuzz: FAILED");
        std::process::exit(1);
    }
}
