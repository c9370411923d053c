//! The short bounded fuzz run of `cargo test --workspace` (issue 13): seeded
//! mutations of every corpus, in-process, none may panic.
//!
//! `POPUP_FUZZ_CASES` sets the cases per kind (default below); `POPUP_FUZZ_SEED`
//! the seed (default 13). A failure lists each panicking case's input.

use popup_fuzz::{bounded_run, corpus, Kind};

/// Cases per kind: the whole test stays within ~30 s in the debug test profile.
const DEFAULT_CASES: u64 = 1000;

fn env_u64(key: &str, default: u64) -> u64 {
    std::env::var(key)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn check(kind: Kind) {
    assert!(!corpus(kind).is_empty(), "no corpus for {}", kind.name());
    let cases = env_u64("POPUP_FUZZ_CASES", DEFAULT_CASES);
    let seed = env_u64("POPUP_FUZZ_SEED", 13);
    let t0 = std::time::Instant::now();
    let r = bounded_run(kind, seed, cases);
    eprintln!(
        "{}: {cases} cases, {} accepted, {} rejected, {} panics in {:.2} s",
        kind.name(),
        r.accepted,
        r.rejected,
        r.panics.len(),
        t0.elapsed().as_secs_f64()
    );
    let report: Vec<String> = r
        .panics
        .iter()
        .take(5)
        .map(|(i, input, msg)| {
            format!(
                "case {i} panicked: {msg}\n--- input ---\n{}\n---",
                String::from_utf8_lossy(input)
            )
        })
        .collect();
    assert!(
        r.panics.is_empty(),
        "{}: {} of {cases} mutated inputs panicked (seed {seed}):\n{}",
        kind.name(),
        r.panics.len(),
        report.join("\n")
    );
    // The mutator must leave some inputs valid and break others, or the run
    // tests nothing.
    if kind != Kind::ShardArg {
        assert!(
            r.rejected > 0,
            "{}: no mutated input was rejected",
            kind.name()
        );
    }
}

#[test]
fn scene() {
    check(Kind::Scene)
}
#[test]
fn urdf() {
    check(Kind::Urdf)
}
#[test]
fn sidecar() {
    check(Kind::Sidecar)
}
#[test]
fn plan() {
    check(Kind::Plan)
}
#[test]
fn path_csv() {
    check(Kind::PathCsv)
}
#[test]
fn defects() {
    check(Kind::Defects)
}
#[test]
fn campaign_spec() {
    check(Kind::CampaignSpec)
}
#[test]
fn settings() {
    check(Kind::Settings)
}
#[test]
fn shard() {
    check(Kind::Shard)
}
#[test]
fn shard_arg() {
    check(Kind::ShardArg)
}
