//! IES LM-63 reader (1986, 1991, 1995, 2002, 2019). See docs/conventions.md for the C/γ frame and the
//! length axis; everything the reader decides is written there or in the comments below.
//!
//! Layout of a file (ANSI/IES LM-63-19 §5; LM-63-02 §5; I. Ashdown, *Parsing the IESNA LM-63
//! Photometric Data File*, 1998, for 1986–1995):
//!
//! ```text
//! IESNA:LM-63-2002              version line (absent in 1986 files: the first line is already text)
//! [KEYWORD] value               keyword lines, [MORE] continues the previous keyword (1986: free text)
//! TILT=NONE | INCLUDE | <file>  then, for INCLUDE: geometry, pair count, angles, multiplying factors
//! lamps lm/lamp multiplier nV nH type units width length height
//! ballast-factor  (1986/1991: ballast-lamp photometric factor | 1995/2002: future use |
//!                  2019: file-generation type)  input-watts
//! nV vertical angles, nH horizontal angles, nH × nV candela values (one row per horizontal angle)
//! ```
//!
//! After the TILT line the file is a token stream: values are separated by spaces, tabs, commas or
//! line breaks anywhere (LM-63-02 §3 "Delimiter"). Every token keeps its line and its 1-based index in
//! the stream, so an error reads `line 12, token 7: number of vertical angles is 0.5, expected a
//! positive integer`.
//!
//! Decisions (the evidence is in the report that came with this file and in docs/conventions.md):
//! - Candela = file value × candela multiplier × ballast factor (× ballast-lamp photometric factor in
//!   1986/1991 files only: LM-63-1995 and -2002 name that field "future use", and LM-63-2019 reuses it
//!   for the file-generation type, which is never a multiplier).
//! - `lamp_flux_lm` = lamps × lumens/lamp; `stated_flux_lm` = lamps × lumens/lamp × ballast factor
//!   (× the 1986/1991 ballast-lamp factor). The candela multiplier is *not* in the stated flux: it
//!   scales the candela table (real files use it to turn a cd/klm table into cd, e.g. multiplier 1.75
//!   with 1750 lm/lamp, 4.1 with 4100 lm), not the lamps' flux. Absolute photometry (lumens/lamp −1)
//!   states no flux.
//! - TILT=INCLUDE: the table is read into [`super::TiltTable`] (`Photometry::tilt`, also in `metadata`
//!   as `TILT_GEOMETRY`, `TILT_ANGLES`, `TILT_FACTORS`) with a warning saying how it applies: the
//!   candela values are the luminaire's aimed straight down, and a luminaire tilted by t from straight
//!   down has them multiplied by the factor at t (`Luminaire::tilt_factor`; docs/conventions.md "Lamp
//!   tilt"). TILT=<file>: a warning, read as untilted (the separate file is not read).
//! - Type C (1) is read as is: IES horizontal angle = model C (both counter-clockwise, LM-63-02 §3).
//!   Type B (2) and type A (3) are resampled onto a type C grid ([`type_b_to_c`], [`type_a_to_c`]).

use super::{
    LampSet, LengthAxis, LuminousOpening, OpeningShape, ParseError, Photometry, Symmetry, cgamma_to_direction,
    expand_symmetry,
};

/// Largest number of vertical angles accepted (0.1° steps over 0–180°).
pub const MAX_VERTICAL_ANGLES: usize = 1801;
/// Largest number of horizontal angles accepted (0.1° steps over 0–360°).
pub const MAX_HORIZONTAL_ANGLES: usize = 3601;
/// Largest number of tilt angle/factor pairs accepted.
pub const MAX_TILT_PAIRS: usize = 3601;

/// Largest |intensity| accepted, cd (the brightest searchlights reach ~1e9 cd; beyond this the
/// integrated flux of a table could overflow).
pub const MAX_CANDELA: f64 = 1e15;

/// Largest lamp-tilt multiplying factor accepted (TILT=INCLUDE; the factors applied to a tilted
/// luminaire's intensities are near 1 in real files, and MAX_CANDELA × this stays finite in every sum).
pub const MAX_TILT_FACTOR: f64 = 1000.0;

/// Feet → metres (units type 1).
const FEET: f64 = 0.3048;
/// Largest luminous opening size, metres (1 km; the EULUMDAT reader's limit is 1e6 mm).
const MAX_OPENING_M: f64 = 1e3;

/// One value of the number stream after the TILT line.
#[derive(Debug, Clone, Copy)]
struct Token<'a> {
    text: &'a str,
    line: usize,
    index: usize,
}

/// The number stream: tokens with their line and 1-based index.
struct Stream<'a> {
    tokens: Vec<Token<'a>>,
    pos: usize,
    last_line: usize,
}

impl<'a> Stream<'a> {
    /// Splits `text` (which starts on line `first_line`) at spaces, tabs, commas and line breaks
    /// (`\r\n`, `\n` or a lone `\r`).
    fn new(text: &'a str, first_line: usize) -> Stream<'a> {
        let mut tokens = Vec::new();
        let mut line = first_line;
        let mut start: Option<usize> = None;
        let bytes = text.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let b = bytes[i];
            // (also form feed, vertical tab, NUL padding and the DOS end-of-file mark Ctrl-Z of old files)
            let sep = matches!(b, b' ' | b'\t' | b',' | b'\n' | b'\r' | 0x0c | 0x0b | 0x00 | 0x1a);
            if sep {
                if let Some(s) = start.take() {
                    tokens.push(Token { text: &text[s..i], line, index: tokens.len() + 1 });
                }
                if b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n')) {
                    line += 1;
                }
            } else if start.is_none() {
                start = Some(i);
            }
            i += 1;
        }
        if let Some(s) = start {
            tokens.push(Token { text: &text[s..], line, index: tokens.len() + 1 });
        }
        // errors about a missing value name the last line that has one (or the TILT line)
        let last_line = tokens.last().map(|t| t.line).unwrap_or(first_line.saturating_sub(1).max(1));
        Stream { tokens, pos: 0, last_line }
    }

    fn remaining(&self) -> usize {
        self.tokens.len() - self.pos
    }

    fn next(&mut self, field: &str) -> Result<Token<'a>, ParseError> {
        match self.tokens.get(self.pos) {
            Some(t) => {
                self.pos += 1;
                Ok(*t)
            }
            None => Err(ParseError::at_token(
                self.last_line,
                self.tokens.len() + 1,
                format!("the file ends before {field} (truncated file?)"),
            )),
        }
    }

    /// A finite number.
    fn number(&mut self, field: &str) -> Result<(f64, Token<'a>), ParseError> {
        let t = self.next(field)?;
        Ok((parse_number(&t, field)?, t))
    }

    /// A positive integer count no larger than `max` (integers written as floats, "3.0", are fine:
    /// LM-63-1986 allows them).
    fn count(&mut self, field: &str, max: usize) -> Result<(usize, Token<'a>), ParseError> {
        let (v, t) = self.number(field)?;
        if v < 1.0 || (v - v.round()).abs() > 1e-9 {
            return Err(err(&t, format!("{field} is {}, expected a positive integer", t.text)));
        }
        if v > max as f64 {
            return Err(err(&t, format!("{field} is {}, expected at most {max}", t.text)));
        }
        Ok((v.round() as usize, t))
    }

    /// An integer code from `allowed`.
    fn code(&mut self, field: &str, allowed: &[i64], meaning: &str) -> Result<(i64, Token<'a>), ParseError> {
        let (v, t) = self.number(field)?;
        let r = v.round();
        if (v - r).abs() > 1e-9 || !allowed.contains(&(r as i64)) {
            return Err(err(&t, format!("{field} is {}, expected {meaning}", t.text)));
        }
        Ok((r as i64, t))
    }
}

fn err(t: &Token, msg: String) -> ParseError {
    ParseError::at_token(t.line, t.index, msg)
}

/// A decimal number (`12`, `-.5`, `5.`, `1.2E+03`); words, NaN and infinities are errors.
fn parse_number(t: &Token, field: &str) -> Result<f64, ParseError> {
    let s = t.text;
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(err(t, format!("{field} is {s}, which is not a finite number"))),
        Err(_) => Err(err(t, format!("{field} is '{}', expected a number", shorten(s)))),
    }
}

fn shorten(s: &str) -> String {
    if s.chars().count() > 40 { format!("{}…", s.chars().take(40).collect::<String>()) } else { s.to_string() }
}

/// The LM-63 revision a version line names (1986 when there is none).
fn version_year(version_line: Option<&str>, warnings: &mut Vec<String>) -> u16 {
    let Some(v) = version_line else { return 1986 };
    let u = v.to_ascii_uppercase();
    if u.contains("2019") {
        2019
    } else if u.contains("2002") || u.contains("-02") {
        2002
    } else if u.contains("1995") || u.contains("-95") {
        1995
    } else if u.contains("91") {
        1991
    } else if u.contains("1986") {
        1986
    } else {
        warnings.push(format!("unknown version line '{}': read by the LM-63-2002 rules", shorten(v)));
        2002
    }
}

/// Splits text into lines (`\r\n`, `\n` or a lone `\r`), each with its byte range.
fn lines(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut s = 0;
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'\n' || b[i] == b'\r' {
            out.push((s, i));
            if b[i] == b'\r' && b.get(i + 1) == Some(&b'\n') {
                i += 1;
            }
            s = i + 1;
        }
        i += 1;
    }
    if s < b.len() {
        out.push((s, b.len()));
    }
    out
}

/// Parses an IES LM-63 file (1986, 1991, 1995, 2002, 2019).
pub fn parse(bytes: &[u8]) -> Result<Photometry, ParseError> {
    // Text: UTF-16, UTF-8 or Windows-1252 (photometry::text, which both readers share).
    let text = super::text::decode(bytes);
    let text = text.as_str();
    let mut warnings = Vec::new();
    let line_spans = lines(text);
    if line_spans.iter().all(|&(s, e)| text[s..e].trim().is_empty()) {
        return Err(ParseError::new(0, "the file is empty"));
    }

    // --- version line and keyword section -------------------------------------------------------
    let mut li = 0;
    while li < line_spans.len() && text[line_spans[li].0..line_spans[li].1].trim().is_empty() {
        li += 1;
    }
    let first = text[line_spans[li].0..line_spans[li].1].trim();
    let version_line = if first.to_ascii_uppercase().starts_with("IES") && !first.starts_with('[') {
        li += 1;
        Some(first.to_string())
    } else {
        None
    };
    let year = version_year(version_line.as_deref(), &mut warnings);
    let version = version_line.clone().unwrap_or_else(|| "LM-63-1986".to_string());

    let mut metadata: Vec<(String, String)> = Vec::new();
    let mut last_key: Option<usize> = None;
    let mut tilt: Option<(usize, String)> = None; // (0-based line index, value after '=')
    while li < line_spans.len() {
        let raw = &text[line_spans[li].0..line_spans[li].1];
        let l = raw.trim();
        let upper = l.to_ascii_uppercase();
        if let Some(rest) = upper.strip_prefix("TILT") {
            let rest_t = rest.trim_start();
            if rest_t.starts_with('=') {
                let off = l.len() - rest_t.len() + 1;
                tilt = Some((li, l[off..].trim().to_string()));
                break;
            }
        }
        if l.is_empty() {
            li += 1;
            continue;
        }
        if year > 1986 && l.starts_with('[') {
            if let Some(close) = l.find(']') {
                let key = l[1..close].trim().to_ascii_uppercase();
                let value = l[close + 1..].trim().to_string();
                if key == "MORE" {
                    if let Some(k) = last_key {
                        let v = &mut metadata[k].1;
                        if !v.is_empty() && !value.is_empty() {
                            v.push(' ');
                        }
                        v.push_str(&value);
                        li += 1;
                        continue;
                    }
                }
                metadata.push((key, value));
                last_key = Some(metadata.len() - 1);
                li += 1;
                continue;
            }
        }
        // 1986 label lines (and any non-keyword text in later files) are kept as they are.
        metadata.push(("LABEL".to_string(), l.to_string()));
        last_key = None;
        li += 1;
    }
    let Some((tilt_li, tilt_value)) = tilt else {
        return Err(ParseError::new(
            line_spans.len(),
            "no TILT= line: every IES file has one (TILT=NONE, TILT=INCLUDE or TILT=<file>) before the numbers",
        ));
    };
    let join = |key: &str| -> String {
        metadata.iter().filter(|(k, _)| k == key).map(|(_, v)| v.as_str()).filter(|v| !v.is_empty()).collect::<Vec<_>>().join(" ")
    };
    let manufacturer = join("MANUFAC");
    let luminaire = join("LUMINAIRE");
    let lamp_kind = {
        let l = join("LAMP");
        if l.is_empty() { join("LAMPCAT") } else { l }
    };

    // --- the number stream ----------------------------------------------------------------------
    let after_tilt = line_spans.get(tilt_li + 1).map(|s| s.0).unwrap_or(text.len());
    let mut st = Stream::new(&text[after_tilt..], tilt_li + 2);

    let tilt_upper = tilt_value.to_ascii_uppercase();
    metadata.push(("TILT".to_string(), tilt_value.clone()));
    let mut tilt = None;
    if tilt_upper == "INCLUDE" {
        let (geometry, _) = st.code("lamp-to-luminaire geometry (TILT=INCLUDE)", &[1, 2, 3], "1, 2 or 3")?;
        let (n, _) = st.count("number of tilt angle/factor pairs", MAX_TILT_PAIRS)?;
        let mut angles = Vec::with_capacity(n.min(st.remaining()));
        for k in 0..n {
            let (a, t) = st.number(&format!("tilt angle {}", k + 1))?;
            if !(0.0..=180.0).contains(&a) {
                return Err(err(&t, format!("tilt angle {} is {}, expected 0 to 180 degrees", k + 1, t.text)));
            }
            if let Some(&p) = angles.last() {
                if a <= p {
                    return Err(err(&t, format!("tilt angle {} is {}, not greater than the previous angle {p}", k + 1, t.text)));
                }
            }
            angles.push(a);
        }
        let mut factors = Vec::with_capacity(n.min(st.remaining()));
        for k in 0..n {
            let (f, t) = st.number(&format!("tilt multiplying factor {}", k + 1))?;
            if !(0.0..=MAX_TILT_FACTOR).contains(&f) {
                return Err(err(&t, format!("tilt multiplying factor {} is {}, expected 0 to {MAX_TILT_FACTOR} (a factor on the intensities)", k + 1, t.text)));
            }
            factors.push(f);
        }
        let fmax = factors.iter().copied().fold(0.0, f64::max);
        if fmax > 2.0 {
            warnings.push(format!(
                "TILT=INCLUDE: the tilt multiplying factors reach {}, where factors near 1 are usual (percentages written as factors?); they are applied as written",
                super::super::luminaire::fmt_num(fmax)
            ));
        }
        let fmt = |v: &[f64]| v.iter().map(|x| format!("{x}")).collect::<Vec<_>>().join(" ");
        metadata.push(("TILT_GEOMETRY".to_string(), geometry.to_string()));
        metadata.push(("TILT_ANGLES".to_string(), fmt(&angles)));
        metadata.push(("TILT_FACTORS".to_string(), fmt(&factors)));
        let tt = super::TiltTable { geometry: geometry as u8, angles_deg: angles, factors };
        warnings.push(format!(
            "TILT=INCLUDE: lamp-tilt factors for {}–{}° (lamp-to-luminaire geometry {geometry}, {n} angles): a luminaire tilted \
             from straight down has every intensity multiplied by the factor at its tilt ({} at 0°, untilted)",
            super::super::luminaire::fmt_num(tt.angles_deg.first().copied().unwrap_or(0.0)),
            super::super::luminaire::fmt_num(tt.angles_deg.last().copied().unwrap_or(0.0)),
            super::super::luminaire::fmt_num(tt.factor(0.0)),
        ));
        tilt = Some(tt);
    } else if tilt_upper != "NONE" {
        warnings.push(format!(
            "TILT={tilt_value}: the tilt data is in a separate file, which is not read; the file is read as untilted"
        ));
    }

    // Line 10.
    let (lamps, _) = st.count("number of lamps", 1_000_000)?;
    let (lumens, lumens_t) = st.number("lumens per lamp")?;
    let (multiplier, multiplier_t) = st.number("candela multiplier")?;
    let (nv, _) = st.count("number of vertical angles", MAX_VERTICAL_ANGLES)?;
    let (nh, _) = st.count("number of horizontal angles", MAX_HORIZONTAL_ANGLES)?;
    let (ptype, _) = st.code("photometric type", &[1, 2, 3], "1 (type C), 2 (type B) or 3 (type A)")?;
    let (units, _) = st.code("units type", &[1, 2], "1 (feet) or 2 (metres)")?;
    // The opening's sizes: up to MAX_OPENING_M (as the EULUMDAT reader's 1e6 mm) in the file's units.
    let mut size = |field: &str| -> Result<f64, ParseError> {
        let (v, t) = st.number(field)?;
        let max = MAX_OPENING_M / if units == 1 { FEET } else { 1.0 };
        if v.abs() > max {
            return Err(err(&t, format!("{field} is {}, expected at most {max:e} {} in size", t.text, if units == 1 { "feet" } else { "metres" })));
        }
        Ok(v)
    };
    let w = size("luminous opening width")?;
    let l = size("luminous opening length")?;
    let h = size("luminous opening height")?;
    // Line 11.
    let (ballast, ballast_t) = st.number("ballast factor")?;
    let (third, third_t) = st.number(if year >= 2019 {
        "file generation type"
    } else if year >= 1995 {
        "future-use field (line 11, second value)"
    } else {
        "ballast-lamp photometric factor"
    })?;
    let (watts, _) = st.number("input watts")?;

    // Multipliers (module comment): candela multiplier × ballast factor (× 1986/1991 ballast-lamp factor).
    let blp = if year < 1995 { third } else { 1.0 };
    // A negative factor would make every intensity negative: an error (0 loads, with a warning below).
    for (v, t, field) in [(multiplier, &multiplier_t, "candela multiplier"), (ballast, &ballast_t, "ballast factor")] {
        if v < 0.0 {
            return Err(err(t, format!("{field} is {}, expected ≥ 0", t.text)));
        }
    }
    if year < 1995 && blp < 0.0 {
        return Err(err(&third_t, format!("ballast-lamp photometric factor is {}, expected ≥ 0", third_t.text)));
    }
    if year >= 2019 {
        metadata.push(("FILE_GENERATION_TYPE".to_string(), third_t.text.to_string()));
    } else if year >= 1995 && (third - 1.0).abs() > 1e-9 {
        warnings.push(format!(
            "line {}: the second value of the ballast line is {} (a future-use field since LM-63-1995, expected 1); it is not applied",
            third_t.line, third_t.text
        ));
    }
    if multiplier == 0.0 {
        warnings.push("the candela multiplier is 0: every intensity is 0".to_string());
    }
    if ballast == 0.0 {
        warnings.push(format!("the ballast factor is {ballast}: every intensity reads as 0"));
    }
    if year < 1995 && blp == 0.0 {
        warnings.push(format!("the ballast-lamp photometric factor is {blp}: every intensity reads as 0"));
    }
    if watts < 0.0 {
        warnings.push(format!("input watts is negative ({watts})"));
    }
    let factor = multiplier * ballast * blp;

    // Absolute photometry: lumens/lamp −1 (LM-63-02 §5.9); other non-positive values read the same way.
    let absolute = lumens <= 0.0;
    if absolute && (lumens + 1.0).abs() > 1e-9 {
        warnings.push(format!(
            "line {}: lumens per lamp is {} (expected −1 for absolute photometry or a positive flux); read as absolute photometry",
            lumens_t.line, lumens_t.text
        ));
    }
    let lamp_flux = lamps as f64 * lumens;
    let (lamp_flux_lm, stated_flux_lm) =
        if absolute { (None, None) } else { (Some(lamp_flux), Some(lamp_flux * ballast * blp)) };

    // Angles.
    let mut vert = Vec::with_capacity(nv.min(st.remaining()));
    for k in 0..nv {
        let (a, t) = st.number(&format!("vertical angle {} of {nv}", k + 1))?;
        let (lo, hi) = if ptype == 1 { (0.0, 180.0) } else { (-180.0, 180.0) };
        if a < lo - 1e-9 || a > hi + 1e-9 {
            return Err(err(&t, format!("vertical angle {} is {}, expected {lo} to {hi} degrees", k + 1, t.text)));
        }
        let a = a.clamp(lo, hi);
        if let Some(&p) = vert.last() {
            if a <= p {
                return Err(err(&t, format!("vertical angle {} is {}, not greater than the previous angle {p} (angles must ascend)", k + 1, t.text)));
            }
        }
        vert.push(a);
    }
    let mut horiz = Vec::with_capacity(nh.min(st.remaining()));
    for k in 0..nh {
        let (a, t) = st.number(&format!("horizontal angle {} of {nh}", k + 1))?;
        let (lo, hi) = if ptype == 1 { (0.0, 360.0) } else { (-180.0, 180.0) };
        if a < lo - 1e-9 || a > hi + 1e-9 {
            return Err(err(&t, format!("horizontal angle {} is {}, expected {lo} to {hi} degrees", k + 1, t.text)));
        }
        let a = a.clamp(lo, hi);
        if let Some(&p) = horiz.last() {
            if a <= p {
                return Err(err(&t, format!("horizontal angle {} is {}, not greater than the previous angle {p} (angles must ascend)", k + 1, t.text)));
            }
        }
        horiz.push(a);
    }
    // Candela rows, one per horizontal angle.
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(nh.min(st.remaining() / nv.max(1) + 1));
    let mut negatives = 0usize;
    let mut min_neg = 0.0f64;
    for &ha in &horiz {
        let mut row = Vec::with_capacity(nv.min(st.remaining()));
        for &va in &vert {
            // (the field name is only formatted when there is an error: this loop runs nV × nH times)
            let field = || format!("candela value at horizontal angle {ha}, vertical angle {va}");
            let t = match st.tokens.get(st.pos) {
                Some(t) => {
                    st.pos += 1;
                    *t
                }
                None => return Err(st.next(&field()).unwrap_err()),
            };
            let v = match t.text.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => return Err(parse_number(&t, &field()).unwrap_err()),
            };
            let c = v * factor;
            if !c.is_finite() {
                return Err(err(&t, format!("{} is {}, which times the multipliers ({factor}) is not a finite number", field(), t.text)));
            }
            if c.abs() > MAX_CANDELA {
                return Err(err(&t, format!(
                    "{} is {} (× multipliers {factor} = {c:e} cd), beyond {MAX_CANDELA:e} cd: not a plausible intensity",
                    field(),
                    t.text
                )));
            }
            if c < 0.0 {
                negatives += 1;
                min_neg = min_neg.min(c);
            }
            row.push(c);
        }
        rows.push(row);
    }
    if negatives > 0 {
        warnings.push(format!("{negatives} candela values are negative (lowest {min_neg:.4} cd); they read as 0"));
    }
    if st.remaining() > 0 {
        let t = st.tokens[st.pos];
        warnings.push(format!(
            "line {}: {} values after the candela table are ignored",
            t.line,
            st.remaining()
        ));
    }

    // --- grid: symmetry and expansion -------------------------------------------------------------
    let resample = match ptype {
        2 => Some(("B", type_b_to_c as fn(&[f64], &[f64], &[Vec<f64>]) -> (Vec<f64>, Vec<f64>, Vec<f64>), "")),
        3 => Some(("A", type_a_to_c as _, " (LM-63-02 §3: vertical planes about the vertical axis, H clockwise, V = −90° at nadir)")),
        _ => None,
    };
    let (symmetry, c_angles, gamma_angles, candela) = if let Some((kind, to_c, reading)) = resample {
        // LM-63-02 §5.15/§5.16: type A and B vertical angles run −90…90 (or 0…90), horizontal ones
        // −90…90, or 0…90 for a laterally symmetric luminaire (read so: I(−H) = I(H)). LM-63 gives no
        // symmetry in V, so a table that stops short of ±90° leaves the directions beyond it dark.
        let span = |a: &[f64]| (a[0], a[a.len() - 1]);
        let ((v0, v1), (h0, h1)) = (span(&vert), span(&horiz));
        if v0 > -90.0 + 1e-6 || v1 < 90.0 - 1e-6 {
            warnings.push(format!(
                "type {kind} vertical angles {v0}–{v1}° do not span −90…90°: the directions beyond them read as dark (LM-63 defines no symmetry in V)"
            ));
        }
        let lateral = laterally_symmetric(&horiz);
        if (!lateral && h0 > -90.0 + 1e-6) || h1 < 90.0 - 1e-6 {
            warnings.push(format!(
                "type {kind} horizontal angles {h0}–{h1}° do not span {}…90°: the directions beyond them read as dark",
                if lateral { "0" } else { "−90" }
            ));
        }
        let (c, g, cd) = to_c(&horiz, &vert, &rows);
        warnings.push(format!(
            "type {kind} photometry ({nh} horizontal × {nv} vertical angles) resampled onto a type C grid of {} C planes × {} gamma angles{reading}",
            c.len(),
            g.len()
        ));
        (Symmetry::None, c, g, cd)
    } else {
        let (sym, stored_c, stored_rows) = classify_type_c(&horiz, &rows, &mut warnings);
        let (c, r) = expand_symmetry(sym, &stored_c, &stored_rows);
        let cd: Vec<f64> = r.into_iter().flatten().collect();
        (sym, c, vert.clone(), cd)
    };

    let opening = opening(year, units, w, l, h, &mut warnings);

    let mut p = Photometry {
        format: super::Format::Ies,
        version,
        manufacturer,
        luminaire,
        metadata,
        symmetry,
        file_c_planes: nh,
        file_gamma_angles: nv,
        c_angles,
        gamma_angles,
        candela,
        opening,
        lamps: vec![LampSet {
            count: lamps as f64,
            kind: lamp_kind,
            flux_lm: if absolute { 0.0 } else { lamp_flux },
            color_temperature: String::new(),
            color_rendering: String::new(),
            wattage_w: watts,
        }],
        absolute,
        stated_flux_lm,
        lamp_flux_lm,
        lor_percent: None,
        warnings,
        tilt,
    };
    p.validate()?;
    // (a zero multiplier or ballast factor has its own warning above)
    if multiplier != 0.0 && ballast != 0.0 && !(year < 1995 && blp == 0.0) {
        p.warnings.extend(p.dark_warning());
    }
    p.warnings.extend(p.single_gamma_warning());
    p.warnings.extend(p.pole_warnings());
    if let Some(s) = p.stated_flux_lm {
        let f = p.flux_lm();
        if s > 0.0 && f > 1.05 * s {
            p.warnings.push(format!(
                "the flux integrated from the intensities ({f:.1} lm) exceeds the lamp flux the file states ({s:.1} lm) by {:.1} %",
                100.0 * (f / s - 1.0)
            ));
        }
    }
    Ok(p)
}

/// Symmetry implied by a type C horizontal-angle set (LM-63-02 §5.16 / LM-63-19 §5.16), and the
/// stored planes to expand:
/// - one angle: rotational symmetry;
/// - 0–90: symmetric in each quadrant; 0–180: bilateral about the 0–180 plane; 90–270: bilateral
///   about the 90–270 plane (LM-63-1995 on);
/// - 0–360: no symmetry; the 360° plane repeats the 0° plane and is dropped (a warning if it differs);
/// - any other set (e.g. 0–355 without 360, or a partial 0–45): no symmetry, the planes as given
///   (normalised into [0, 360)); the model interpolates C around the circle, so a gap between the
///   last and the first plane is bridged linearly between those two planes.
fn classify_type_c(horiz: &[f64], rows: &[Vec<f64>], warnings: &mut Vec<String>) -> (Symmetry, Vec<f64>, Vec<Vec<f64>>) {
    let n = horiz.len();
    let near = |a: f64, b: f64| (a - b).abs() < 1e-6;
    if n == 1 {
        return (Symmetry::Rotational, horiz.to_vec(), rows.to_vec());
    }
    let (first, last) = (horiz[0], horiz[n - 1]);
    if near(first, 0.0) && near(last, 90.0) {
        return (Symmetry::Quadrant, horiz.to_vec(), rows.to_vec());
    }
    if near(first, 0.0) && near(last, 180.0) {
        return (Symmetry::C0C180, horiz.to_vec(), rows.to_vec());
    }
    if near(first, 90.0) && near(last, 270.0) {
        return (Symmetry::C90C270, horiz.to_vec(), rows.to_vec());
    }
    // No symmetry: fold 360 onto 0 (keeping the first plane that lands on an angle).
    let mut planes: Vec<(f64, Vec<f64>)> = Vec::with_capacity(n);
    for (c, r) in horiz.iter().zip(rows) {
        let cn = if near(*c, 360.0) { 0.0 } else { c.rem_euclid(360.0) };
        if let Some((_, kept)) = planes.iter().find(|(a, _)| near(*a, cn)) {
            let differs = kept.iter().zip(r).any(|(a, b)| (a - b).abs() > 1e-6 * a.abs().max(b.abs()).max(1.0));
            if differs {
                warnings.push(format!("the {c}° plane differs from the {cn}° plane it repeats; the {cn}° plane is used"));
            }
            continue;
        }
        planes.push((cn, r.clone()));
    }
    planes.sort_by(|a, b| a.0.total_cmp(&b.0));
    if planes.len() == 1 {
        // Angles 0 and 360 only: the set declares no symmetry (that is what `symmetry` reports), and
        // the one distinct plane stands for the whole circle (the model reads a single plane at every C).
        let (c, r): (Vec<f64>, Vec<Vec<f64>>) = planes.into_iter().unzip();
        return (Symmetry::None, c, r);
    }
    if !(near(first, 0.0) && near(last, 360.0)) {
        warnings.push(format!(
            "horizontal angles {first}–{last} are no standard LM-63 set: read without symmetry, C interpolated around the circle across the gap"
        ));
    }
    let (c, r) = planes.into_iter().unzip();
    (Symmetry::None, c, r)
}

/// Index and fraction of `x` in ascending `xs`; None outside [xs[0], xs[n−1]].
fn locate(xs: &[f64], x: f64) -> Option<(usize, f64)> {
    let n = xs.len();
    if !(x >= xs[0] - 1e-9 && x <= xs[n - 1] + 1e-9) {
        return None;
    }
    if n == 1 || x <= xs[0] {
        return Some((0, 0.0));
    }
    if x >= xs[n - 1] {
        return Some((n - 1, 0.0));
    }
    let i = xs.partition_point(|&v| v <= x) - 1;
    Some((i, (x - xs[i]) / (xs[i + 1] - xs[i])))
}

/// Resamples type B photometry onto a type C grid (C every 2.5°, γ every 1°), bilinear in (H, V).
///
/// Type B frame (LM-63-02 §3: photometric zero, H = V = 0, points down like type C; the photometric
/// planes share a horizontal axis; type B horizontal angles run clockwise), with the polar axis along
/// the luminaire's width, i.e. the luminaire frame's y (C90–C270) axis (Ashdown 1998: "the polar axis
/// coincides with the minor axis (width)"; docs/conventions.md: IES width ∥ 90°–270°):
///   the plane V is the nadir rotated by V about y towards +x (C0): u(V) = (sin V, 0, −cos V);
///   H is the lateral angle within that plane, positive towards −y (clockwise seen from above):
///   d(H, V) = cos H · u(V) − sin H · ŷ = (cos H sin V, −sin H, −cos H cos V).
/// Inverse for a type C direction d: H = asin(−d_y), V = atan2(d_x, −d_z). A set of horizontal
/// angles starting at 0 is laterally symmetric (I(−H) = I(H)). Directions outside the stored H/V
/// ranges get 0.
pub fn type_b_to_c(h_angles: &[f64], v_angles: &[f64], rows: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    resample_to_c(h_angles, v_angles, rows, |d| {
        let h = (-d.y).clamp(-1.0, 1.0).asin().to_degrees();
        let v = if d.x.abs() < 1e-12 && d.z.abs() < 1e-12 { 0.0 } else { d.x.atan2(-d.z).to_degrees() };
        (h, v)
    })
}

/// Resamples type A photometry onto a type C grid (C every 2.5°, γ every 1°), bilinear in (H, V).
///
/// Type A frame, LM-63-02 §3 ("Key definitions"): the photometric planes are vertical and share a
/// common vertical axis (as in type C); horizontal angles run clockwise; photometric zero (straight
/// down) is H = 0, V = −90° and the photometric horizontal is H = 0, V = 0. So V is the elevation
/// above the horizontal plane and H the plane's azimuth, clockwise seen from above from C0:
///   d(H, V) = (cos V cos H, −cos V sin H, sin V), i.e. γ = V + 90°, C = −H (mod 360°).
/// Inverse for a type C direction d: V = asin(d_z), H = atan2(−d_y, d_x). (Ashdown 1998 instead
/// calls the type A polar axis the luminaire's length; LM-63-02's own definitions are followed, as
/// Blender's Cycles reads them too.) A set of horizontal angles starting at 0 is laterally symmetric
/// (I(−H) = I(H)). Directions outside the stored H/V ranges get 0: the usual −90…90° H range covers
/// the half-space in front of the photometric horizontal (C0) only.
pub fn type_a_to_c(h_angles: &[f64], v_angles: &[f64], rows: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    resample_to_c(h_angles, v_angles, rows, |d| {
        let v = d.z.clamp(-1.0, 1.0).asin().to_degrees();
        let h = if d.x.abs() < 1e-12 && d.y.abs() < 1e-12 { 0.0 } else { (-d.y).atan2(d.x).to_degrees() };
        (h, v)
    })
}

/// Whether type A/B horizontal angles are a laterally symmetric table (LM-63-02 §5.16: they start at
/// 0, so I(−H) = I(H)); one angle alone is not.
fn laterally_symmetric(h_angles: &[f64]) -> bool {
    h_angles.first().is_some_and(|&h| h.abs() < 1e-9) && h_angles.len() > 1
}

/// Resamples a table over (H, V) onto a type C grid (C every 2.5°, γ every 1°): each grid direction
/// d (luminaire frame, `cgamma_to_direction`) is mapped to its (H, V) in degrees by `to_hv` and looked
/// up bilinearly. Horizontal angles starting at 0 are laterally symmetric (|H| is looked up);
/// directions outside the stored ranges get 0.
fn resample_to_c(
    h_angles: &[f64],
    v_angles: &[f64],
    rows: &[Vec<f64>],
    to_hv: impl Fn(glam::DVec3) -> (f64, f64),
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let c_angles: Vec<f64> = (0..144).map(|i| i as f64 * 2.5).collect();
    let g_angles: Vec<f64> = (0..=180).map(|i| i as f64).collect();
    let lateral_sym = laterally_symmetric(h_angles);
    let mut out = Vec::with_capacity(c_angles.len() * g_angles.len());
    for &c in &c_angles {
        for &g in &g_angles {
            let (hb, vb) = to_hv(cgamma_to_direction(c, g));
            let hq = if lateral_sym { hb.abs() } else { hb };
            let v = match (locate(h_angles, hq), locate(v_angles, vb)) {
                (Some((hi, ht)), Some((vi, vt))) => {
                    let at = |i: usize, j: usize| rows[i.min(rows.len() - 1)][j.min(v_angles.len() - 1)];
                    let a = at(hi, vi) + (at(hi, vi + 1) - at(hi, vi)) * vt;
                    let b = at(hi + 1, vi) + (at(hi + 1, vi + 1) - at(hi + 1, vi)) * vt;
                    a + (b - a) * ht
                }
                _ => 0.0,
            };
            out.push(v);
        }
    }
    (c_angles, g_angles, out)
}

/// Luminous opening from the signs of width, length and height, in metres (absolute values).
///
/// LM-63-2002/2019 (LM-63-19 §5.11 Table 1): 0 0 0 point; w l 0 rectangle; w l h box (luminous sides);
/// −w −l 0 circle (w = l) or ellipse; −w −l h vertical cylinder (w = l) or vertical elliptical
/// cylinder; −w −l −h sphere (all equal) or ellipsoid; −w l −h horizontal cylinder along the
/// photometric horizontal, i.e. along the length (elliptical when w ≠ h); w −l −h horizontal cylinder
/// perpendicular to it, along the width (elliptical when l ≠ h); −w 0 −h vertical circle (w = h) or
/// ellipse facing the photometric horizontal.
/// LM-63-1986/1991/1995 (Ashdown 1998, after LM-63-1995): −d 0 0 circle; −d 0 −d sphere; −d 0 h
/// vertical cylinder; 0 l −d horizontal cylinder along the length; w 0 −d horizontal cylinder along
/// the width; −w l h / w −l h ellipse (h = 0) or vertical elliptical cylinder; −w l −h / w −l −h
/// ellipsoid. The pre-2002 "−d 0 0" circle is accepted in every version (many 2002 files use it); a
/// combination neither table has is read as a rectangle or box of the absolute sizes, with a warning.
///
/// Width lies along the 90°–270° axis and length along 0°–180° (docs/conventions.md), so the length
/// axis is C0 as for EULUMDAT.
fn opening(year: u16, units: i64, w: f64, l: f64, h: f64, warnings: &mut Vec<String>) -> LuminousOpening {
    let k = if units == 1 { FEET } else { 1.0 };
    let (aw, al, ah) = (w.abs() * k, l.abs() * k, h.abs() * k);
    let sg = |v: f64| if v < 0.0 { -1 } else if v > 0.0 { 1 } else { 0 };
    let (sw, sl, sh) = (sg(w), sg(l), sg(h));
    let eq = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.max(b).max(1e-9);
    use OpeningShape::*;
    // (shape, width, length, height) in metres.
    let mk = |shape: OpeningShape, width: f64, length: f64, height: f64| (shape, width, length, height);
    let modern = year >= 2002;
    let r = match (sw, sl, sh) {
        (0, 0, 0) => Some(mk(Point, 0.0, 0.0, 0.0)),
        (a, b, 0) if a >= 0 && b >= 0 => Some(mk(Rectangle, aw, al, 0.0)),
        (a, b, 1) if a >= 0 && b >= 0 => Some(mk(Box, aw, al, ah)),
        (-1, -1, 0) => Some(mk(if eq(aw, al) { Circle } else { Ellipse }, aw, al, 0.0)),
        (-1, -1, 1) => Some(mk(if eq(aw, al) { VerticalCylinder } else { VerticalEllipticalCylinder }, aw, al, ah)),
        (-1, -1, -1) => Some(mk(if eq(aw, al) && eq(aw, ah) { Sphere } else { Ellipsoid }, aw, al, ah)),
        // one round dimension, the other zero: a circle of that diameter (1986–1995 "−d 0 0").
        (-1, 0, 0) => Some(mk(Circle, aw, aw, 0.0)),
        (0, -1, 0) => Some(mk(Circle, al, al, 0.0)),
        (-1, 0, 1) => Some(mk(VerticalCylinder, aw, aw, ah)),
        (0, -1, 1) => Some(mk(VerticalCylinder, al, al, ah)),
        (-1, 1, -1) if modern => Some(mk(
            if eq(aw, ah) { HorizontalCylinderAlongLength } else { HorizontalEllipticalCylinderAlongLength },
            aw,
            al,
            ah,
        )),
        (1, -1, -1) if modern => Some(mk(
            if eq(al, ah) { HorizontalCylinderAlongWidth } else { HorizontalEllipticalCylinderAlongWidth },
            aw,
            al,
            ah,
        )),
        (-1, 0, -1) if modern => Some(mk(if eq(aw, ah) { VerticalCircle } else { VerticalEllipse }, aw, 0.0, ah)),
        (-1, 0, -1) => Some(mk(if eq(aw, ah) { Sphere } else { Ellipsoid }, aw, aw, ah)),
        (0, 1, -1) => Some(mk(HorizontalCylinderAlongLength, ah, al, ah)),
        (1, 0, -1) => Some(mk(HorizontalCylinderAlongWidth, aw, ah, ah)),
        (-1, 1, 0) | (1, -1, 0) if !modern => Some(mk(Ellipse, aw, al, 0.0)),
        (-1, 1, 1) | (1, -1, 1) if !modern => Some(mk(VerticalEllipticalCylinder, aw, al, ah)),
        (-1, 1, -1) | (1, -1, -1) => Some(mk(Ellipsoid, aw, al, ah)),
        _ => None,
    };
    let (shape, width_m, length_m, height_m) = r.unwrap_or_else(|| {
        warnings.push(format!(
            "luminous opening width {w}, length {l}, height {h}: a sign combination LM-63 does not define; read as a rectangle/box of the absolute sizes"
        ));
        if ah > 0.0 { (Box, aw, al, ah) } else { (Rectangle, aw, al, 0.0) }
    });
    LuminousOpening { shape, length_m, width_m, height_m, heights_c_m: None, length_axis: LengthAxis::C0 }
}
