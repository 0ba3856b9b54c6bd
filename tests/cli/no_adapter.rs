//! Without any usable graphics adapter, a command that renders says so in one line (with
//! what to install) and fails; it does not panic and writes no file. The backend is
//! chosen for the child process only, so the other tests keep theirs.
#![cfg(feature = "app")]

use std::process::Command;

#[test]
fn no_adapter_is_one_error_line_not_a_panic() {
    // A backend this platform does not have (Metal off Apple platforms, DX12 off Windows).
    let backend = if cfg!(target_vendor = "apple") {
        "dx12"
    } else {
        "metal"
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("shot.png");
    let o = Command::new(env!("CARGO_BIN_EXE_bernstein"))
        .args(["screenshot", "--trials", "1", "--out"])
        .arg(&out)
        .env("WGPU_BACKEND", backend)
        .output()
        .expect("the binary starts");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("no graphics adapter found"), "{stderr}");
    assert!(stderr.contains("mesa-vulkan-drivers"), "{stderr}");
    assert!(!out.exists(), "no file is written");
}
