//! The native app in a real window (Xvfb): it opens on the paper preset, learns, renders
//! frames, saves a screenshot of the whole window and exits cleanly; bad arguments fail
//! with a message and a non-zero exit instead of a panic.
//!
//! Needs `xvfb-run` (Debian: `apt-get install xvfb xauth`) and a Vulkan driver
//! (`mesa-vulkan-drivers`); `.ci/run` installs both.
#![cfg(feature = "app")]

use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_bernstein");

fn xvfb_run(args: &[&str]) -> Output {
    let found = Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        found,
        "xvfb-run is missing: install it with `apt-get install xvfb xauth` (the app test needs a \
         virtual X display)"
    );
    let runtime = tempfile::tempdir().expect("temp dir");
    Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24", BIN])
        .args(args)
        .env("WGPU_BACKEND", "vulkan")
        .env("XDG_RUNTIME_DIR", runtime.path())
        .output()
        .expect("run xvfb-run")
}

fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn the_window_renders_frames_saves_a_screenshot_and_exits() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("window.png");
    let png_arg = png.to_str().unwrap();
    let o = xvfb_run(&[
        "app",
        "--trials",
        "3",
        "--exit-after-frames",
        "30",
        "--screenshot",
        png_arg,
        "--report",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("wrote"), "{}", text(&o));
    assert!(stdout.contains("trials: 3"), "{}", text(&o));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));

    let img = image::open(&png).expect("a PNG").to_rgba8();
    assert_eq!(img.dimensions(), (1280, 800), "the whole window");
    // Not blank: many distinct colours, dark text and the canvas's paper white.
    let mut colours = std::collections::HashSet::new();
    let (mut dark, mut paper) = (0usize, 0usize);
    for p in img.pixels() {
        colours.insert(p.0);
        let [r, g, b, _] = p.0;
        if r < 80 && g < 80 && b < 80 {
            dark += 1;
        }
        if r > 245 && g > 245 && b > 235 {
            paper += 1;
        }
    }
    assert!(colours.len() > 200, "{} colours", colours.len());
    assert!(dark > 2_000, "{dark} dark pixels (no text or arm?)");
    assert!(paper > 100_000, "{paper} paper-white pixels (no canvas?)");
}

#[test]
fn an_unwritable_screenshot_path_fails_before_the_window_opens() {
    let o = Command::new(BIN)
        .args([
            "app",
            "--exit-after-frames",
            "1",
            "--screenshot",
            "/nonexistent-dir/x.png",
        ])
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot write the screenshot"), "{}", text(&o));
    assert!(!err.contains("panicked"), "{}", text(&o));
}

#[test]
fn without_a_display_the_app_says_so_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    let o = Command::new(BIN)
        .args(["app", "--exit-after-frames", "1", "--screenshot"])
        .arg(&png)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("no display"), "{}", text(&o));
    assert!(!err.contains("panicked"), "{}", text(&o));
    // The screenshot asked for is not written, and its check leaves nothing behind.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "{left:?} in the screenshot's folder");
}

#[test]
fn settings_that_cannot_be_simulated_are_refused_in_words() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.toml");
    let toml = bernstein::sim::task::presets::to_toml(&bernstein::sim::task::presets::paper())
        .unwrap()
        .replace("stiffness = 10.0", "stiffness = -1.0");
    assert!(toml.contains("stiffness = -1.0"), "{toml}");
    std::fs::write(&cfg, toml).unwrap();
    let o = Command::new(BIN)
        .args(["app", "--exit-after-frames", "1", "--config"])
        .arg(&cfg)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("gains.stiffness"), "{}", text(&o));
    assert!(!err.contains("panicked"), "{}", text(&o));
}

#[test]
fn an_unknown_mode_is_refused_with_the_known_ones() {
    let o = Command::new(BIN)
        .args(["app", "--mode", "juggling", "--exit-after-frames", "1"])
        .output()
        .unwrap();
    assert!(!o.status.success(), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--mode") && err.contains("juggling"),
        "{}",
        text(&o)
    );
    assert!(
        err.contains("reach, geodesic, variability, contrast"),
        "{}",
        text(&o)
    );
}
