//! Every real file reads the same whatever encoding it is saved in: UTF-16 little- or big-endian,
//! with or without a byte-order mark (a Windows editor's "Unicode"), as the original bytes
//! (UTF-8 / Windows-1252). photometry::text has the rules.
use polylight::photometry::{Format, Photometry, detect_format, text};
use std::path::{Path, PathBuf};

fn files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("tests/data")];
    let shared = root.join("../shared/photometry");
    if shared.is_dir() {
        dirs.push(shared);
    } else {
        eprintln!("NOTE: {} is absent: only tests/data's files are read", shared.display());
    }
    let mut out = Vec::new();
    for d in dirs {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("").to_ascii_lowercase();
            if ext == "ldt" || ext == "ies" {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn utf16(s: &str, le: bool, bom: bool) -> Vec<u8> {
    let mut out = Vec::new();
    if bom {
        out.extend(if le { [0xff, 0xfe] } else { [0xfe, 0xff] });
    }
    for u in s.encode_utf16() {
        out.extend(if le { u.to_le_bytes() } else { u.to_be_bytes() });
    }
    out
}

#[test]
fn every_real_file_reads_the_same_in_utf16() {
    let mut n = 0;
    for f in files() {
        let bytes = std::fs::read(&f).unwrap();
        let Ok(p0) = Photometry::parse(&bytes) else { continue };
        let fmt = detect_format(&bytes);
        let s = text::decode(&bytes);
        for (le, bom) in [(true, true), (false, true), (true, false), (false, false)] {
            let b = utf16(&s, le, bom);
            assert_eq!(detect_format(&b), fmt, "{}: le={le} bom={bom}", f.display());
            let p = Photometry::parse(&b).unwrap_or_else(|e| panic!("{}: le={le} bom={bom}: {e}", f.display()));
            assert!(p == p0, "{}: le={le} bom={bom}: a different photometry", f.display());
        }
        n += 1;
    }
    assert!(n >= 10, "only {n} files read");
    eprintln!("{n} files read alike in UTF-16 LE/BE, with and without a BOM");
}

#[test]
fn a_utf16_ies_file_is_an_ies_file_and_its_errors_name_the_line() {
    let good = "IESNA:LM-63-2002\r\n[MANUFAC] Lüx – €\r\nTILT=NONE\r\n1 1000 1 3 1 1 2 0 0 0\r\n1 1 10\r\n0 45 90\r\n0\r\n100 80 0\r\n";
    let b = utf16(good, true, true);
    assert_eq!(detect_format(&b), Format::Ies);
    let p = Photometry::parse(&b).unwrap();
    assert_eq!(p.manufacturer, "Lüx – €");
    let bad = utf16(&good.replace("100 80 0", "100 x 0"), true, false);
    let e = Photometry::parse(&bad).unwrap_err().to_string();
    assert!(e.contains("line 8"), "{e}");
}

/// The rules of photometry::text on short texts: the four UTF-16 forms, UTF-8 with and without a BOM,
/// Windows-1252 bytes, and the edge cases.
#[test]
fn every_encoding_gives_the_same_text() {
    let s = "IESNA:LM-63-2002\r\n[MANUFAC] Müller – Lüx €\r\nTILT=NONE\r\n";
    for le in [true, false] {
        for bom in [true, false] {
            assert_eq!(text::decode(&utf16(s, le, bom)), s, "UTF-16 le={le} bom={bom}");
        }
    }
    assert_eq!(text::decode(s.as_bytes()), s);
    assert_eq!(text::decode(&[b"\xef\xbb\xbf".as_slice(), s.as_bytes()].concat()), s);
    // Windows-1252 bytes: ü = 0xFC, – = 0x96, € = 0x80
    let cp: Vec<u8> = "IESNA:LM-63-2002\r\n[MANUFAC] M\u{1}ller \u{2} L\u{1}x \u{3}\r\nTILT=NONE\r\n"
        .bytes()
        .map(|b| match b {
            1 => 0xfc,
            2 => 0x96,
            3 => 0x80,
            b => b,
        })
        .collect();
    assert_eq!(text::decode(&cp), s);
    // the undefined 0x81 keeps its C1 code point; a lone byte is not UTF-16
    assert_eq!(text::decode(b"a\x81"), "a\u{81}");
    assert_eq!(text::decode(b"a\0"), "a\0");
    // an odd trailing byte of UTF-16 is dropped, an unpaired surrogate becomes U+FFFD
    assert_eq!(text::decode(&[0xff, 0xfe, b'a', 0, 0x00, 0xd8, b'b', 0, 7]), "a\u{fffd}b");
}
