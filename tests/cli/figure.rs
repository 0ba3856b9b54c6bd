//! `bernstein figure`: the paper's figures as SVG and PNG, the same bytes twice, and bad
//! requests refused before any work with the option named.
#![cfg(feature = "app")]

use std::process::Command;

fn bernstein(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(args)
        .output()
        .expect("the binary starts")
}

#[test]
fn figures_are_written_deterministically_as_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    for (fig, ext) in [("5", "svg"), ("error", "png")] {
        let mut bytes = Vec::new();
        for round in 0..2 {
            let out = dir.path().join(format!("f{round}.{ext}"));
            let o = bernstein(&[
                "figure",
                "--fig",
                fig,
                "--trials",
                "1,2",
                "--dpi",
                "60",
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            bytes.push(std::fs::read(&out).unwrap());
        }
        assert_eq!(bytes[0], bytes[1], "figure {fig} .{ext}");
        if ext == "svg" {
            let text = String::from_utf8(bytes[0].clone()).unwrap();
            // Two trials, the target and two postures; labels as text.
            assert_eq!(text.matches("<polyline").count(), 5);
            let lines: Vec<&str> = text.lines().map(str::trim).collect();
            assert!(
                lines.contains(&"trial 2") && lines.contains(&"x [mm]"),
                "labels as text"
            );
        } else {
            let img = image::load_from_memory(&bytes[0]).unwrap();
            // 160 × 110 mm at 60 dpi.
            assert_eq!((img.width(), img.height()), (378, 260));
        }
    }
}

#[test]
fn an_unknown_figure_or_extension_is_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let jpg = dir.path().join("f.jpg");
    for (args, needle) in [
        (vec!["figure", "--fig", "8", "--out", "x.svg"], "--fig"),
        (
            vec!["figure", "--fig", "5", "--out", jpg.to_str().unwrap()],
            "--out",
        ),
        (
            vec!["figure", "--fig", "5", "--trials", "0", "--out", "x.svg"],
            "--trials",
        ),
    ] {
        let o = bernstein(&args);
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert!(!jpg.exists(), "nothing written");
}
