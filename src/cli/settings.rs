//! Where the settings of a command come from (in the library, shared with the Python
//! package).

pub use bernstein::experiments::settings_args::SettingsArgs;
