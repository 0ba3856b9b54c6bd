//! A directory of per-trial files that never mixes the files of two runs.

use std::collections::BTreeSet;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::file::{OutputError, check_dir_writable, write_file};

/// A directory the files of one run go into, each written atomically ([`write_file`]).
///
/// Files of an earlier run found there (those `is_run_file` recognises) refuse the
/// directory unless `force` is given; then those the new run does not write again are
/// removed by [`CsvDir::finish`], so the directory only ever holds one run.
#[derive(Debug)]
pub struct CsvDir {
    option: String,
    dir: PathBuf,
    stale: BTreeSet<PathBuf>,
}

impl CsvDir {
    /// Checks the directory before the work starts (nothing is created yet): an existing
    /// directory that takes new files, or a path whose nearest existing ancestor does.
    pub fn check(
        option: &str,
        dir: &Path,
        force: bool,
        is_run_file: impl Fn(&str) -> bool,
    ) -> Result<CsvDir, OutputError> {
        let mut stale = BTreeSet::new();
        if dir.exists() {
            // A path that exists but is no directory fails in the check below.
            if let Ok(entries) = fs::read_dir(dir) {
                for entry in entries.flatten() {
                    let name = entry.file_name();
                    if name.to_str().is_some_and(&is_run_file) {
                        stale.insert(entry.path());
                    }
                }
            }
            check_dir_writable(option, dir, dir)?;
            if let (false, Some(first)) = (force, stale.first()) {
                return Err(OutputError::EarlierRun {
                    option: option.into(),
                    path: dir.into(),
                    count: stale.len(),
                    example: first
                        .file_name()
                        .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
                });
            }
        } else {
            let ancestor = dir
                .ancestors()
                .skip(1)
                .map(|a| {
                    if a.as_os_str().is_empty() {
                        Path::new(".")
                    } else {
                        a
                    }
                })
                .find(|a| a.exists())
                .unwrap_or(Path::new("."));
            check_dir_writable(option, dir, ancestor)?;
        }
        Ok(CsvDir {
            option: option.into(),
            dir: dir.into(),
            stale,
        })
    }

    /// Creates the directory (and its missing parents).
    pub fn create(&self) -> Result<(), OutputError> {
        fs::create_dir_all(&self.dir).map_err(|cause| OutputError::Write {
            option: self.option.clone(),
            path: self.dir.clone(),
            cause,
        })
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Writes the file `name` in the directory atomically.
    pub fn write(
        &mut self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        let path = self.dir.join(name);
        write_file(&self.option, &path, write)?;
        self.stale.remove(&path);
        Ok(())
    }

    /// Removes the files of the earlier run that this run did not write again.
    pub fn finish(self) -> Result<(), OutputError> {
        for path in self.stale {
            match fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == io::ErrorKind::NotFound => {}
                Err(cause) => {
                    return Err(OutputError::Write {
                        option: self.option,
                        path,
                        cause,
                    });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn is_trial(name: &str) -> bool {
        name.starts_with("trial-") && name.ends_with(".csv")
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn an_earlier_run_is_refused_and_replaced_whole_with_force() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("csv");
        let mut first = CsvDir::check("--csv", &dir, false, is_trial).unwrap();
        first.create().unwrap();
        for k in 1..=4 {
            first
                .write(&format!("trial-{k}.csv"), |w| w.write_all(b"t\n"))
                .unwrap();
        }
        fs::write(dir.join("notes.txt"), "mine").unwrap();
        first.finish().unwrap();

        let msg = CsvDir::check("--csv", &dir, false, is_trial)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("--csv") && msg.contains("csv: holds 4 files"),
            "{msg}"
        );
        assert!(
            msg.contains("trial-1.csv") && msg.contains("--force"),
            "{msg}"
        );

        let mut second = CsvDir::check("--csv", &dir, true, is_trial).unwrap();
        second
            .write("trial-1.csv", |w| w.write_all(b"new\n"))
            .unwrap();
        second.finish().unwrap();
        assert_eq!(names(&dir), ["notes.txt", "trial-1.csv"]);
        assert_eq!(
            fs::read_to_string(dir.join("trial-1.csv")).unwrap(),
            "new\n"
        );
    }

    #[test]
    fn a_directory_under_a_file_is_refused() {
        let root = tempfile::tempdir().unwrap();
        let file = root.path().join("f");
        fs::write(&file, "x").unwrap();
        let msg = CsvDir::check("--csv", &file.join("sub"), false, is_trial)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("is not a directory"), "{msg}");
        let msg = CsvDir::check("--csv", &file, false, is_trial)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("is not a directory"), "{msg}");
    }
}
