//! Replays `regressions/<kind>/*`: inputs that panicked, aborted or hung once
//! (each file named for its bug). Each must now be handled without a panic;
//! a file whose name starts with `reject_` must be refused with an error
//! (its name says which) and one starting with `accept_` accepted.

use popup_fuzz::{regressions, run, Kind, Outcome};

#[test]
fn every_regression_is_handled_without_panic() {
    let mut n = 0;
    let mut failures = Vec::new();
    for kind in Kind::ALL {
        for (path, input) in regressions(kind) {
            n += 1;
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            match run(kind, &input) {
                Outcome::Panicked(m) => failures.push(format!("{name}: panicked: {m}")),
                Outcome::Accepted if name.starts_with("reject_") => {
                    failures.push(format!("{name}: accepted, expected an error"))
                }
                Outcome::Rejected(e) if name.starts_with("accept_") => {
                    failures.push(format!("{name}: rejected: {e}"))
                }
                Outcome::Rejected(e) => eprintln!("{}/{name}: {e}", kind.name()),
                Outcome::Accepted => eprintln!("{}/{name}: accepted", kind.name()),
            }
        }
    }
    assert!(n > 0, "no regression files found");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
