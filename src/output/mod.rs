//! Output files: checked before the work starts, written so that they are never left
//! half-written.
//!
//! * [`check_file`] refuses an output path before any computation: its directory must exist
//!   and take new files, the path must not be a directory and its extension must be one the
//!   output writes.
//! * [`write_file`] writes to a temporary file beside the target and renames it into place,
//!   so a full disk, a signal or a crash leaves either the old file or the complete new one
//!   (the rename is atomic within a file system). Special files that exist already, such as
//!   `/dev/stdout` or a named pipe, are written directly: they cannot be replaced.
//! * [`CsvDir`] is a directory of per-trial files that never mixes two runs.
//!
//! Every error names the option and the file.

mod csv_dir;
mod file;
mod numbers;

pub use csv_dir::CsvDir;
pub use file::{OutputError, check_distinct, check_file, write_file, write_text};
pub use numbers::short_numbers;
