//! `popup bench --toppra PYTHON`: `ra` beside TOPP-RA (the `toppra` Python
//! package) on the 7-DOF bench path, in blocks of runs taken in turn so
//! that both see the machine in the same state (issue "Speed": `ra` ≤ 1/30
//! of toppra, in the same run).
//!
//! The peer is `planner/benches/toppra_peer.py` (compiled into the binary),
//! run by the given interpreter, which must have toppra; it times the same
//! problem (its docstring says what it counts) and answers a JSON line per
//! run.

use anyhow::{anyhow, bail, Context, Result};
use popup_planner::bench_cases;
use popup_planner::timescale::{uniform_grid, PreparedProblem, Solver, TimeScalingSettings};
use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Instant;

/// The peer script, run with `PYTHON -c`.
const PEER: &str = include_str!("../../planner/benches/toppra_peer.py");

/// A running peer: the interpreter with the script, answering a line per
/// request.
pub struct Peer {
    python: PathBuf,
    child: Child,
    to: ChildStdin,
    from: BufReader<ChildStdout>,
    /// "toppra 0.6.10, numpy …, scipy …, Python …".
    pub versions: String,
}

impl Peer {
    /// Starts `python` with the peer script and reads its versions line
    /// (an error names the interpreter and what it lacks).
    pub fn start(python: &Path) -> Result<Self> {
        // One thread for numpy's BLAS, as `ra` on this path runs on one: its
        // idle threads would otherwise share the cores with `ra`'s runs.
        let mut child = Command::new(python)
            .arg("-c")
            .arg(PEER)
            .env("OPENBLAS_NUM_THREADS", "1")
            .env("OMP_NUM_THREADS", "1")
            .env("MKL_NUM_THREADS", "1")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .with_context(|| {
                format!(
                    "--toppra {}: cannot run it (expected a Python interpreter with toppra: \
                     python3 -m venv V && V/bin/pip install toppra==0.6.10, then --toppra V/bin/python)",
                    python.display()
                )
            })?;
        let (Some(to), Some(from)) = (child.stdin.take(), child.stdout.take()) else {
            bail!("--toppra {}: no pipes to the interpreter", python.display());
        };
        let mut peer = Self {
            python: python.to_path_buf(),
            child,
            to,
            from: BufReader::new(from),
            versions: String::new(),
        };
        let hello = peer.read().map_err(|e| {
            anyhow!("{e:#} (expected an interpreter with toppra: pip install toppra==0.6.10)")
        })?;
        let v = |k: &str| hello[k].as_str().unwrap_or("?").to_string();
        peer.versions = format!(
            "toppra {}, numpy {}, scipy {}, Python {}",
            v("toppra"),
            v("numpy"),
            v("scipy"),
            v("python")
        );
        Ok(peer)
    }

    /// The next answer line, as JSON; its `error` as an error.
    fn read(&mut self) -> Result<Value> {
        let mut line = String::new();
        let n = self
            .from
            .read_line(&mut line)
            .with_context(|| format!("--toppra {}: reading its answer", self.python.display()))?;
        if n == 0 {
            bail!(
                "--toppra {}: the interpreter ended without an answer (its messages are above)",
                self.python.display()
            );
        }
        let value: Value = serde_json::from_str(&line).with_context(|| {
            format!(
                "--toppra {}: expected a JSON line, got {:?}",
                self.python.display(),
                line.trim_end()
            )
        })?;
        if let Some(e) = value["error"].as_str() {
            bail!("--toppra {}: {e}", self.python.display());
        }
        Ok(value)
    }

    /// One timed toppra run of `request` (a JSON line): (wall time in ms,
    /// duration in s).
    fn run(&mut self, request: &str) -> Result<(f64, f64)> {
        writeln!(self.to, "{request}")
            .and_then(|_| self.to.flush())
            .with_context(|| format!("--toppra {}: sending a request", self.python.display()))?;
        let answer = self.read()?;
        match (answer["ms"].as_f64(), answer["duration"].as_f64()) {
            (Some(ms), Some(d)) => Ok((ms, d)),
            _ => Err(anyhow!(
                "--toppra {}: expected {{\"ms\", \"duration\"}}, got {answer}",
                self.python.display()
            )),
        }
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        // The script holds nothing to save.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Blocks of runs on each side, taken in turn.
const ROUNDS: usize = 3;

/// Prints, for N = 100…2000, the medians of [`ROUNDS`] blocks of `repeat`
/// runs of `ra` (prep + solve) and of toppra taken in turn (each block
/// after one run that is not timed), their ratio and both durations.
///
/// Blocks, not single runs in turn: both sides see the machine in the same
/// minutes, and each runs warm. A Python run between two of `ra`'s leaves
/// `ra` its caches cold: run by run in turn, `ra` read 0.69–1.02 ms at
/// N = 1000 where its blocks read 0.45–0.48.
pub fn toppra_figures(peer: &mut Peer, repeat: usize) -> Result<()> {
    let path = bench_cases::bench_path()?;
    let limits = bench_cases::bench_kinematic_limits();
    let waypoints: Vec<Vec<f64>> = bench_cases::bench_waypoints()
        .iter()
        .map(|w| w.iter().copied().collect())
        .collect();
    let settings = TimeScalingSettings {
        solver: Solver::Ra,
        ..Default::default()
    };
    outln!();
    outln!(
        "time scaling, the 7-DOF path beside TOPP-RA ({}, seidel), the same path, limits and grid; \
         {ROUNDS} blocks of {repeat} runs each taken in turn, medians",
        peer.versions
    );
    outln!(
        "  {:<6}  {:>12}  {:>14}  {:>11}  {:>16}  {:>16}  {:>10}",
        "N",
        "ra [ms]",
        "toppra [ms]",
        "toppra / ra",
        "ra duration [s]",
        "toppra dur. [s]",
        "rel. diff."
    );
    for n in [100, 500, 1000, 2000] {
        let grid = uniform_grid(0.0, 1.0, n);
        let request = json!({
            "waypoints": waypoints,
            "vmax": vec![bench_cases::BENCH_VELOCITY; 7],
            "amax": vec![bench_cases::BENCH_ACCELERATION; 7],
            "intervals": n,
        })
        .to_string();
        let ra_once = || -> Result<(f64, f64)> {
            let t0 = Instant::now();
            let out = PreparedProblem::new(&path, None, &limits, &grid, &settings)?.solve();
            Ok((t0.elapsed().as_secs_f64() * 1e3, out.duration))
        };
        let (mut ours, mut theirs) = (Vec::new(), Vec::new());
        let (mut d_ra, mut d_tp) = (f64::NAN, f64::NAN);
        for _ in 0..ROUNDS {
            std::hint::black_box(ra_once()?);
            for _ in 0..repeat.max(1) {
                let (ms, d) = ra_once()?;
                ours.push(ms);
                d_ra = d;
            }
            peer.run(&request)?;
            for _ in 0..repeat.max(1) {
                let (ms, d) = peer.run(&request)?;
                theirs.push(ms);
                d_tp = d;
            }
        }
        let (ra, tp) = (super::bench::median(ours), super::bench::median(theirs));
        outln!(
            "  {n:<6}  {ra:>12.3}  {tp:>14.2}  {:>11.1}  {d_ra:>16.12}  {d_tp:>16.12}  {:>10.1e}",
            tp / ra,
            (d_ra - d_tp) / d_tp
        );
    }
    Ok(())
}
