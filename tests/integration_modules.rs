//! The model, planner and verifier crates build their integration tests as
//! one binary each (`<crate>/tests/integration.rs`, `autotests = false`):
//! a `tests/*.rs` file that is not one of its `#[path]` modules would not
//! be built or run. This test fails then, naming the file.

use std::path::Path;

#[test]
fn every_crate_test_file_is_a_module_of_its_integration_binary() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for krate in ["model", "planner", "verifier"] {
        let dir = root.join(krate).join("tests");
        let list = std::fs::read_to_string(dir.join("integration.rs")).unwrap();
        let mut files = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            if name.ends_with(".rs") && name != "integration.rs" {
                files += 1;
                assert!(
                    list.contains(&format!("#[path = \"{name}\"]")),
                    "{krate}/tests/{name} is not a module of {krate}/tests/integration.rs: its tests would not run"
                );
            }
        }
        assert!(files > 0, "{krate}/tests has no test files");
    }
}
