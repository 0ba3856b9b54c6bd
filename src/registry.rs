//! The one registry of experiments: the mode picker, the link (`mode=`), `bernstein app
//! --mode`, the CLI subcommands, the per-mode snapshot test and the browser test all read
//! this list. **Adding an experiment is its folder under `src/experiments/`, its app side
//! in `src/app/modes/`, and one line in [`every_mode`]**, which declares both and lists
//! the experiment in [`MODES`] (see ARCHITECTURE.md).
//!
//! This file joins the experiment layer (which knows nothing of the app) to the app side
//! of each mode: with feature `app`, an entry also says how to make the mode's view.

use crate::experiments::DynMode;

/// A registered experiment.
pub struct Entry {
    pub mode: &'static dyn DynMode,
    /// Makes the mode's app side from the learning settings; `threaded`: run its work on
    /// a thread of its own (natively) rather than time-sliced inline (web).
    #[cfg(feature = "app")]
    pub view: fn(&crate::sim::Settings, bool) -> Box<dyn crate::app::mode_view::ModeView>,
}

/// An entry for the mode value `$m` of type `$t` (its view made by
/// [`crate::app::mode_view::NewView`]).
macro_rules! entry {
    ($m:expr, $t:ty) => {
        $crate::registry::Entry {
            mode: &$m,
            #[cfg(feature = "app")]
            view: <$t as $crate::app::mode_view::NewView>::new_view,
        }
    };
}
#[cfg(test)]
pub(crate) use entry;

/// The registry itself, the one list of experiments: `folder => Type`, in picker order
/// (the first is the default). Every reader expands it through a callback macro:
/// `src/experiments/mod.rs` declares the experiment folders (`crate::experiments::folder`),
/// `src/app/modes/mod.rs` the app side of each (`crate::app::modes::folder`), and this file
/// lists `folder::Type` in [`MODES`].
macro_rules! every_mode {
    ($then:ident) => {
        $then! {
            learning => Learning,
            reach => Reach,
            geodesic => GeodesicMode,
            variability => Variability,
            contrast => Contrast,
            handwriting => Handwriting,
            sweep => GainMap,
        }
    };
}
pub(crate) use every_mode;

macro_rules! list_modes {
    ($($folder:ident => $t:ident),+ $(,)?) => {
        /// Every experiment, in the order of the mode picker; the first is the default.
        pub static MODES: &[Entry] = &[$(entry!(
            crate::experiments::$folder::$t,
            crate::experiments::$folder::$t
        )),+];
    };
}
every_mode!(list_modes);

/// The registered modes (with, in the crate's own unit tests, a test-only one).
pub fn modes() -> impl Iterator<Item = &'static Entry> {
    let extra: &'static [Entry] = {
        #[cfg(test)]
        {
            crate::experiments::dummy::ENTRIES
        }
        #[cfg(not(test))]
        {
            &[]
        }
    };
    MODES.iter().chain(extra.iter())
}

/// The mode registered under `key`.
pub fn find(key: &str) -> Option<&'static Entry> {
    modes().find(|e| e.mode.key() == key)
}

/// The keys of every mode, in registry order.
pub fn keys() -> Vec<&'static str> {
    modes().map(|e| e.mode.key()).collect()
}

/// The default mode (learning).
pub fn default_key() -> &'static str {
    MODES[0].mode.key()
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
        assert_eq!(default_key(), "learning");
    }

    #[test]
    fn the_test_only_mode_is_registered_and_its_link_is_understood() {
        let key = crate::experiments::dummy::Dummy::KEY_STR;
        assert!(keys().contains(&key));
        let frag = crate::urlstate::with_mode(
            crate::urlstate::to_fragment(&crate::sim::presets::paper()),
            Some(key),
        );
        let parsed = crate::urlstate::mode_key(&frag);
        assert_eq!(
            parsed.as_deref().and_then(find).map(|e| e.mode.key()),
            Some(key)
        );
    }
}
