//! Property/fuzz tests of the profile readers: thousands of random and corrupted inputs must give a
//! profile or an `InvalidProfile`/`InvalidInput` error, never a panic; the prepared profiles and the
//! contact search must not panic on whatever the readers accept.

use freightdyn_contact::geometry::{Geometry, SampledProfile, SearchOptions, Track};
use freightdyn_contact::profile::spline::Smoothing;
use freightdyn_contact::profile::{read_str, Format, ProfileKind, ReadOptions};
use freightdyn_contact::ErrorKind;
use proptest::prelude::*;

fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        (-100.0f64..100.0).prop_map(|v| format!("{v}")),
        (-1e6f64..1e6).prop_map(|v| format!("{v:e}")),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("abc".to_string()),
        Just("point.begin".to_string()),
        Just("point.end".to_string()),
        Just("header.begin".to_string()),
        Just("type = 0".to_string()),
        Just("type = 1".to_string()),
        Just("mirror.y = 1".to_string()),
        Just("inversion = 1".to_string()),
        Just("units.len.f = 0".to_string()),
        Just("ColumnDef=X,Y,A,C".to_string()),
        Just("(Sd/Sh/qR)".to_string()),
        Just("!".to_string()),
        Just("%".to_string()),
        Just(",".to_string()),
        Just("=".to_string()),
        Just("\"".to_string()),
    ]
}

fn line() -> impl Strategy<Value = String> {
    prop::collection::vec(token(), 0..4).prop_map(|t| t.join(" "))
}

/// A plausible profile (a smooth hump in mm) with a few corruptions.
fn numeric_profile() -> impl Strategy<Value = String> {
    (
        4usize..80,
        0.1f64..3.0,
        prop::collection::vec((0usize..80, token()), 0..3),
        any::<bool>(),
    )
        .prop_map(|(n, dy, bad, rev)| {
            let mut lines: Vec<String> = (0..n)
                .map(|i| {
                    let y = (i as f64 - n as f64 / 2.0) * dy;
                    format!("{y} {}", 0.01 * y * y)
                })
                .collect();
            if rev {
                lines.reverse();
            }
            for (k, t) in bad {
                let k = k % lines.len();
                lines[k] = format!("{t} {}", lines[k]);
            }
            lines.join("\n")
        })
}

fn wheel() -> &'static freightdyn_contact::profile::Profile {
    static W: std::sync::OnceLock<freightdyn_contact::profile::Profile> =
        std::sync::OnceLock::new();
    W.get_or_init(|| freightdyn_contact::profile::s1002(Some(1e-3)).unwrap())
}

fn check(text: &str) {
    let opts = ReadOptions::default();
    for (fmt, kind) in [
        (Format::Csv, Some(ProfileKind::Rail)),
        (Format::Csv, Some(ProfileKind::Wheel)),
        (Format::Simpack, None),
        (Format::Simpack, Some(ProfileKind::Rail)),
        (Format::MiniprofBan, None),
        (Format::MiniprofWhl, None),
    ] {
        match read_str(text, "fuzz", fmt, kind, &opts) {
            Ok(p) => {
                let _ = SampledProfile::new(&p, &Smoothing::default(), 1e-4);
                let _ = SampledProfile::new(
                    &p,
                    &Smoothing::Quartic {
                        segment: 0.002,
                        penalty: 1e-6,
                    },
                    2e-4,
                );
                if p.kind == ProfileKind::Rail && fmt == Format::Csv {
                    let w = wheel();
                    let o = SearchOptions {
                        step: 2e-4,
                        ..SearchOptions::default()
                    };
                    if let Ok(g) = Geometry::new(w, w, &p, &p, &Track::default(), &o) {
                        let _ = g.solve(0.001, 0.0);
                    }
                }
            }
            Err(e) => assert!(
                matches!(
                    e.kind(),
                    ErrorKind::InvalidProfile | ErrorKind::InvalidInput
                ),
                "unexpected error kind for {fmt:?}: {e}"
            ),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn random_text_never_panics(lines in prop::collection::vec(line(), 0..30)) {
        check(&lines.join("\n"));
    }

    #[test]
    fn corrupted_numeric_profiles_never_panic(body in numeric_profile()) {
        check(&body);
        let simpack = format!("header.begin\n type = 0\nheader.end\nspline.begin\n point.begin\n{body}\n point.end\nspline.end\n");
        check(&simpack);
    }
}

#[test]
fn corrupted_measured_files_never_panic() {
    let dir =
        std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/profiles");
    let entries = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("test profiles folder {} is missing: {e}", dir.display()));
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut files = 0;
    for e in entries.flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "md") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        files += 1;
        for _ in 0..60 {
            let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
            for _ in 0..(1 + next() % 4) {
                let k = (next() as usize) % l.len().max(1);
                match next() % 5 {
                    0 => l[k] = "NaN NaN".into(),
                    1 => l[k] = "1e300 -1e300".into(),
                    2 => {
                        l.remove(k);
                    }
                    3 => l[k] = l[k].replace('.', ","),
                    _ => {
                        let j = (next() as usize) % l.len().max(1);
                        l.swap(k, j);
                    }
                }
                if l.is_empty() {
                    break;
                }
            }
            check(&l.join("\n"));
        }
    }
    assert!(files > 10);
}
