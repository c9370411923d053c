//! popup-fuzz: deterministic mutation fuzzing of popup's inputs on stable Rust.
//!
//! - [`mutate`]: a seeded mutator (hostile numbers, scaled numbers, strings,
//!   control characters, deleted/duplicated/swapped lines, truncation, byte flips).
//! - [`targets`]: one in-process target per input kind, calling the library
//!   parse and validate functions the CLI calls, under `catch_unwind`.
//! - `corpus/<kind>/`: the seed inputs (copies of the shipped files, small).
//! - `regressions/<kind>/`: inputs that once panicked, aborted or hung, each
//!   named for its bug; `tests/regressions.rs` replays them.
//! - `tests/bounded.rs`: the short bounded run of `cargo test --workspace`.
//! - `src/bin/popup-mutate.rs`: the CLI-level campaign (the release `popup`
//!   binary as a child process with a timeout and a memory limit).

pub mod mutate;
pub mod targets;

pub use mutate::{mutate, Rng};
pub use targets::{corpus, regressions, run, Kind, Outcome};

/// Run `cases` seeded mutations of the corpus of `kind` in-process; returns
/// the panics as (case index, input, message), and the numbers of accepted
/// and rejected cases.
pub fn bounded_run(kind: Kind, seed: u64, cases: u64) -> BoundedResult {
    let seeds = corpus(kind);
    let mut res = BoundedResult::default();
    if seeds.is_empty() {
        return res;
    }
    for i in 0..cases {
        let mut rng = Rng::for_case(seed ^ kind as u64, i);
        let (_, base) = rng.pick(&seeds);
        let input = mutate(base, &mut rng);
        match run(kind, &input) {
            Outcome::Accepted => res.accepted += 1,
            Outcome::Rejected(_) => res.rejected += 1,
            Outcome::Panicked(m) => res.panics.push((i, input, m)),
        }
    }
    res
}

/// What [`bounded_run`] found.
#[derive(Debug, Default)]
pub struct BoundedResult {
    pub accepted: u64,
    pub rejected: u64,
    pub panics: Vec<(u64, Vec<u8>, String)>,
}
