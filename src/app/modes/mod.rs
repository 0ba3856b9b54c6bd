//! The app side of every experiment, one file (or folder) per line of the registry
//! (`crate::registry::every_mode`): its `JobModeView` (panel, summary, plots, scene,
//! legend, what a canvas click means) or, for learning, its whole view.

// One module per experiment of the registry.
macro_rules! declare_views {
    ($($folder:ident => $t:ident),+ $(,)?) => {
        $(pub mod $folder;)+
    };
}
crate::registry::every_mode!(declare_views);
