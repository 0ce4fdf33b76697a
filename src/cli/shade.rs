//! `polylight shade`: JSON lines in, JSON lines out (issue 3, item 3).
//!
//! Each non-empty line of stdin is one query:
//! `{"photometry": PATH, "luminaire": {"position": [x,y,z], "nadir": [0,0,-1], "c0": [1,0,0],
//!   "polygon": [[x,y,z], …], "ngon": 16}, "point": [x,y,z], "normal": [x,y,z], "methods": ["all"]}`
//! (nadir, c0, polygon, ngon and methods optional, with the defaults shown; `"aim": [rotation_deg,
//! tilt_deg]` instead of nadir and c0 aims the luminaire, docs/conventions.md "Aiming"; polygon defaults to the
//! file's luminous area; a query without `luminaire` or without its `position` puts the luminous
//! centre at the origin in the file's own frame: nadir −Z, C0 along +X). The answer, one line per query and in order, is
//! `{"illuminance_lx": {"<method>": lux, …}}` keyed by the method names as given ("all" = every method,
//! [`Method::all`]), or `{"error": "line N: <field>: …"}`; the next line is answered either way (a
//! line that is not UTF-8 too). `luminaire.dimming` (default 1, ≥ 0) scales the intensity as in a
//! scene. A field the query format does not know is an error naming it (a misspelt `luminare` would
//! otherwise put the luminaire at the origin without a word). When building the luminaire warned (a
//! point-sized opening became a small square, …) the answer adds `"warnings": ["…"]`.
//! Photometry files are read once per path.
//!
//! Glossy surfaces (issue 7): a query may add `"eye": [x, y, z]` and `"material": {"albedo": 0.5,
//! "roughness": 0.3, "specular": 0.04}` (each material field optional: the matte defaults albedo 0.5,
//! roughness 1, specular 0; `roughness` is perceptual, GGX α = roughness², see `shading::ggx`). With an
//! eye the answer also has `"luminance_cd_m2": {"<method>": cd/m², …}`, the luminance leaving the point
//! towards the eye: ρE/π for every asked (diffuse) method, a glossy one asked (`auto+ltc`) its own, plus
//! `cubature+ltc` and `specular-reference` (diffuse + specular). `material` without `eye` is an error.
use crate::luminaire::Luminaire;
use crate::photometry::Photometry;
use crate::shading::ggx::Material;
use crate::shading::{self, Method};
use glam::DVec3;
use serde_json::Value;
use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::sync::Arc;

fn vec3(v: &Value, field: &str) -> Result<DVec3, String> {
    let bad = || format!("{field}: expected [x, y, z] (3 numbers), got {}", short(v));
    let a = v.as_array().ok_or_else(bad)?;
    if a.len() != 3 {
        return Err(bad());
    }
    let mut out = [0.0; 3];
    for (i, x) in a.iter().enumerate() {
        let f = x.as_f64().ok_or_else(bad)?;
        if !f.is_finite() {
            return Err(format!("{field}[{i}] is not a finite number"));
        }
        out[i] = f;
    }
    Ok(DVec3::from_array(out))
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 60 { format!("{}…", &s[..s.char_indices().take_while(|(i, _)| *i < 57).count()]) } else { s }
}

/// The photometry cache of one `shade` run: path → parsed file.
#[derive(Default)]
pub struct Cache {
    files: HashMap<String, Arc<Photometry>>,
}

impl Cache {
    fn get(&mut self, path: &str) -> Result<Arc<Photometry>, String> {
        if let Some(p) = self.files.get(path) {
            return Ok(p.clone());
        }
        let p = Arc::new(Photometry::load(std::path::Path::new(path)).map_err(|e| format!("photometry: {e}"))?);
        self.files.insert(path.to_string(), p.clone());
        Ok(p)
    }
}

/// Answers one query line: the JSON text of the answer object, or the error message.
pub fn answer(line: &str, cache: &mut Cache) -> Result<String, String> {
    let v: Value = serde_json::from_str(line).map_err(|e| format!("not a JSON object: {e}"))?;
    let o = v.as_object().ok_or("not a JSON object")?;
    crate::scene::known_keys(o, "", &["photometry", "luminaire", "point", "normal", "methods", "eye", "material"])?;
    let path = match o.get("photometry") {
        Some(Value::String(s)) => s.clone(),
        Some(other) => return Err(format!("photometry: expected a file path (string), got {}", short(other))),
        None => return Err("photometry: missing (a file path)".into()),
    };
    let empty = serde_json::Map::new();
    let lo = match o.get("luminaire") {
        Some(Value::Object(m)) => m,
        None | Some(Value::Null) => &empty,
        Some(other) => return Err(format!("luminaire: expected an object, got {}", short(other))),
    };
    crate::scene::known_keys(lo, "luminaire", &["position", "nadir", "c0", "aim", "polygon", "ngon", "dimming"])?;
    // "aim": [rotation_deg, tilt_deg] instead of nadir and c0 (docs/conventions.md, "Aiming")
    let aim = crate::scene::parse_aim(lo, "luminaire")?;
    // dimming (default 1, ≥ 0) scales the intensity, as in a scene
    let dimming = match lo.get("dimming") {
        None => 1.0,
        Some(x) => match x.as_f64() {
            Some(d) if d >= 0.0 && d.is_finite() => d,
            _ => return Err(format!("luminaire.dimming: expected a number ≥ 0, got {}", short(x))),
        },
    };
    let position = match lo.get("position") {
        Some(x) => vec3(x, "luminaire.position")?,
        None => DVec3::ZERO,
    };
    let nadir = match (aim, lo.get("nadir")) {
        (Some((n, _)), _) => n,
        (None, Some(x)) => vec3(x, "luminaire.nadir")?,
        (None, None) => DVec3::NEG_Z,
    };
    let c0 = match (aim, lo.get("c0")) {
        (Some((_, c)), _) => c,
        (None, Some(x)) => vec3(x, "luminaire.c0")?,
        (None, None) => DVec3::X,
    };
    let polygon = match lo.get("polygon") {
        None | Some(Value::Null) => None,
        Some(Value::Array(a)) => {
            let mut pts = Vec::with_capacity(a.len());
            for (i, x) in a.iter().enumerate() {
                pts.push(vec3(x, &format!("luminaire.polygon[{i}]"))?);
            }
            Some(pts)
        }
        Some(other) => return Err(format!("luminaire.polygon: expected an array of [x, y, z], got {}", short(other))),
    };
    let ngon = match lo.get("ngon") {
        None => 16,
        Some(x) => match x.as_u64() {
            Some(n) if (3..=4096).contains(&n) => n as usize,
            _ => return Err(format!("luminaire.ngon: expected a whole number 3 to 4096, got {}", short(x))),
        },
    };
    let point = vec3(o.get("point").ok_or("point: missing")?, "point")?;
    let normal = vec3(o.get("normal").ok_or("normal: missing")?, "normal")?;
    if crate::shading::geometry::unit_direction(normal).is_none() {
        return Err("normal is [0,0,0] (zero vector)".into());
    }
    let mut methods: Vec<(String, Method)> = Vec::new();
    match o.get("methods") {
        None => methods.extend(Method::all().into_iter().map(|m| (m.name(), m))),
        Some(Value::Array(a)) => {
            for (i, x) in a.iter().enumerate() {
                let s = x.as_str().ok_or_else(|| format!("methods[{i}]: expected a method name (string), got {}", short(x)))?;
                if s == "all" {
                    methods.extend(Method::all().into_iter().map(|m| (m.name(), m)));
                } else {
                    let m = Method::parse(s).map_err(|e| if e.starts_with("unknown method") { format!("methods[{i}]: {e}, or \"all\"") } else { format!("methods[{i}]: {e}") })?;
                    methods.push((s.to_string(), m));
                }
            }
        }
        Some(other) => return Err(format!("methods: expected an array of method names, got {}", short(other))),
    }
    let eye = match o.get("eye") {
        None | Some(Value::Null) => None,
        Some(x) => Some(vec3(x, "eye")?),
    };
    let material = match o.get("material") {
        None | Some(Value::Null) => None,
        Some(Value::Object(m)) => {
            let mut mat = Material::default();
            for (k, x) in m {
                let f = x.as_f64().ok_or_else(|| format!("material.{k}: expected a number from 0 to 1, got {}", short(x)))?;
                match k.as_str() {
                    "albedo" => mat.albedo = f,
                    "roughness" => mat.roughness = f,
                    "specular" => mat.specular = f,
                    _ => return Err(format!("material.{k}: unknown field (known: albedo, roughness, specular)")),
                }
            }
            mat.validate("material")?;
            Some(mat)
        }
        Some(other) => return Err(format!("material: expected an object {{\"albedo\", \"roughness\", \"specular\"}}, got {}", short(other))),
    };
    if material.is_some() && eye.is_none() {
        return Err("material: given without eye (the luminance towards the eye needs \"eye\": [x, y, z])".into());
    }
    if let Some(e) = eye {
        if (e - point).length() == 0.0 {
            return Err("eye: coincides with point (no view direction)".into());
        }
    }
    let photometry = cache.get(&path)?;
    let lum = Luminaire::new(photometry, position, nadir, c0, polygon, ngon)?;
    let ms: Vec<Method> = methods.iter().map(|(_, m)| *m).collect();
    let values: Vec<f64> = shading::illuminance_many(&ms, &lum, point, normal).into_iter().map(|e| e * dimming).collect();
    // Keys in the order asked (a repeated name is answered once, at its first place).
    let mut out = String::from("{\"illuminance_lx\":{");
    let mut seen = std::collections::HashSet::new();
    for ((name, _), e) in methods.iter().zip(values) {
        if !seen.insert(name.clone()) {
            continue;
        }
        if seen.len() > 1 {
            out.push(',');
        }
        out += &serde_json::to_string(name).unwrap_or_default();
        out.push(':');
        out += &serde_json::to_string(&e).unwrap_or_else(|_| "0.0".into());
    }
    out += "}";
    if let Some(eye) = eye {
        let mat = material.unwrap_or_default();
        // The asked methods (diffuse: ρE/π; a glossy one asked explicitly: its luminance), then the
        // glossy methods; each name once.
        let mut lm: Vec<(String, Method)> = Vec::new();
        let mut seen_l = std::collections::HashSet::new();
        for (name, m) in methods.iter().cloned().chain(Method::specular_methods().into_iter().map(|m| (m.name(), m))) {
            if seen_l.insert(name.clone()) {
                lm.push((name, m));
            }
        }
        let ms: Vec<Method> = lm.iter().map(|(_, m)| *m).collect();
        let values: Vec<f64> = shading::luminance_many(&ms, &lum, point, normal, eye, &mat).into_iter().map(|l| l * dimming).collect();
        out += ",\"luminance_cd_m2\":{";
        for (k, ((name, _), l)) in lm.iter().zip(values).enumerate() {
            if k > 0 {
                out.push(',');
            }
            out += &serde_json::to_string(name).unwrap_or_default();
            out.push(':');
            out += &serde_json::to_string(&l).unwrap_or_else(|_| "0.0".into());
        }
        out += "}";
    }
    if !lum.warnings.is_empty() {
        out += ",\"warnings\":";
        out += &serde_json::to_string(&lum.warnings).unwrap_or_else(|_| "[]".into());
    }
    out += "}";
    Ok(out)
}

/// Runs the subcommand; returns the process exit code.
pub fn run(args: &[String]) -> u8 {
    if let Some(a) = args.first() {
        if a == "-h" || a == "--help" {
            crate::cli::print_out(&format!("usage: polylight shade < queries.jsonl\n{HELP}\n"));
            return 0;
        }
        eprintln!("polylight shade: unexpected argument '{a}' (queries are read from stdin)");
        return 2;
    }
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut cache = Cache::default();
    // Lines as bytes: one that is not UTF-8 is that line's error, not the end of the stream.
    for (i, bytes) in stdin.lock().split(b'\n').enumerate() {
        let bytes = match bytes {
            Ok(b) => b,
            Err(e) => {
                eprintln!("polylight shade: reading stdin: {e}");
                return 1;
            }
        };
        let decoded = std::str::from_utf8(&bytes).map(|s| s.strip_suffix('\r').unwrap_or(s));
        if decoded.is_ok_and(|l| l.trim().is_empty()) {
            continue;
        }
        let reply = match decoded {
            Ok(line) => answer(line, &mut cache),
            Err(e) => Err(format!("not UTF-8 text (byte {} of the line)", e.valid_up_to() + 1)),
        };
        let text = match reply {
            Ok(s) => s,
            Err(e) => serde_json::json!({ "error": format!("line {}: {e}", i + 1) }).to_string(),
        };
        if writeln!(out, "{text}").and_then(|_| out.flush()).is_err() {
            return 1;
        }
    }
    0
}

const HELP: &str = "each line: {\"photometry\": PATH, \"luminaire\": {\"position\": [x,y,z], \"nadir\": [0,0,-1], \"c0\": [1,0,0], \"polygon\": [[x,y,z],...]}, \"point\": [x,y,z], \"normal\": [x,y,z], \"methods\": [\"all\"]}
optional: \"eye\": [x,y,z], \"material\": {\"albedo\": 0.5, \"roughness\": 0.3, \"specular\": 0.04} (roughness perceptual, GGX alpha = roughness^2)
answer: {\"illuminance_lx\": {\"point\": lx, ...}[, \"luminance_cd_m2\": {\"point\": cd/m2, ..., \"cubature+ltc\": .., \"specular-reference\": ..}]} or {\"error\": \"...\"}
methods: point structured mrp closest cubature-eq9 cubature cubature-dotout mc mc:N reference lambert cubature-adaptive cubature-adaptive:N auto auto:T all; glossy: cubature+ltc auto+ltc auto+ltc:T specular-reference";
