//! The layers import in one direction only (ARCHITECTURE.md): the simulation (`src/sim`)
//! and the experiment layer (`src/experiments`; each experiment's app side is in
//! `src/app/modes`) use no graphics, window or web crate and nothing of `app`,
//! `ui`, `view`, `render`, `web`; the simulation knows nothing of the experiments or
//! the registry; `render` knows nothing of `app`, `ui` or the experiments.
//!
//! The checker is itself tested on a tree with a deliberate violation, so this test can
//! fail.

use std::path::{Path, PathBuf};

/// What must not appear in the code (outside comments) of a layer.
const NO_GRAPHICS: &[&str] = &[
    "crate::app",
    "crate::ui",
    "crate::view",
    "crate::render",
    "crate::web",
    "egui",
    "eframe",
    "wgpu",
    "winit",
    "web_sys",
    "wasm_bindgen",
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every `file:line: text` under `dir` (files for which `skip` is false) whose code
/// mentions one of `forbidden`.
fn violations(dir: &Path, forbidden: &[&str], skip: impl Fn(&Path) -> bool) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(dir, &mut files);
    files.sort();
    let mut out = Vec::new();
    for f in files.iter().filter(|f| !skip(f)) {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if let Some(word) = forbidden.iter().find(|w| code.contains(*w)) {
                out.push(format!(
                    "{}:{}: `{word}` in {}",
                    f.display(),
                    i + 1,
                    line.trim()
                ));
            }
        }
    }
    out
}

fn src(sub: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(sub)
}

#[test]
fn the_simulation_imports_no_graphics_and_no_experiment_layer() {
    let mut forbidden = NO_GRAPHICS.to_vec();
    forbidden.extend(["crate::experiments", "crate::registry"]);
    let v = violations(&src("sim"), &forbidden, |_| false);
    assert!(v.is_empty(), "{}", v.join("\n"));
}

#[test]
fn the_experiment_layer_imports_no_graphics() {
    let v = violations(&src("experiments"), NO_GRAPHICS, |_| false);
    assert!(v.is_empty(), "{}", v.join("\n"));
}

#[test]
fn the_renderer_imports_nothing_of_the_app() {
    let v = violations(
        &src("render"),
        &[
            "crate::app",
            "crate::ui",
            "crate::experiments",
            "crate::registry",
        ],
        |_| false,
    );
    assert!(v.is_empty(), "{}", v.join("\n"));
}

#[test]
fn the_checker_catches_a_violation() {
    let dir = tempfile::tempdir().unwrap();
    let exp = dir.path().join("reach");
    std::fs::create_dir_all(&exp).unwrap();
    std::fs::write(
        exp.join("mod.rs"),
        "//! uses crate::app in a comment only\nuse crate::app::canvas;\n",
    )
    .unwrap();
    std::fs::write(exp.join("view.rs"), "use egui::Ui;\n").unwrap();
    let v = violations(dir.path(), NO_GRAPHICS, |_| false);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(
        v.iter()
            .any(|l| l.contains("mod.rs:2") && l.contains("crate::app")),
        "{v:?}"
    );
    assert!(
        v.iter()
            .any(|l| l.contains("view.rs:1") && l.contains("egui")),
        "{v:?}"
    );
    // A file that is skipped is not read.
    assert_eq!(
        violations(dir.path(), NO_GRAPHICS, |p| p.ends_with("view.rs")).len(),
        1
    );
}
