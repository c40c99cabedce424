//! The lines of a JSON-lines journal (a sweep's `runs.jsonl`, a calibration's
//! `evaluations.jsonl`), read back byte by byte so that no damaged line costs the good ones.
//!
//! Each record is written [`seal`]ed: one line of compact JSON that opens with a `crc32` field,
//! the CRC-32 (IEEE) of the rest of the line's bytes as written. Reading it back ([`read`]):
//!
//! - a file that does not exist is an empty journal; any other read error is an error;
//! - a UTF-16 or UTF-32 file (a byte-order mark, or NUL bytes among the first characters: an
//!   editor's "save as Unicode") is refused by name, and nothing is changed;
//! - a UTF-8 byte-order mark is skipped;
//! - a last line without its newline (cut short by a kill) is dropped silently;
//! - a blank line is dropped;
//! - a line that is not UTF-8 (a kill inside a `×` or `µ`, a short write, a flipped byte), not
//!   JSON, or whose `crc32` does not match its text is [`Line::Bad`], with why;
//! - every other line is a [`Line::Record`], the value without its `crc32`. A record written
//!   before the checksum existed (no `crc32`) is read as it is.

use std::path::Path;

use anyhow::{bail, Context, Result};
use serde_json::Value;

/// The name of the checksum field of a sealed record.
pub const CHECKSUM_KEY: &str = "crc32";

/// One line of the journal as read.
#[derive(Debug, Clone, PartialEq)]
pub enum Line {
    /// A record that can be read: the value (without its checksum) and the line's text as
    /// written (newline included), for a rewrite of the kept lines.
    Record { value: Value, text: String },
    /// A line that cannot be trusted, and why.
    Bad(String),
}

/// The journal read back: its lines with their 1-based numbers, and whether anything was
/// left out (a cut last line, a blank or bad line), so the caller rewrites the kept ones.
#[derive(Debug, Default)]
pub struct JournalLines {
    pub lines: Vec<(usize, Line)>,
    pub dropped: bool,
}

/// The opening of a sealed line: `{"crc32":"` (the key sorts first among a record's keys).
const SEAL_OPEN: &str = "{\"crc32\":\"";

/// Appends `v` sealed, newline included, in one write (a file opened without a buffer would
/// take the line and its newline in two, and a kill between them leaves a whole record that
/// the reader drops as cut short), then flushes and syncs it to disk.
pub fn append_sealed(f: &mut std::fs::File, v: &Value) -> std::io::Result<()> {
    use std::io::Write as _;
    f.write_all((seal(v) + "\n").as_bytes())?;
    f.flush()?;
    f.sync_data()
}

/// The record as one line of text (without the newline), sealed with its checksum: the
/// record's compact JSON `{…}` without a `crc32` key, with `"crc32":"<8 hex digits>",` put
/// after its `{`, the CRC-32 of that compact JSON (so the check covers every byte as written).
pub fn seal(v: &Value) -> String {
    let Value::Object(map) = v else { return v.to_string() };
    let mut map = map.clone();
    map.remove(CHECKSUM_KEY);
    if map.is_empty() {
        return "{}".into();
    }
    let body = Value::Object(map).to_string();
    format!("{SEAL_OPEN}{:08x}\",{}", crc32fast::hash(body.as_bytes()), &body[1..])
}

/// A line's record, checked against its checksum when it is sealed ([`seal`]); an unsealed
/// record (a journal written before the checksum existed) is read as it is, unless it holds a
/// `crc32` key out of its place (a sealed line whose opening changed).
pub fn unseal(line: &str) -> std::result::Result<Value, String> {
    let line = line.trim_end_matches(['\n', '\r']);
    let sealed = line
        .strip_prefix(SEAL_OPEN)
        .and_then(|r| Some((r.get(..8)?, r.get(8..10)?, r.get(10..)?)))
        .filter(|(hex, sep, _)| *sep == "\"," && hex.bytes().all(|b| b.is_ascii_hexdigit()));
    match sealed {
        Some((hex, _, rest)) => {
            let body = format!("{{{rest}");
            let want = format!("{:08x}", crc32fast::hash(body.as_bytes()));
            if hex != want {
                return Err(format!("its checksum {hex} is not that of its text ({want}): a byte of it changed"));
            }
            serde_json::from_str(&body).map_err(|e| format!("not a JSON record ({e})"))
        }
        None => {
            let v: Value = serde_json::from_str(line).map_err(|e| format!("not a JSON record ({e})"))?;
            match v.as_object() {
                None => Err("not a JSON object".into()),
                Some(m) if m.contains_key(CHECKSUM_KEY) => {
                    Err("its checksum is out of its place: a byte of it changed".into())
                }
                Some(_) => Ok(v),
            }
        }
    }
}

/// The encoding of a journal that is UTF-16 or UTF-32 rather than UTF-8, if it is.
fn wide_encoding(b: &[u8]) -> Option<&'static str> {
    match b {
        [0xFF, 0xFE, 0, 0, ..] => Some("UTF-32LE"),
        [0, 0, 0xFE, 0xFF, ..] => Some("UTF-32BE"),
        [0xFF, 0xFE, ..] => Some("UTF-16LE"),
        [0xFE, 0xFF, ..] => Some("UTF-16BE"),
        _ => {
            // no byte-order mark: a record starts with `{`; in UTF-16/32 its neighbours are NUL
            let head = &b[..b.len().min(8)];
            match head {
                [b'{', 0, 0, 0, ..] => Some("UTF-32LE"),
                [0, 0, 0, b'{', ..] => Some("UTF-32BE"),
                [b'{', 0, ..] => Some("UTF-16LE"),
                [0, b'{', ..] => Some("UTF-16BE"),
                _ => None,
            }
        }
    }
}

/// Reads the journal at `path` line by line (module docs).
pub fn read(path: &Path) -> Result<JournalLines> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(JournalLines::default()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    if let Some(enc) = wide_encoding(&bytes) {
        bail!(
            "{}: the journal is {enc}, not the UTF-8 bbsim writes (was it saved by an editor?): convert it back, \
             e.g. `iconv -f {enc} -t UTF-8`, or move it away; nothing was changed",
            path.display()
        );
    }
    let body = bytes.strip_prefix(b"\xEF\xBB\xBF".as_slice()).unwrap_or(&bytes);
    let mut out = JournalLines { lines: Vec::new(), dropped: body.len() != bytes.len() };
    for (i, raw) in body.split_inclusive(|&b| b == b'\n').enumerate() {
        if raw.last() != Some(&b'\n') {
            out.dropped = true; // the last line, cut short by a kill
            continue;
        }
        let line = match std::str::from_utf8(raw) {
            Ok(s) => s,
            Err(e) => {
                let at = e.valid_up_to();
                out.lines
                    .push((i + 1, Line::Bad(format!("not UTF-8 text (byte 0x{:02x} at column {})", raw[at], at + 1))));
                out.dropped = true;
                continue;
            }
        };
        if line.trim().is_empty() {
            out.dropped = true;
            continue;
        }
        match unseal(line) {
            Ok(value) => out.lines.push((i + 1, Line::Record { value, text: line.to_string() })),
            Err(why) => {
                out.lines.push((i + 1, Line::Bad(why)));
                out.dropped = true;
            }
        }
    }
    Ok(out)
}

/// What [`keep`] kept: the records by key, and the rejected lines (line and why).
pub struct Kept<K> {
    pub records: std::collections::BTreeMap<K, Value>,
    pub rejected: Vec<String>,
}

/// Reads the journal at `path` ([`read`]) and keeps the records that pass `check` (their key,
/// or why they cannot be trusted) and whose key was not seen before. A rejected line is
/// reported as `"<path> line <n>: <why>; <again>"` (a second record of a key as "a second
/// record of <second(key)> (the first is kept)"); the file is rewritten with the kept lines
/// (synced, as one step) when anything was left out, so the next append starts clean.
pub fn keep<K: Ord>(
    path: &Path,
    check: impl Fn(&Value) -> std::result::Result<K, String>,
    again: &str,
    second: impl Fn(&K) -> String,
) -> Result<Kept<K>> {
    let journal = read(path)?;
    let mut out = Kept { records: std::collections::BTreeMap::new(), rejected: Vec::new() };
    let mut dropped = journal.dropped;
    let mut kept = String::new();
    for (n, line) in journal.lines {
        let at = format!("{} line {n}", path.display());
        let verdict = match line {
            Line::Record { value, text } => check(&value).map(|k| (k, value, text)),
            Line::Bad(why) => Err(why),
        };
        match verdict {
            Ok((k, ..)) if out.records.contains_key(&k) => {
                out.rejected.push(format!("{at}: a second record of {} (the first is kept)", second(&k)));
                dropped = true;
            }
            Ok((k, v, text)) => {
                out.records.insert(k, v);
                kept.push_str(&text);
            }
            Err(why) => {
                out.rejected.push(format!("{at}: {why}; {again}"));
                dropped = true;
            }
        }
    }
    if dropped {
        crate::files::replace_synced(path, kept.as_bytes())?;
    }
    Ok(out)
}

/// Refuses a record with a top-level key outside `keys` (and its checksum), naming the key.
pub fn only_keys(v: &Value, keys: &[&str]) -> std::result::Result<(), String> {
    match v.as_object().and_then(|m| m.keys().find(|k| !keys.contains(&k.as_str()))) {
        Some(k) => Err(format!("an unknown key {k:?} (a record has {})", keys.join(", "))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_sealed_record_reads_back_and_a_changed_byte_does_not() {
        let v = json!({"run": 3, "status": "ok", "figures": {"bb1_vval": 123.456789, "x": -1e-300}, "wall_s": 0.5});
        let line = seal(&v);
        assert!(line.contains("\"crc32\":\""), "{line}");
        assert_eq!(unseal(&line).unwrap(), v);
        // every single-byte change that still parses is caught by the checksum (but for one in the
        // checksum's own name, which leaves an unsealed record with an unknown key: the journal's
        // schema check refuses that, `sweep::check_record`)
        let b = line.as_bytes();
        let name_at = line.find("\"crc32\"").unwrap();
        for i in (0..b.len()).filter(|i| !(name_at..name_at + 7).contains(i)) {
            for new in [b'0', b'9', b'"', b'a'] {
                if b[i] == new {
                    continue;
                }
                let mut c = b.to_vec();
                c[i] = new;
                let Ok(s) = String::from_utf8(c) else { continue };
                assert!(unseal(&s).is_err(), "changed byte {i} to {}: {s}", new as char);
            }
        }
        // a record of an older journal, without the checksum, is read as it is
        assert_eq!(unseal(&v.to_string()).unwrap(), v);
    }

    #[test]
    fn wide_encodings_are_named() {
        let text = "{\"run\":0}\n";
        let utf16le: Vec<u8> = text.encode_utf16().flat_map(|u| u.to_le_bytes()).collect();
        let utf16be: Vec<u8> = text.encode_utf16().flat_map(|u| u.to_be_bytes()).collect();
        assert_eq!(wide_encoding(&utf16le), Some("UTF-16LE"));
        assert_eq!(wide_encoding(&utf16be), Some("UTF-16BE"));
        assert_eq!(wide_encoding(&[[0xFF, 0xFE].as_slice(), &utf16le].concat()), Some("UTF-16LE"));
        let utf32le: Vec<u8> = text.chars().flat_map(|c| (c as u32).to_le_bytes()).collect();
        assert_eq!(wide_encoding(&utf32le), Some("UTF-32LE"));
        assert_eq!(wide_encoding(text.as_bytes()), None);
        assert_eq!(wide_encoding(b""), None);
    }
}
