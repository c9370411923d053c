//! The vendored rapier is crates.io's 0.36.1 plus exactly the documented
//! patch, pinned and locked (issue 16: a 0.36.x release would leave the
//! `[patch]` unused with only a warning). The check itself is
//! `vendor/check-rapier.sh`; this test makes `cargo test --workspace` run it.

use std::process::Command;

#[test]
fn vendored_rapier_is_the_registry_package_plus_the_documented_patch() {
    let out = Command::new("bash")
        .arg("vendor/check-rapier.sh")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("bash runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    assert!(text.contains("pinned and locked"), "{text}");
}
