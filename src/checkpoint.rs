//! Checkpoint files of transient analyses (`<out>/<analysis>.checkpoint`): a first line
//! naming the format, a second holding the SHA-256 of everything after it, then a text
//! header (the deck's SHA-256, the analysis, the step) and the binary state record of
//! the time loop ([`solvers::transient::Checkpoints`]). Written to a temporary name and
//! renamed, so the file on disk is always a whole checkpoint; the checksum is verified
//! before any field is read, so a changed byte anywhere is refused, never resumed from.

use std::path::Path;

const MAGIC: &str = "vbi checkpoint 2";

/// The checkpoint file of analysis `name` in `out`.
pub fn path(out: &Path, name: &str) -> std::path::PathBuf {
    out.join(format!("{name}.checkpoint"))
}

/// Writes the state `record` of analysis `name` at `step` for the deck with hash `deck`.
pub fn write(
    path: &Path,
    deck: &str,
    name: &str,
    step: usize,
    record: &[u8],
) -> Result<(), String> {
    let mut body = format!("{deck}\n{name}\n{step}\n").into_bytes();
    body.extend_from_slice(record);
    let mut bytes = format!("{MAGIC}\n{}\n", sha256_hex(&body)).into_bytes();
    bytes.extend_from_slice(&body);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let io = |e: std::io::Error| format!("cannot write the checkpoint {}: {e}", path.display());
    crate::files::write_atomic_at(path, std::path::Path::new(&tmp), &bytes).map_err(io)
}

/// The first line of `bytes` and the rest, if there is a line.
fn line(bytes: &[u8]) -> Option<(&[u8], &[u8])> {
    let end = bytes.iter().position(|&b| b == b'\n')?;
    Some((&bytes[..end], &bytes[end + 1..]))
}

/// The state record and step of the checkpoint at `path`, when there is one; an error
/// when it is damaged or not a checkpoint of analysis `name` of the deck with hash `deck`.
pub fn read(path: &Path, deck: &str, name: &str) -> Result<Option<(usize, Vec<u8>)>, String> {
    let bytes = match crate::files::read_output(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
    };
    let bad = |why: &str| {
        format!(
            "{} is not usable: {why}; remove it to run from the start",
            path.display()
        )
    };
    let (magic, rest) = line(&bytes).ok_or_else(|| bad("no checkpoint header"))?;
    if magic != MAGIC.as_bytes() {
        return Err(bad(if magic.starts_with(b"vbi checkpoint") {
            "written by another version of vbi"
        } else {
            "not a vbi checkpoint"
        }));
    }
    let (sum, body) = line(rest).ok_or_else(|| bad("no checksum"))?;
    if sum != sha256_hex(body).as_bytes() {
        return Err(bad(
            "its content does not match its SHA-256 checksum (the file is damaged)",
        ));
    }
    let mut fields = Vec::new();
    let mut rest = body;
    for _ in 0..3 {
        let (f, r) = line(rest).ok_or_else(|| bad("no checkpoint header"))?;
        fields.push(String::from_utf8_lossy(f).into_owned());
        rest = r;
    }
    if fields[0] != deck {
        return Err(bad(
            "written for another version of the deck (its SHA-256 differs)",
        ));
    }
    if fields[1] != name {
        return Err(bad("written for another analysis"));
    }
    let step = fields[2].parse().map_err(|_| bad("no step number"))?;
    Ok(Some((step, rest.to_vec())))
}

/// The SHA-256 of `bytes`, in hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    hex(&sha2::Sha256::digest(bytes))
}

/// Bytes in lower-case hex.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The SHA-256 of a deck's text, in hex.
pub fn deck_hash(text: &str) -> String {
    sha256_hex(text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_flipped_bit_is_refused() {
        let dir = std::env::temp_dir().join(format!("vbi-ckpt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = path(&dir, "a");
        write(&p, "hash", "a", 200, &[1, 2, 3, 4, 5, 6, 7, 8]).unwrap();
        assert_eq!(
            read(&p, "hash", "a").unwrap(),
            Some((200, vec![1, 2, 3, 4, 5, 6, 7, 8]))
        );
        let good = std::fs::read(&p).unwrap();
        for byte in 0..good.len() {
            for bit in 0..8 {
                let mut b = good.clone();
                b[byte] ^= 1 << bit;
                std::fs::write(&p, &b).unwrap();
                let r = read(&p, "hash", "a");
                assert!(r.is_err(), "byte {byte} bit {bit} accepted: {r:?}");
                // the message never echoes a field of the damaged header
                assert!(!r.unwrap_err().contains(" 200"));
            }
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
