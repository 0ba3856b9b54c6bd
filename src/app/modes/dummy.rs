//! The app side of the test-only mode (`crate::experiments::dummy`): nothing but the
//! defaults of [`JobModeView`].

use crate::app::job_mode_view::JobModeView;
use crate::experiments::dummy::Dummy;

/// The app side of the test-only mode: nothing but the defaults.
#[derive(Debug, Default)]
pub struct DummyView;

impl JobModeView for DummyView {
    type Mode = Dummy;
    const MODE: &'static Dummy = &Dummy;
}

#[cfg(test)]
mod tests {
    use glam::UVec2;

    use super::*;
    use crate::sim::task::presets;

    #[test]
    fn a_mode_with_nothing_but_defaults_has_a_view() {
        let s = presets::paper();
        let mut v = crate::app::job_view::new_view::<DummyView>(&s, false);
        assert_eq!(v.mode().key(), Dummy::KEY_STR);
        v.update(&s, 0.0, false);
        v.poll();
        assert!(v.has_result() && v.error().is_none());
        assert!(v.default_scene(&s, UVec2::new(100, 100)).is_ok());
        // Its exports: the settings, no table, no figures (nothing faked).
        assert!(v.export_csv().is_none() && v.export_figures().is_empty());
        let (file, text) = v.export_settings(&s).unwrap();
        assert_eq!(file, format!("bernstein-{}.toml", Dummy::KEY_STR));
        assert_eq!(presets::parse("x", &text).unwrap(), s);
    }
}
