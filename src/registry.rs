//! The one registry of modes: the mode picker, the link (`mode=`), `bernstein app
//! --mode`, the CLI subcommands, the per-mode snapshot test and the browser test all read
//! [`MODES`]. **Adding a mode is its folder under `src/experiments/`, its app side in
//! `src/app/modes/`, and one line in [`MODES`]** (see ARCHITECTURE.md, "How to add a
//! mode"); a test checks that every folder there is registered.
//!
//! This file joins the experiment layer (which knows nothing of the app) to the app side
//! of each mode: with feature `app`, an entry also says how to make the mode's view.

use crate::experiments::{self, DynMode};

/// A registered mode: its experiment (key, label, blurb, CLI, run) and, with feature
/// `app`, the function that makes its view.
pub struct ModeEntry {
    pub mode: &'static dyn DynMode,
    /// Makes the mode's app side from the learning settings; `threaded`: run its work on
    /// a thread of its own (natively) rather than time-sliced inline (web).
    #[cfg(feature = "app")]
    pub view: crate::app::mode_view::MakeView,
}

/// Every mode, in the order of the mode picker; [`default_key`] is the one the app opens.
pub static MODES: &[ModeEntry] = &[
    ModeEntry {
        mode: &experiments::learning::Learning,
        #[cfg(feature = "app")]
        view: crate::app::modes::learning::new_view,
    },
    ModeEntry {
        mode: &experiments::reach::Reach,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::reach::ReachView>,
    },
    ModeEntry {
        mode: &experiments::geodesic::Geodesic,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::geodesic::GeodesicView>,
    },
    ModeEntry {
        mode: &experiments::variability::Variability,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::variability::VariabilityView>,
    },
    ModeEntry {
        mode: &experiments::contrast::Contrast,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::contrast::ContrastView>,
    },
    ModeEntry {
        mode: &experiments::compare::Compare,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::compare::CompareView>,
    },
    ModeEntry {
        mode: &experiments::handwriting::Handwriting,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::handwriting::HandwritingView>,
    },
    ModeEntry {
        mode: &experiments::sweep::Sweep,
        #[cfg(feature = "app")]
        view: crate::app::job_view::new_view::<crate::app::modes::sweep::SweepView>,
    },
];

/// The modes registered only in the crate's own unit tests: they show that a new mode
/// appears in the picker, the link parser and the CLI without any of them being touched.
#[cfg(test)]
static TEST_MODES: &[ModeEntry] = &[ModeEntry {
    mode: &experiments::dummy::Dummy,
    #[cfg(feature = "app")]
    view: crate::app::job_view::new_view::<crate::app::modes::dummy::DummyView>,
}];

/// The registered modes (with, in the crate's own unit tests, the test-only ones).
pub fn modes() -> impl Iterator<Item = &'static ModeEntry> {
    #[cfg(test)]
    let extra = TEST_MODES;
    #[cfg(not(test))]
    let extra: &[ModeEntry] = &[];
    MODES.iter().chain(extra)
}

/// The mode registered under `key`.
pub fn find(key: &str) -> Option<&'static ModeEntry> {
    modes().find(|e| e.mode.key() == key)
}

/// The keys of every mode, in registry order.
pub fn keys() -> Vec<&'static str> {
    modes().map(|e| e.mode.key()).collect()
}

/// The mode the app opens and links leave out: Learning (α).
pub fn default_key() -> &'static str {
    experiments::learning::Learning::KEY
}

/// The subcommand of every registered mode that has one, in registry order, each
/// passed through `common` (which adds the options every command shares: where the
/// settings come from, `--json`).
pub fn subcommands(common: impl Fn(clap::Command) -> clap::Command) -> Vec<clap::Command> {
    modes()
        .filter_map(|e| e.mode.cli_command())
        .map(common)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_found() {
        let keys = keys();
        for (i, k) in keys.iter().enumerate() {
            assert!(!keys[..i].contains(k), "{k} twice");
            assert_eq!(find(k).map(|e| e.mode.key()), Some(*k));
        }
        assert!(find("nope").is_none());
        assert!(find(default_key()).is_some());
    }

    /// The names under `dir` that are folders (`folders`) or Rust files and folders
    /// (otherwise), without `mod.rs` and the `.rs`.
    fn entries(dir: &str, folders: bool) -> Vec<String> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .flatten()
            .filter_map(|e| {
                let name = e.file_name().into_string().ok()?;
                if e.path().is_dir() {
                    Some(name)
                } else if folders || name == "mod.rs" {
                    None
                } else {
                    name.strip_suffix(".rs").map(str::to_string)
                }
            })
            .collect();
        names.sort();
        names
    }

    #[test]
    fn every_experiment_folder_and_app_side_is_a_registered_mode() {
        let mut keys: Vec<String> = keys().iter().map(|k| k.to_string()).collect();
        keys.sort();
        assert_eq!(
            entries("src/experiments", true),
            keys,
            "the folders under src/experiments/ and the keys of the registry"
        );
        #[cfg(feature = "app")]
        assert_eq!(
            entries("src/app/modes", false),
            keys,
            "the files and folders under src/app/modes/ and the keys of the registry"
        );
    }

    #[test]
    fn every_registered_mode_with_a_command_is_a_subcommand() {
        let names: Vec<String> = subcommands(|c| c)
            .iter()
            .map(|c| c.get_name().to_string())
            .collect();
        let with_command: Vec<&str> = modes()
            .filter(|e| e.mode.key() != default_key())
            .map(|e| e.mode.key())
            .collect();
        assert_eq!(names, with_command);
        // Learning's command is `run`, not one of these.
        assert!(!names.iter().any(|n| n == default_key()));
    }

    #[test]
    fn the_test_only_mode_is_registered_and_its_link_is_understood() {
        let key = experiments::dummy::Dummy::KEY_STR;
        assert!(keys().contains(&key));
        assert!(subcommands(|c| c).iter().any(|c| c.get_name() == key));
        let frag = crate::urlstate::with_mode(
            crate::urlstate::to_fragment(&crate::sim::task::presets::paper()),
            Some(key),
        );
        let parsed = crate::urlstate::mode_key(&frag);
        assert_eq!(
            parsed.as_deref().and_then(find).map(|e| e.mode.key()),
            Some(key)
        );
    }
}
