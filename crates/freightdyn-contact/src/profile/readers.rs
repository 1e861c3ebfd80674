//! Profile file readers: plain CSV / 2-column tables, MiniProf `.ban` / `.whl`, SIMPACK (CONTACT)
//! `.prr` / `.prw`. Formats as described in `tests/data/profiles/README_CONTACT.md` (CONTACT User guide,
//! "Inputs regarding wheel and rail profiles").
//!
//! Every reader returns a validated [`Profile`] in the canonical frame of [`crate::profile`]:
//! 1. numbers are parsed per line (a malformed number names its line);
//! 2. lengths are converted to metres (SIMPACK: `units.len.f`, user units per metre; MiniProf:
//!    millimetres; CSV: [`ReadOptions::length_unit`], metres per file unit);
//! 3. the file's own SIMPACK options are applied: `shift.y/z` (in file units), then `mirror.y`,
//!    `mirror.z`, `inversion` (point order);
//! 4. the caller's options: `mirror_y` (explicit), `mirror_z` ([`MirrorZ::Auto`] flips z when the
//!    side faces point the wrong way: a rail's ends must lie below its top, a wheel's ends must have
//!    a smaller radius than its flange tip), then wheels whose flange tip lies on the field side of
//!    the profile's middle are mirrored in y automatically (`auto_mirror_wheel`);
//! 5. points are re-ordered to run from the track-centre side to the field side;
//! 6. [`Profile::new`] validates the result (finite, ≥ 4 points, plausible extent, no duplicates,
//!    no self-intersection).

// `!(a > b)` is deliberate: it also rejects NaN; index loops mirror the matrix formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use super::{min_max, Profile, ProfileKind};
use crate::error::{ContactError, Result};
use std::path::Path;

/// How to treat the sign of z when reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MirrorZ {
    /// Detect from the side faces (CONTACT's default).
    #[default]
    Auto,
    /// Always flip z.
    Yes,
    /// Never flip z.
    No,
}

/// File formats known to [`read_str`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Plain table: two or more numbers per line (y, z, ...), separated by commas, semicolons,
    /// tabs or spaces; `#`, `!` and `%` start comments; non-numeric lines before the first point
    /// are a header.
    Csv,
    /// SIMPACK `.prr` / `.prw` (as used by CONTACT).
    Simpack,
    /// MiniProf rail `.ban`.
    MiniprofBan,
    /// MiniProf wheel `.whl`.
    MiniprofWhl,
}

impl Format {
    /// Format and kind implied by a file extension (case-insensitive): `prr` rail, `prw` wheel,
    /// `ban` rail, `whl` wheel, anything else a plain table of unknown kind.
    pub fn from_extension(ext: &str) -> (Format, Option<ProfileKind>) {
        match ext.to_ascii_lowercase().as_str() {
            "prr" => (Format::Simpack, Some(ProfileKind::Rail)),
            "prw" => (Format::Simpack, Some(ProfileKind::Wheel)),
            "ban" => (Format::MiniprofBan, Some(ProfileKind::Rail)),
            "whl" => (Format::MiniprofWhl, Some(ProfileKind::Wheel)),
            _ => (Format::Csv, None),
        }
    }
}

/// Options of the readers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReadOptions {
    /// CSV only: metres per file length unit (1e-3 for mm, 0.0254 for inches, 1 for m) \[m\].
    pub length_unit: f64,
    /// Mirror y (after the file's own options).
    pub mirror_y: bool,
    /// z orientation.
    pub mirror_z: MirrorZ,
    /// Mirror a wheel in y when its flange tip lies on the field side (default true).
    pub auto_mirror_wheel: bool,
    /// Rails: the cant is already built into the profile (do not rotate it by the track cant).
    /// SIMPACK files whose comment contains "already canted" set this too.
    pub canted: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            length_unit: 1e-3,
            mirror_y: false,
            mirror_z: MirrorZ::Auto,
            auto_mirror_wheel: true,
            canted: false,
        }
    }
}

fn err(name: &str, msg: String) -> ContactError {
    ContactError::InvalidProfile(format!("'{name}': {msg}"))
}

/// Whether a data line uses the comma as its decimal mark (`30,98 9,12` or `30,98;9,12`): fields
/// separated by blanks or semicolons of which one has a comma between two digits. Read with the
/// comma as a separator such a line gives wrong numbers silently (y = 30, z = 98 for
/// y = 30.98 mm, z = 9.12 mm), so the readers refuse it.
fn decimal_comma(line: &str) -> bool {
    let fields: Vec<&str> = line
        .split(|c: char| c == ';' || c.is_whitespace())
        .filter(|f| !f.is_empty())
        .collect();
    fields.len() >= 2
        && fields.iter().any(|f| {
            let b = f.as_bytes();
            b.windows(3)
                .any(|w| w[0].is_ascii_digit() && w[1] == b',' && w[2].is_ascii_digit())
        })
}

fn decimal_comma_error(name: &str, line: usize, text: &str) -> ContactError {
    err(
        name,
        format!(
            "line {line}: '{}' looks like decimal commas; write the decimal mark as '.' \
             (separators: blanks, ',' or ';')",
            text.trim()
        ),
    )
}

/// Parse the numbers of a line; `None` when a token is not a number.
fn numbers(line: &str) -> Option<Vec<f64>> {
    let mut out = Vec::new();
    for tok in line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()) {
        if tok.is_empty() {
            continue;
        }
        out.push(tok.parse::<f64>().ok()?);
    }
    Some(out)
}

/// MiniProf data lines: the leading numbers; trailing text (a comment) is ignored once two
/// numbers have been read.
fn leading_numbers(line: &str) -> Option<Vec<f64>> {
    let mut out = Vec::new();
    for tok in line.split(|c: char| c == ',' || c == ';' || c.is_whitespace()) {
        if tok.is_empty() {
            continue;
        }
        match tok.parse::<f64>() {
            Ok(v) => out.push(v),
            Err(_) if out.len() >= 2 => break,
            Err(_) => return None,
        }
    }
    Some(out)
}

/// The point count a MiniProf header announces (`XYPoints=N`), if the line is that header.
fn xy_points(name: &str, line: usize, key: &str, value: &str) -> Result<Option<usize>> {
    if !key.trim().eq_ignore_ascii_case("xypoints") {
        return Ok(None);
    }
    value.trim().parse::<usize>().map(Some).map_err(|_| {
        err(
            name,
            format!("line {line}: XYPoints = '{}' is not a count", value.trim()),
        )
    })
}

/// Refuse a file with fewer points than its `XYPoints` header announces (a truncated file). More
/// points than announced are accepted: measured files of the CONTACT distribution have them
/// (`avg_low2.ban`: 526 points under a header of 525).
fn check_count(name: &str, announced: Option<usize>, read: usize) -> Result<()> {
    match announced {
        Some(n) if n > read => Err(err(
            name,
            format!(
                "the XYPoints header announces {n} points, the file holds {read} (truncated or \
                 edited file?)"
            ),
        )),
        _ => Ok(()),
    }
}

fn strip_comment(line: &str) -> &str {
    let cut = line.find(['#', '!', '%']).unwrap_or(line.len());
    line[..cut].trim()
}

/// Raw points with their source lines, in file units.
struct Raw {
    y: Vec<f64>,
    z: Vec<f64>,
    lines: Vec<usize>,
}

impl Raw {
    fn new() -> Raw {
        Raw {
            y: Vec::new(),
            z: Vec::new(),
            lines: Vec::new(),
        }
    }
    fn push(&mut self, y: f64, z: f64, line: usize) {
        self.y.push(y);
        self.z.push(z);
        self.lines.push(line);
    }
}

fn data_point(name: &str, nums: &[f64], line: usize, iy: usize, iz: usize) -> Result<(f64, f64)> {
    let need = iy.max(iz) + 1;
    if nums.len() < need {
        return Err(err(
            name,
            format!(
                "line {line}: {} number(s), at least {need} expected",
                nums.len()
            ),
        ));
    }
    Ok((nums[iy], nums[iz]))
}

/// Read a plain table (see [`Format::Csv`]); `kind` must be given.
pub fn read_csv(text: &str, name: &str, kind: ProfileKind, opts: &ReadOptions) -> Result<Profile> {
    let unit = opts.length_unit;
    if !(unit.is_finite() && unit > 0.0) {
        return Err(ContactError::InvalidInput {
            name: "length_unit",
            value: unit,
            reason: "must be finite and > 0 (metres per file unit)",
        });
    }
    let mut raw = Raw::new();
    for (k, line) in text.lines().enumerate() {
        let l = strip_comment(line);
        if l.is_empty() {
            continue;
        }
        if decimal_comma(l) {
            return Err(decimal_comma_error(name, k + 1, l));
        }
        match numbers(l) {
            Some(v) if !v.is_empty() => {
                let (y, z) = data_point(name, &v, k + 1, 0, 1)?;
                raw.push(y, z, k + 1);
            }
            _ if raw.y.is_empty() => {} // header
            _ => {
                return Err(err(
                    name,
                    format!("line {}: not a row of numbers: '{}'", k + 1, line.trim()),
                ))
            }
        }
    }
    finish(raw, name, kind, unit, opts, false)
}

/// Read a SIMPACK `.prr` / `.prw` file. `expected` (when given) must match the file's `type`.
pub fn read_simpack(
    text: &str,
    name: &str,
    expected: Option<ProfileKind>,
    opts: &ReadOptions,
) -> Result<Profile> {
    let mut kind: Option<ProfileKind> = None;
    let mut unit_f = 1000.0; // SIMPACK default: user unit mm
    let (mut mirror_y, mut mirror_z, mut inversion) = (false, false, false);
    let (mut shift_y, mut shift_z) = (0.0, 0.0);
    let mut canted = opts.canted;
    let mut raw = Raw::new();
    let mut in_points = false;
    let mut saw_points = false;
    let mut in_header = false;
    for (k, line) in text.lines().enumerate() {
        let ln = k + 1;
        let t = line.trim();
        if t.starts_with('!') || t.starts_with('%') || t.is_empty() {
            continue;
        }
        let l = strip_comment(t);
        if l.is_empty() {
            continue;
        }
        let lower = l.to_ascii_lowercase();
        if lower == "point.begin" {
            in_points = true;
            saw_points = true;
            continue;
        }
        if lower == "point.end" {
            in_points = false;
            continue;
        }
        if in_points {
            let v = numbers(l)
                .ok_or_else(|| err(name, format!("line {ln}: not a row of numbers: '{t}'")))?;
            let (y, z) = data_point(name, &v, ln, 0, 1)?;
            raw.push(y, z, ln);
            continue;
        }
        match lower.as_str() {
            "header.begin" => in_header = true,
            "header.end" => in_header = false,
            _ => {}
        }
        if let Some((key, value)) = l.split_once('=') {
            let key = key.trim().to_ascii_lowercase();
            let value = value.trim();
            let num = || -> Result<f64> {
                value.parse::<f64>().map_err(|_| {
                    err(
                        name,
                        format!("line {ln}: {key} = '{value}' is not a number"),
                    )
                })
            };
            match key.as_str() {
                "type" if in_header => {
                    kind = Some(match num()? as i64 {
                        0 => ProfileKind::Rail,
                        1 => ProfileKind::Wheel,
                        _ => {
                            return Err(err(
                                name,
                                format!("line {ln}: type = {value}: must be 0 (rail) or 1 (wheel)"),
                            ))
                        }
                    })
                }
                "units.len.f" => unit_f = num()?,
                "mirror.y" => mirror_y = num()? != 0.0,
                "mirror.z" => mirror_z = num()? != 0.0,
                "inversion" => inversion = num()? != 0.0,
                "shift.y" => shift_y = num()?,
                "shift.z" => shift_z = num()?,
                "comment" if value.to_ascii_lowercase().contains("already canted") => canted = true,
                _ => {}
            }
        }
    }
    if !saw_points {
        return Err(err(name, "no point.begin ... point.end block".into()));
    }
    if in_points {
        return Err(err(name, "point.begin without point.end".into()));
    }
    if !(unit_f.is_finite() && unit_f > 0.0) {
        return Err(err(name, format!("units.len.f = {unit_f} must be > 0")));
    }
    let kind = match (kind, expected) {
        (Some(k), Some(e)) if k != e => {
            return Err(err(
                name,
                format!(
                    "file says it is a {} profile, a {} was expected",
                    k.name(),
                    e.name()
                ),
            ))
        }
        (Some(k), _) => k,
        (None, Some(e)) => e,
        (None, None) => return Err(err(name, "no header type (0 = rail, 1 = wheel)".into())),
    };
    for i in 0..raw.y.len() {
        raw.y[i] += shift_y;
        raw.z[i] += shift_z;
        if mirror_y {
            raw.y[i] = -raw.y[i];
        }
        if mirror_z {
            raw.z[i] = -raw.z[i];
        }
    }
    if inversion {
        raw.y.reverse();
        raw.z.reverse();
        raw.lines.reverse();
    }
    let o = ReadOptions { canted, ..*opts };
    finish(raw, name, kind, 1.0 / unit_f, &o, true)
}

/// Read a MiniProf rail `.ban` file (columns named by `ColumnDef`, X lateral, Y vertical, mm).
pub fn read_miniprof_ban(text: &str, name: &str, opts: &ReadOptions) -> Result<Profile> {
    let (mut iy, mut iz) = (0usize, 1usize);
    let mut announced = None;
    let mut raw = Raw::new();
    for (k, line) in text.lines().enumerate() {
        let ln = k + 1;
        let raw_t = line.trim();
        // MiniProf: a line starting with `"` is a (quoted) header line; elsewhere `"` starts a comment
        let t = if raw_t.starts_with('"') {
            raw_t.trim_matches('"')
        } else {
            raw_t.split('"').next().unwrap_or("").trim()
        };
        if t.is_empty() {
            continue;
        }
        if let Some((key, value)) = t.split_once('=') {
            if !raw.y.is_empty() {
                return Err(err(
                    name,
                    format!("line {ln}: header line '{t}' after the points"),
                ));
            }
            if let Some(n) = xy_points(name, ln, key, value)? {
                announced = Some(n);
            }
            if key.trim().eq_ignore_ascii_case("columndef") {
                let cols: Vec<String> = value
                    .split(',')
                    .map(|c| c.trim().to_ascii_uppercase())
                    .collect();
                iy = cols
                    .iter()
                    .position(|c| c == "X")
                    .ok_or_else(|| err(name, format!("line {ln}: ColumnDef has no X column")))?;
                iz = cols
                    .iter()
                    .position(|c| c == "Y")
                    .ok_or_else(|| err(name, format!("line {ln}: ColumnDef has no Y column")))?;
            }
            continue;
        }
        if decimal_comma(t) {
            return Err(decimal_comma_error(name, ln, t));
        }
        let v = leading_numbers(t)
            .ok_or_else(|| err(name, format!("line {ln}: not a row of numbers: '{t}'")))?;
        let (y, z) = data_point(name, &v, ln, iy, iz)?;
        raw.push(y, z, ln);
    }
    check_count(name, announced, raw.y.len())?;
    finish(raw, name, ProfileKind::Rail, 1e-3, opts, false)
}

/// Read a MiniProf wheel `.whl` file: header lines up to the `(Sd/Sh/qR)` marker, then points
/// (lateral, vertical, \[extra\]) in mm.
pub fn read_miniprof_whl(text: &str, name: &str, opts: &ReadOptions) -> Result<Profile> {
    let mut raw = Raw::new();
    let has_marker = text.contains("(Sd/Sh/qR)");
    let mut in_data = !has_marker;
    let mut announced = None;
    for (k, line) in text.lines().enumerate() {
        let ln = k + 1;
        let t = line.trim();
        if let Some((key, value)) = t.trim_matches('"').split_once('=') {
            if raw.y.is_empty() {
                if let Some(n) = xy_points(name, ln, key, value)? {
                    announced = Some(n);
                }
            }
        }
        if !in_data {
            if t.contains("(Sd/Sh/qR)") {
                in_data = true;
            }
            continue;
        }
        let t = t.trim_start_matches('"');
        let t = t.split('"').next().unwrap_or("").trim();
        if t.is_empty() {
            continue;
        }
        if decimal_comma(t) {
            return Err(decimal_comma_error(name, ln, t));
        }
        match leading_numbers(t) {
            Some(v) if !v.is_empty() => {
                let (y, z) = data_point(name, &v, ln, 0, 1)?;
                raw.push(y, z, ln);
            }
            _ if !has_marker && raw.y.is_empty() => {} // header of a file without the marker
            _ => return Err(err(name, format!("line {ln}: not a row of numbers: '{t}'"))),
        }
    }
    check_count(name, announced, raw.y.len())?;
    finish(raw, name, ProfileKind::Wheel, 1e-3, opts, false)
}

/// Read profile text in the given format.
pub fn read_str(
    text: &str,
    name: &str,
    format: Format,
    kind: Option<ProfileKind>,
    opts: &ReadOptions,
) -> Result<Profile> {
    match format {
        Format::Csv => {
            let kind = kind.ok_or_else(|| {
                err(
                    name,
                    "a plain table needs the profile kind (wheel or rail)".into(),
                )
            })?;
            read_csv(text, name, kind, opts)
        }
        Format::Simpack => read_simpack(text, name, kind, opts),
        Format::MiniprofBan => read_miniprof_ban(text, name, opts),
        Format::MiniprofWhl => read_miniprof_whl(text, name, opts),
    }
}

/// Read a profile file, choosing the format by its extension ([`Format::from_extension`]).
pub fn read_path(path: &Path, kind: Option<ProfileKind>, opts: &ReadOptions) -> Result<Profile> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    let bytes = std::fs::read(path)
        .map_err(|e| err(&name, format!("cannot read {}: {e}", path.display())))?;
    let text = String::from_utf8_lossy(&bytes);
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (format, implied) = Format::from_extension(&ext);
    if let (Some(i), Some(k)) = (implied, kind) {
        if i != k {
            return Err(err(
                &name,
                format!(
                    "the extension .{ext} means a {} profile, a {} was asked for",
                    i.name(),
                    k.name()
                ),
            ));
        }
    }
    read_str(&text, &name, format, kind.or(implied), opts)
}

/// Units, orientation, ordering and validation shared by the readers.
fn finish(
    raw: Raw,
    name: &str,
    kind: ProfileKind,
    unit: f64,
    opts: &ReadOptions,
    _simpack: bool,
) -> Result<Profile> {
    if raw.y.is_empty() {
        return Err(err(name, "no points".into()));
    }
    let Raw {
        mut y,
        mut z,
        mut lines,
    } = raw;
    for v in y.iter_mut().chain(z.iter_mut()) {
        *v *= unit;
    }
    if opts.mirror_y {
        y.iter_mut().for_each(|v| *v = -*v);
    }
    let flip_z = match opts.mirror_z {
        MirrorZ::Yes => true,
        MirrorZ::No => false,
        MirrorZ::Auto => z_points_wrong_way(kind, &z),
    };
    if flip_z {
        z.iter_mut().for_each(|v| *v = -*v);
    }
    if kind == ProfileKind::Wheel
        && opts.auto_mirror_wheel
        && y.iter().chain(z.iter()).all(|v| v.is_finite())
    {
        let tip = (0..z.len()).fold(0, |b, i| if z[i] > z[b] { i } else { b });
        let (ymin, ymax) = min_max(&y);
        if y[tip] > 0.5 * (ymin + ymax) {
            y.iter_mut().for_each(|v| *v = -*v);
        }
    }
    if let (Some(&first), Some(&last)) = (y.first(), y.last()) {
        if first > last {
            y.reverse();
            z.reverse();
            lines.reverse();
        }
    }
    let mut p = Profile::new(kind, name, y, z, Some(lines))?;
    p.canted = kind == ProfileKind::Rail && opts.canted;
    if kind == ProfileKind::Wheel {
        p.flange_back = None;
    }
    Ok(p)
}

/// Side-face test of CONTACT: a rail's end points lie below (larger z than) the middle of its
/// z range, a wheel's end points have a smaller radius (smaller z) than the middle of its range.
fn z_points_wrong_way(kind: ProfileKind, z: &[f64]) -> bool {
    let (Some(&a), Some(&b)) = (z.first(), z.last()) else {
        return false;
    };
    let (lo, hi) = min_max(z);
    if !(lo.is_finite() && hi.is_finite()) {
        return false;
    }
    let ends = 0.5 * (a + b);
    let mid = 0.5 * (lo + hi);
    match kind {
        ProfileKind::Rail => ends < mid,
        ProfileKind::Wheel => ends > mid,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PRR: &str = "header.begin\n type = 0\nheader.end\nspline.begin\n units.len.f = 1000.\n point.begin\n ! c\n-10 5\n-5 0.5\n0 0\n5 0.5\n10 5\n point.end\nspline.end\n";

    #[test]
    fn simpack_rail_reads_in_metres() {
        let p = read_simpack(
            PRR,
            "t.prr",
            Some(ProfileKind::Rail),
            &ReadOptions::default(),
        )
        .unwrap();
        assert_eq!(p.len(), 5);
        assert!((p.y[0] + 0.010).abs() < 1e-15 && (p.z[0] - 0.005).abs() < 1e-15);
        assert_eq!(p.lines[0], 8);
    }

    #[test]
    fn simpack_mirror_and_inversion() {
        let t = PRR.replace(
            "units.len.f = 1000.",
            "units.len.f = 1000.\n mirror.y = 1\n inversion = 1",
        );
        let p = read_simpack(&t, "t.prr", None, &ReadOptions::default()).unwrap();
        // mirrored, reversed, then re-ordered from the centre side: same symmetric profile
        assert!((p.y[0] + 0.010).abs() < 1e-15);
        assert_eq!(p.lines[0], 14);
    }

    #[test]
    fn simpack_malformed_lines_are_named() {
        let t = PRR.replace("5 0.5\n10 5", "5 abc\n10 5");
        let e = read_simpack(&t, "t.prr", None, &ReadOptions::default()).unwrap_err();
        assert!(e.to_string().contains("line 11"), "{e}");
        let t = PRR.replace("type = 0", "type = 1");
        assert!(read_simpack(
            &t,
            "t.prr",
            Some(ProfileKind::Rail),
            &ReadOptions::default()
        )
        .is_err());
        let t = PRR.replace(" point.end\n", "");
        assert!(read_simpack(&t, "t.prr", None, &ReadOptions::default()).is_err());
    }

    #[test]
    fn csv_units_and_auto_z() {
        let t = "y,z\n-0.01,-0.005\n-0.005,-0.0005\n0,0\n0.005,-0.0005\n0.01,-0.005\n";
        let p = read_csv(
            t,
            "t.csv",
            ProfileKind::Rail,
            &ReadOptions {
                length_unit: 1.0,
                ..Default::default()
            },
        )
        .unwrap();
        // z was up: auto-flipped so the ends lie below the top
        assert!(p.z[0] > p.z[2]);
        let e = read_csv(
            t,
            "t.csv",
            ProfileKind::Rail,
            &ReadOptions {
                length_unit: 1000.0,
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("unit"), "{e}");
        let e = read_csv(
            "1 2\n3 4\nx y\n",
            "t.csv",
            ProfileKind::Rail,
            &ReadOptions::default(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
    }

    #[test]
    fn miniprof_formats() {
        let ban = "Filename=x\n\"ColumnDef=X,Y,A,C\"\n-10,-5,0,0\n-5,-0.5,0,0\n0,0,0,0\n5,-0.5,0,0\n10,-5,0,0\n";
        let p = read_miniprof_ban(ban, "t.ban", &ReadOptions::default()).unwrap();
        assert!(p.z[0] > 0.004);
        let whl = "#MINIWHEELPROF\nname\n\"32.58 37.11 14.71\n(Sd/Sh/qR)\n\n0 -20\n2 10\n10 28\n20 10\n40 0\n80 -2\n";
        let w = read_miniprof_whl(whl, "t.whl", &ReadOptions::default()).unwrap();
        // the flange (largest z) lies on the track-centre side (small y)
        let tip = w.anchor();
        assert!(w.y[tip] < 0.5 * (w.y[0] + w.y[w.len() - 1]));
        assert_eq!(w.kind, ProfileKind::Wheel);
    }

    #[test]
    fn decimal_commas_are_refused_in_every_text_format() {
        let o = ReadOptions::default();
        for line in ["30,98 9,12", "30,98;9,12", "-1,5\t2,25"] {
            let ban = format!("\"ColumnDef=X,Y\"\n-10,-5\n{line}\n");
            let e = read_miniprof_ban(&ban, "t.ban", &o)
                .unwrap_err()
                .to_string();
            assert!(e.contains("decimal commas"), "{e}");
            let whl = format!("(Sd/Sh/qR)\n0 -20\n{line}\n");
            let e = read_miniprof_whl(&whl, "t.whl", &o)
                .unwrap_err()
                .to_string();
            assert!(e.contains("decimal commas"), "{e}");
            let csv = format!("0 0\n{line}\n");
            let e = read_csv(&csv, "t.csv", ProfileKind::Rail, &o)
                .unwrap_err()
                .to_string();
            assert!(e.contains("decimal commas"), "{e}");
        }
        // Commas as separators (with or without blanks) stay accepted.
        assert!(!decimal_comma("-10, -5, 0, 0"));
        assert!(!decimal_comma("-10,-5,0,0"));
        assert!(!decimal_comma("1.5 2.5"));
    }

    #[test]
    fn fewer_points_than_the_xypoints_header_are_refused() {
        let o = ReadOptions::default();
        let pts = "-10,-5,0,0\n-5,-0.5,0,0\n0,0,0,0\n5,-0.5,0,0\n10,-5,0,0\n";
        // More points than announced are read (measured files have them).
        let more = format!("XYPoints=4\n\"ColumnDef=X,Y,A,C\"\n{pts}");
        assert_eq!(read_miniprof_ban(&more, "t.ban", &o).unwrap().len(), 5);
        for n in [6usize, 100] {
            let ban = format!("XYPoints={n}\n\"ColumnDef=X,Y,A,C\"\n{pts}");
            let e = read_miniprof_ban(&ban, "t.ban", &o)
                .unwrap_err()
                .to_string();
            assert!(
                e.contains(&format!("announces {n} points, the file holds 5")),
                "{e}"
            );
        }
        let ban = format!("XYPoints=5\n\"ColumnDef=X,Y,A,C\"\n{pts}");
        assert_eq!(read_miniprof_ban(&ban, "t.ban", &o).unwrap().len(), 5);
        let whl = "XYPoints=9\n(Sd/Sh/qR)\n0 -20\n2 10\n10 28\n20 10\n40 0\n80 -2\n";
        let e = read_miniprof_whl(whl, "t.whl", &o).unwrap_err().to_string();
        assert!(e.contains("announces 9 points, the file holds 6"), "{e}");
    }
}
