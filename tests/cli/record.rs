//! `bernstein record`: an animated GIF of the learning with the asked size and number of
//! frames, the same bytes twice, refused up front for a wrong extension.
#![cfg(feature = "app")]

use std::process::Command;

fn bernstein(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(args)
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("the binary starts")
}

/// The frames of a GIF: (width, height, RGBA) of each, composed over the first.
pub(crate) fn frames(bytes: &[u8]) -> (u16, u16, Vec<Vec<u8>>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut d = opts.read_info(bytes).unwrap();
    let (w, h) = (d.width(), d.height());
    let mut out = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        assert_eq!(
            (f.width, f.height),
            (w, h),
            "every frame is the whole picture"
        );
        out.push(f.buffer.to_vec());
    }
    (w, h, out)
}

#[test]
fn a_recording_has_a_frame_per_step_of_each_trial_and_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let mut all = Vec::new();
    for round in 0..2 {
        let out = dir.path().join(format!("r{round}.gif"));
        let o = bernstein(&[
            "record",
            "--trials",
            "2",
            "--fps",
            "5",
            "--speed",
            "2",
            "--width",
            "160",
            "--height",
            "100",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        all.push(std::fs::read(&out).unwrap());
    }
    assert_eq!(all[0], all[1], "the same bytes twice");
    let (w, h, f) = frames(&all[0]);
    assert_eq!((w, h), (160, 100));
    // T = 2 s at 2× speed and 5 fps: 5 frames a trial.
    assert_eq!(f.len(), 10);
    // The pen moves: consecutive frames differ, and the last shows more ink than the first.
    assert!(f.windows(2).all(|p| p[0] != p[1]));
    let paper = |px: &[u8]| {
        px.chunks(4)
            .filter(|c| c[0] > 240 && c[1] > 240 && c[2] > 240)
            .count()
    };
    assert!(paper(&f[9]) < paper(&f[0]));
}

#[test]
fn a_wrong_extension_is_refused_before_the_work() {
    let o = bernstein(&["record", "--trials", "2", "--out", "x.mp4"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
}
