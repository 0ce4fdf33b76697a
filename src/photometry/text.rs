//! The text of a photometric file, whatever encoding the tool that wrote it chose.
//!
//! Neither format fixes an encoding: EULUMDAT files come as ISO-8859-1 or Windows-1252 from most
//! European tools, as UTF-8 from newer ones; LM-63 describes an ASCII file, yet IES files carry the
//! writer's code page in their keywords, and a file saved as "Unicode" from a Windows editor is UTF-16.
//! Both readers take their text from [`decode`], so both handle all of these alike:
//!
//! - a UTF-16 byte-order mark (FF FE little-endian, FE FF big-endian) — or, without one, a text
//!   whose first 64 byte pairs have a NUL on one side in at least half of them and never on the
//!   other (a text in a byte encoding has no NUL at all) — is UTF-16 (an unpaired surrogate
//!   becomes U+FFFD, an odd last byte is dropped);
//! - otherwise a UTF-8 BOM is dropped and the rest, when it is valid UTF-8, is UTF-8;
//! - otherwise every byte is one character of Windows-1252 (Latin-1 with printable characters in
//!   0x80–0x9F: "–", "€", curly quotes; the five bytes it leaves undefined keep their Latin-1 C1
//!   code points). Whole-file: a file is never half UTF-8, half code page.
//!
//! Line numbers in the readers' errors count lines of this text, the same lines an editor shows.

/// Windows-1252's characters for the bytes 0x80–0x9F (WHATWG Encoding Standard, index windows-1252);
/// 0 where the code page has none (0x81, 0x8D, 0x8F, 0x90, 0x9D: the C1 code point of the byte).
const CP1252_80_9F: [u16; 32] = [
    0x20AC, 0, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0, 0x017D, 0, //
    0, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0, 0x017E, 0x0178,
];

/// The file's text (see the module comment for the rules).
pub fn decode(bytes: &[u8]) -> String {
    if let Some(le) = utf16_order(bytes) {
        let body = if bytes.starts_with(b"\xff\xfe") || bytes.starts_with(b"\xfe\xff") { &bytes[2..] } else { bytes };
        let units = body.chunks_exact(2).map(|c| if le { u16::from_le_bytes([c[0], c[1]]) } else { u16::from_be_bytes([c[0], c[1]]) });
        return char::decode_utf16(units).map(|r| r.unwrap_or('\u{fffd}')).collect();
    }
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_string(),
        Err(_) => bytes.iter().map(|&b| cp1252(b)).collect(),
    }
}

/// Some(true) for UTF-16 little-endian, Some(false) big-endian, None for a byte encoding.
fn utf16_order(bytes: &[u8]) -> Option<bool> {
    if bytes.starts_with(b"\xff\xfe") {
        return Some(true);
    }
    if bytes.starts_with(b"\xfe\xff") {
        return Some(false);
    }
    // No BOM: in the first (up to) 64 code units, at least half have a NUL high byte (ASCII and
    // Latin-1 characters) and none a NUL low byte — or the same the other way round.
    let n = (bytes.len() / 2).min(64);
    if n < 2 {
        return None;
    }
    let pairs = || bytes[..2 * n].chunks_exact(2);
    let zero_first = pairs().filter(|c| c[0] == 0).count();
    let zero_second = pairs().filter(|c| c[1] == 0).count();
    if 2 * zero_second >= n && zero_first == 0 {
        return Some(true);
    }
    if 2 * zero_first >= n && zero_second == 0 {
        return Some(false);
    }
    None
}

fn cp1252(b: u8) -> char {
    if (0x80..0xa0).contains(&b) {
        let u = CP1252_80_9F[(b - 0x80) as usize];
        if u != 0 {
            return char::from_u32(u as u32).unwrap_or(b as char);
        }
    }
    b as char
}
