//! Output files: checked before the work, written whole or not at all.

use std::fs::{self, Permissions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

/// Why an output cannot be written.
#[derive(Debug, Error)]
pub enum OutputError {
    #[error("{option} {}: the directory {} does not exist", .path.display(), .dir.display())]
    NoDirectory {
        option: String,
        path: PathBuf,
        dir: PathBuf,
    },
    #[error("{option} {}: {} is not a directory", .path.display(), .dir.display())]
    NotADirectory {
        option: String,
        path: PathBuf,
        dir: PathBuf,
    },
    #[error("{option} {}: is a directory, expected a file", .path.display())]
    IsDirectory { option: String, path: PathBuf },
    #[error("{option} {}: cannot create files in {}: {cause}", .path.display(), .dir.display())]
    NotWritable {
        option: String,
        path: PathBuf,
        dir: PathBuf,
        cause: io::Error,
    },
    #[error("{option} {}: {found}; this output writes {expected}", .path.display())]
    Extension {
        option: String,
        path: PathBuf,
        found: String,
        expected: String,
    },
    #[error(
        "{option} {}: holds {count} files of an earlier run ({example}{more}); \
         pass --force to replace them, or choose another directory",
        .path.display(),
        more = if *.count > 1 { ", …" } else { "" }
    )]
    EarlierRun {
        option: String,
        path: PathBuf,
        count: usize,
        example: String,
    },
    #[error("{option} and {other} both name {}: give each output a path of its own", .path.display())]
    SameFile {
        option: String,
        other: String,
        path: PathBuf,
    },
    #[error(
        "{option} {} lies inside {other} {}, a file: give each output a path of its own",
        .path.display(),
        .other_path.display()
    )]
    InsideFile {
        option: String,
        path: PathBuf,
        other: String,
        other_path: PathBuf,
    },
    #[error("{option}: cannot write {}: {cause}", .path.display())]
    Write {
        option: String,
        path: PathBuf,
        cause: io::Error,
    },
}

/// The operating system's error without the temporary file's path that `tempfile` adds
/// ("… at path \"/dir/.x.tmp\""): the messages name the file the user gave.
fn plain(e: io::Error) -> io::Error {
    let text = e.to_string();
    match text.split_once(" at path \"") {
        Some((head, _)) if e.get_ref().is_some() => io::Error::new(e.kind(), head.to_string()),
        _ => e,
    }
}

/// The directory a file path lives in (`.` for a bare file name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// An existing path that is neither a regular file nor a directory (a device, a pipe).
fn is_special(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Checks that `dir` is an existing directory in which new files can be created, by
/// creating (and removing) an empty temporary file there.
pub(super) fn check_dir_writable(option: &str, path: &Path, dir: &Path) -> Result<(), OutputError> {
    match fs::metadata(dir) {
        Err(_) => {
            return Err(OutputError::NoDirectory {
                option: option.into(),
                path: path.into(),
                dir: dir.into(),
            });
        }
        Ok(m) if !m.is_dir() => {
            return Err(OutputError::NotADirectory {
                option: option.into(),
                path: path.into(),
                dir: dir.into(),
            });
        }
        Ok(_) => {}
    }
    tempfile::Builder::new()
        .prefix(".bernstein-check.")
        .tempfile_in(dir)
        .map(drop)
        .map_err(|source| OutputError::NotWritable {
            option: option.into(),
            path: path.into(),
            dir: dir.into(),
            cause: plain(source),
        })
}

/// Checks an output file before the work starts: not a directory, an extension from
/// `extensions` (compared without case), and a directory that exists and takes new files.
/// An existing special file (`/dev/stdout`, a pipe) is accepted as it is.
pub fn check_file(option: &str, path: &Path, extensions: &[&str]) -> Result<(), OutputError> {
    if path.is_dir() {
        return Err(OutputError::IsDirectory {
            option: option.into(),
            path: path.into(),
        });
    }
    if is_special(path) {
        return Ok(());
    }
    let ext = path.extension().and_then(|e| e.to_str());
    if !extensions.is_empty()
        && !ext.is_some_and(|e| extensions.iter().any(|k| k.eq_ignore_ascii_case(e)))
    {
        let list: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
        return Err(OutputError::Extension {
            option: option.into(),
            path: path.into(),
            found: match ext {
                Some(e) => format!("the extension .{e} is not supported"),
                None => "the name has no extension".into(),
            },
            expected: list.join(", "),
        });
    }
    check_dir_writable(option, path, &parent_dir(&resolve(path)))
}

/// The file a path names: the target of a symbolic link (so that the link is kept and its
/// target replaced), otherwise the path itself.
fn resolve(path: &Path) -> PathBuf {
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    if is_link {
        fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
    } else {
        path.to_path_buf()
    }
}

/// A path as the file system will see it: absolute, with its directory's links and `..`
/// resolved where the directory exists, and the file's own link followed.
fn identity(path: &Path) -> PathBuf {
    let path = resolve(path);
    let dir = parent_dir(&path);
    let dir = fs::canonicalize(&dir)
        .unwrap_or_else(|_| std::env::current_dir().unwrap_or_default().join(&dir));
    match path.file_name() {
        Some(name) => dir.join(name),
        None => dir,
    }
}

/// Checks, before any output is written, that no two of a command's outputs (option,
/// path) name the same path and that none lies inside a file output: `--json x --csv x`
/// would leave only one of them, `--json x.json --csv x.json/csv` fail after writing the
/// JSON. `files` are file outputs, `dirs` directories of files (`--csv DIR`; a file may go
/// into one).
pub fn check_distinct(files: &[(&str, &Path)], dirs: &[(&str, &Path)]) -> Result<(), OutputError> {
    // The files first: `outputs[..files.len()]` are the ones nothing may lie inside.
    let outputs: Vec<(&str, &Path, PathBuf)> = files
        .iter()
        .chain(dirs)
        .map(|(o, p)| (*o, *p, identity(p)))
        .collect();
    for (i, (option, path, id)) in outputs.iter().enumerate() {
        for (other, _, other_id) in &outputs[..i] {
            if id == other_id {
                return Err(OutputError::SameFile {
                    option: other.to_string(),
                    other: option.to_string(),
                    path: path.to_path_buf(),
                });
            }
        }
        for (other, other_path, other_id) in &outputs[..files.len()] {
            if id != other_id && id.starts_with(other_id) {
                return Err(OutputError::InsideFile {
                    option: option.to_string(),
                    path: path.to_path_buf(),
                    other: other.to_string(),
                    other_path: other_path.to_path_buf(),
                });
            }
        }
    }
    Ok(())
}

/// The permissions the new file gets: those of the file it replaces, otherwise read and
/// write for all less the umask (what creating the file directly would give).
#[cfg(unix)]
fn permissions_for(target: &Path) -> Permissions {
    use std::os::unix::fs::PermissionsExt;
    fs::metadata(target).map_or_else(|_| Permissions::from_mode(0o666), |m| m.permissions())
}

/// Writes `path` through `write`: into a temporary file in the same directory, renamed
/// onto `path` only once everything is written and flushed. On any error the temporary
/// file is removed and `path` keeps its old content (or stays absent). The data are not
/// forced to the disk (no fsync): a power cut may lose the new file, never half of it
/// while the old one is gone on journalled file systems.
pub fn write_file(
    option: &str,
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), OutputError> {
    let err = |e: io::Error| OutputError::Write {
        option: option.into(),
        path: path.into(),
        cause: plain(e),
    };
    let target = resolve(path);
    if is_special(&target) {
        let file = fs::OpenOptions::new()
            .write(true)
            .open(&target)
            .map_err(err)?;
        let mut out = BufWriter::new(file);
        write(&mut out).map_err(err)?;
        return out.flush().map_err(err);
    }
    let name = target
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    builder.permissions(permissions_for(&target));
    let mut tmp = builder.tempfile_in(parent_dir(&target)).map_err(err)?;
    {
        let mut out = BufWriter::new(tmp.as_file_mut());
        write(&mut out).map_err(err)?;
        out.flush().map_err(err)?;
    }
    tmp.persist(&target).map_err(|e| err(e.error))?;
    Ok(())
}

/// [`write_file`] of a text.
pub fn write_text(option: &str, path: &Path, text: &str) -> Result<(), OutputError> {
    write_file(option, path, |w| w.write_all(text.as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn leftovers(dir: &Path) -> Vec<String> {
        fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp") || n.starts_with(".bernstein-check"))
            .collect()
    }

    #[test]
    fn two_outputs_naming_one_file_are_refused_before_any_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        let same = dir.path().join(".").join("a.json");
        let b = dir.path().join("b.csv");
        assert!(check_distinct(&[("--json", &a), ("--csv", &b)], &[]).is_ok());
        let e =
            check_distinct(&[("--json", &a), ("--csv", &b), ("--png", &same)], &[]).unwrap_err();
        assert!(matches!(e, OutputError::SameFile { .. }), "{e}");
        let text = e.to_string();
        assert!(text.contains("--json") && text.contains("--png"), "{text}");
    }

    #[test]
    fn a_directory_output_is_neither_a_file_output_nor_inside_one() {
        let dir = tempfile::tempdir().unwrap();
        let json = dir.path().join("r.json");
        let csv = dir.path().join("csv");
        // Apart, and a file inside the directory of files: fine.
        assert!(check_distinct(&[("--json", &json)], &[("--csv", &csv)]).is_ok());
        assert!(check_distinct(&[("--json", &csv.join("r.json"))], &[("--csv", &csv)]).is_ok());
        // The same path, also written another way.
        for same in [json.clone(), dir.path().join(".").join("r.json")] {
            let e = check_distinct(&[("--json", &json)], &[("--csv", &same)]).unwrap_err();
            let text = e.to_string();
            assert!(matches!(e, OutputError::SameFile { .. }), "{text}");
            assert!(text.contains("--json") && text.contains("--csv"), "{text}");
        }
        // The directory inside the file.
        let e = check_distinct(&[("--json", &json)], &[("--csv", &json.join("csv"))]).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, OutputError::InsideFile { .. }), "{text}");
        assert!(
            text.starts_with("--csv ") && text.contains("inside --json"),
            "{text}"
        );
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.json");
        write_text("--json", &path, "old\n").unwrap();
        let e = write_file("--json", &path, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("--json") && msg.contains("out.json"), "{msg}");
        assert_eq!(fs::read_to_string(&path).unwrap(), "old\n");
        assert!(leftovers(dir.path()).is_empty());
        write_text("--json", &path, "new\n").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new\n");
        assert!(leftovers(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn a_replaced_file_keeps_its_permissions_and_a_link_its_target() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.json");
        write_text("--json", &real, "1").unwrap();
        fs::set_permissions(&real, Permissions::from_mode(0o640)).unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_text("--json", &link, "2").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read_to_string(&real).unwrap(), "2");
        let mode = fs::metadata(&real).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn checks_name_the_option_and_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let cases: Vec<(PathBuf, &str)> = vec![
            (dir.path().join("missing/out.json"), "does not exist"),
            (dir.path().join("out.txt"), ".txt is not supported"),
            (dir.path().join("out"), "no extension"),
            (dir.path().to_path_buf(), "is a directory"),
        ];
        for (path, want) in cases {
            let msg = check_file("--json", &path, &["json"])
                .unwrap_err()
                .to_string();
            assert!(msg.starts_with("--json "), "{msg}");
            assert!(msg.contains(&*path.to_string_lossy()), "{msg}");
            assert!(msg.contains(want), "{msg}");
        }
        check_file("--json", &dir.path().join("a.JSON"), &["json"]).unwrap();
        assert!(leftovers(dir.path()).is_empty());
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn special_files_are_written_directly() {
        check_file("--json", Path::new("/dev/null"), &["json"]).unwrap();
        write_text("--json", Path::new("/dev/null"), "x").unwrap();
        assert!(is_special(Path::new("/dev/null")));
    }
}
