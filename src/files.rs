//! The files vbi reads and writes, kept inside their bounds (issue 25):
//!
//! * inputs (decks, CSV tables, profiles, results read back by `vbi plot` and `vbi merge`)
//!   are regular files of bounded size, never FIFOs or devices;
//! * names that become file names (analyses, points, …) are plain names;
//! * nothing under the output folder is opened through a symbolic link, and a lock keeps a
//!   second writer out of the folder.

use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest input file read (bytes): decks, CSV tables, profiles, results.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// The longest name accepted where a name becomes part of a file name.
pub const MAX_NAME_CHARS: usize = 64;

/// Reads a whole input file as text: a regular file of at most [`MAX_INPUT_BYTES`]
/// (a FIFO or a device would block or never end). The error names no content.
pub fn read_input(path: &Path) -> Result<String, String> {
    let bytes = read_input_bytes(path)?;
    String::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_string())
}

/// [`read_input`] without the UTF-8 requirement.
pub fn read_input_bytes(path: &Path) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file (a FIFO, device or folder is not read)".into());
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(format!(
            "{} bytes, more than the {MAX_INPUT_BYTES} bytes an input may hold",
            meta.len()
        ));
    }
    let file = File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // the file may grow while it is read: never more than the bound
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(format!(
            "more than the {MAX_INPUT_BYTES} bytes an input may hold"
        ));
    }
    Ok(bytes)
}

/// Why `name` cannot become part of a file name, if it cannot: a plain name is 1 to
/// [`MAX_NAME_CHARS`] ASCII letters, digits, `_`, `-` and `.`, not starting with `.`.
pub fn plain_name_problem(name: &str) -> Option<String> {
    let ok_char = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    if name.is_empty() {
        Some("expected a non-empty name".into())
    } else if name.chars().count() > MAX_NAME_CHARS {
        Some(format!(
            "expected a name of at most {MAX_NAME_CHARS} characters, found {}",
            name.chars().count()
        ))
    } else if name.starts_with('.') || !name.chars().all(ok_char) {
        Some(format!(
            "expected a plain name (letters, digits, `_`, `-`, `.`; not starting with `.`: it becomes part of file names), found \"{}\"",
            name.escape_default()
        ))
    } else {
        None
    }
}

/// Fails when `path` exists as a symbolic link: vbi opens nothing under its output
/// folder through a link (a planted link would redirect a write outside the folder).
pub fn refuse_link(path: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => Err(std::io::Error::other(format!(
            "{} is a symbolic link: vbi writes nothing through a link in its output folder (remove it)",
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// Creates (or truncates) the output file `path`, refusing a symbolic link there.
pub fn create(path: &Path) -> std::io::Result<File> {
    refuse_link(path)?;
    let mut o = std::fs::OpenOptions::new();
    o.write(true).create(true).truncate(true);
    no_follow(&mut o);
    o.open(path)
}

/// Opens an existing output file for reading and writing, refusing a symbolic link.
pub fn open_rw(path: &Path) -> std::io::Result<File> {
    refuse_link(path)?;
    let mut o = std::fs::OpenOptions::new();
    o.read(true).write(true);
    no_follow(&mut o);
    o.open(path)
}

/// Reads an output file of an earlier run (a restart's set-aside copy), refusing a link.
pub fn read_output(path: &Path) -> std::io::Result<Vec<u8>> {
    refuse_link(path)?;
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    no_follow(&mut o);
    let mut bytes = Vec::new();
    o.open(path)?.read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Writes `bytes` to `path` whole: to `tmp` first (no link followed), synced, then renamed
/// over `path` (a rename replaces a link itself, never its target).
pub fn write_atomic_at(path: &Path, tmp: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut f = create(tmp)?;
    let written = f.write_all(bytes).and_then(|_| f.sync_all());
    if let Err(e) = written {
        drop(f);
        let _ = std::fs::remove_file(tmp);
        return Err(e);
    }
    std::fs::rename(tmp, path)
}

/// Creates the output folder `dir` (and its parents), refusing a link as `dir` itself
/// when it is a sub-folder vbi makes inside the output folder (`inside`).
pub fn create_dir(dir: &Path, inside: bool) -> std::io::Result<()> {
    if inside {
        refuse_link(dir)?;
    }
    std::fs::create_dir_all(dir)
}

#[cfg(unix)]
fn no_follow(o: &mut std::fs::OpenOptions) {
    use std::os::unix::fs::OpenOptionsExt;
    // O_NOFOLLOW: a link planted between the check and the open still fails
    o.custom_flags(libc::O_NOFOLLOW);
}

#[cfg(not(unix))]
fn no_follow(_: &mut std::fs::OpenOptions) {}

/// The exclusive lock of an output folder (`DIR/.vbi.lock`), held while a command writes
/// there; a second `vbi run`, `merge` or `plot` into the same folder is refused.
#[derive(Debug)]
pub struct FolderLock {
    _file: File,
}

impl FolderLock {
    /// Takes the lock of `dir`, or says who holds it.
    pub fn take(dir: &Path) -> Result<Self, String> {
        let path: PathBuf = dir.join(".vbi.lock");
        let file = {
            refuse_link(&path).map_err(|e| e.to_string())?;
            let mut o = std::fs::OpenOptions::new();
            o.read(true).write(true).create(true).truncate(false);
            no_follow(&mut o);
            o.open(&path)
                .map_err(|e| format!("cannot open {}: {e}", path.display()))?
        };
        match file.try_lock() {
            Ok(()) => Ok(Self { _file: file }),
            Err(std::fs::TryLockError::WouldBlock) => Err(format!(
                "another vbi command is writing into {} (it holds {}); wait for it or choose another --out",
                dir.display(),
                path.display()
            )),
            Err(std::fs::TryLockError::Error(e)) => {
                Err(format!("cannot lock {}: {e}", path.display()))
            }
        }
    }
}

/// The time now as `dir`'s file system stamps files (its coarse clock, which may lag
/// `SystemTime::now()` by a few ms: a file written just after a precise start could look
/// older than it): the modification time of a marker written and removed there.
pub fn clock_of(dir: &Path) -> std::io::Result<std::time::SystemTime> {
    let marker = dir.join(".vbi.clock");
    refuse_link(&marker)?;
    std::fs::write(&marker, b"")?;
    let t = std::fs::metadata(&marker)?.modified();
    let _ = std::fs::remove_file(&marker);
    t
}

/// The files below `dir` (its subfolders included, links not followed, the folder lock
/// left out) last modified before `since`: in an output folder that held an earlier
/// run, what this run did not write, relative to `dir` and sorted.
pub fn stale_files(dir: &Path, since: std::time::SystemTime) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let Ok(meta) = e.path().symlink_metadata() else {
                continue;
            };
            if meta.is_dir() {
                todo.push(e.path());
            } else if meta.is_file()
                && e.file_name() != ".vbi.lock"
                && meta.modified().is_ok_and(|m| m < since)
            {
                out.push(
                    e.path()
                        .strip_prefix(dir)
                        .unwrap_or(&e.path())
                        .to_path_buf(),
                );
            }
        }
    }
    out.sort();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_names() {
        for ok in ["mid", "t1", "ch7_v100", "a-b.c", "X9"] {
            assert_eq!(plain_name_problem(ok), None, "{ok}");
        }
        for bad in ["", "../../x", "/abs", "a/b", ".hidden", "a b", "é", "a\\b"] {
            assert!(plain_name_problem(bad).is_some(), "{bad:?}");
        }
        assert!(plain_name_problem(&"x".repeat(65)).is_some());
    }

    #[cfg(unix)]
    #[test]
    fn links_and_fifos_are_refused() {
        let dir = std::env::temp_dir().join(format!("vbi-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("target.txt");
        std::fs::write(&target, "keep").unwrap();
        let link = dir.join("summary.tmp");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        assert!(create(&link).is_err());
        assert!(write_atomic_at(&dir.join("summary.json"), &link, b"x").is_err());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
        assert!(read_input(&dir).unwrap_err().contains("not a regular file"));
        let lock = FolderLock::take(&dir).unwrap();
        assert!(FolderLock::take(&dir).unwrap_err().contains("another vbi"));
        drop(lock);
        assert!(FolderLock::take(&dir).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
