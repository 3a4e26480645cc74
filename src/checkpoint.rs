//! Checkpoint files of transient analyses (`<out>/<analysis>.checkpoint`): a text header
//! naming the format, the deck's SHA-256, the analysis and the step, then the binary
//! state record of the time loop ([`solvers::transient::Checkpoints`]). Written to a
//! temporary name and renamed, so the file on disk is always a whole checkpoint.

use std::path::Path;

const MAGIC: &str = "vbi checkpoint 1";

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
    let mut bytes = format!("{MAGIC}\n{deck}\n{name}\n{step}\n").into_bytes();
    bytes.extend_from_slice(record);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let io = |e: std::io::Error| format!("cannot write the checkpoint {}: {e}", path.display());
    std::fs::write(&tmp, &bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// The state record and step of the checkpoint at `path`, when there is one; an error
/// when it is not a checkpoint of analysis `name` of the deck with hash `deck`.
pub fn read(path: &Path, deck: &str, name: &str) -> Result<Option<(usize, Vec<u8>)>, String> {
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("cannot read {}: {e}", path.display())),
    };
    let bad = |why: &str| format!("{} is not usable: {why}", path.display());
    let mut fields = Vec::new();
    let mut rest = bytes.as_slice();
    for _ in 0..4 {
        let end = rest
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| bad("no checkpoint header"))?;
        fields.push(String::from_utf8_lossy(&rest[..end]).into_owned());
        rest = &rest[end + 1..];
    }
    if fields[0] != MAGIC {
        return Err(bad("not a vbi checkpoint"));
    }
    if fields[1] != deck {
        return Err(bad(
            "written for another version of the deck (its SHA-256 differs); remove it to run from the start",
        ));
    }
    if fields[2] != name {
        return Err(bad(&format!("written for analysis \"{}\"", fields[2])));
    }
    let step = fields[3].parse().map_err(|_| bad("no step number"))?;
    Ok(Some((step, rest.to_vec())))
}

/// The SHA-256 of a deck's text, in hex.
pub fn deck_hash(text: &str) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
