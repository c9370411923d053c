//! The convex program (Verscheure et al. 2009) in Clarabel: one solve, more
//! where a first answer does not stand (see the last two sections).
//!
//! The only variables are b_1 … b_{N−1}: a_k = (b_{k+1} − b_k)/(2Δ_k) is
//! substituted, so every stage row touches two neighbouring b's and there is
//! no equality row; b_0 and b_N are fixed and eliminated (the end cones would
//! otherwise have no interior, see notes/clarabel-topp.md). The objective
//! Σ 2Δ_k/(√b_k + √b_{k+1}) uses the standard reformulation
//! c_k² ≤ b_k  (‖(2c_k, b_k − 1)‖ ≤ b_k + 1) and
//! d_k(c_k + c_{k+1}) ≥ 1  (‖(2, c_k + c_{k+1} − d_k)‖ ≤ c_k + c_{k+1} + d_k),
//! minimising Σ 2Δ_k d_k. Rows that cannot bind in their stage are dropped
//! first (`PreparedProblem::pruned`, computed once per problem). Iterative
//! refinement is off (halves the solve time, same result on this lean form)
//! and so is verbose output.
//!
//! Scaling (issue 13). Unscaled, b = ṡ² is ~1e-4 on the space-arm sweep
//! (~1e-6 at vmax 5e-4) against the 1's of the objective cones, d_k is
//! ~1e2, and a substituted row has coefficients ~N against ~1: Clarabel
//! stopped at InsufficientProgress or NumericalError from N = 2000 on, at
//! most pressures and payloads, and at vmax 5e-4 its feasibility tolerance
//! was ~1 % of b (a profile 0.3 % too fast that failed the post-check).
//! So the program is solved in z with b_k = β_k z, c_k = √β_k z,
//! d_k = z/(√β_k + √β_{k+1}), β reachability's profile (see [`Scales`]);
//! the objective cones are written in z (c̃² ≤ b̃ and
//! d̃(c̃_k√β_k + c̃_{k+1}√β_{k+1})/(√β_k + √β_{k+1}) ≥ 1, all of order one),
//! each linear row is divided by the larger of its coefficient norm and its
//! right-hand side, each stage cone by the largest of its Frobenius norm,
//! its constant's norm and its bound (a base-torque cone's bound far above
//! its load otherwise read ~1e12 and stopped the debris scenes at
//! InsufficientProgress), and the objective by its value at β. The problem is
//! the same; only its numbers change. If Clarabel still does not solve, it
//! runs once more with iterative refinement; if that fails too,
//! reachability's profile is the answer, with a warning (not with
//! pseudo-jerk, which reachability ignores: then the failure stands).
//!
//! The velocity bound b_k ≤ x_hi is left out where the stage's own rows
//! imply it (−5 % rows, −2 iterations).
//!
//! Linear objective where it has the same minimiser. Every feasible
//! duration is at least `greatest::duration_lower_bound` (the duration of
//! the largest ṡ² each point can have). Where reachability's duration is
//! within `GAP` = 1e-6 relative of that bound, its profile is (to that
//! accuracy) the greatest feasible one, which minimises the duration and
//! maximises Σ w_k b_k alike; the program is then solved with
//! [`SocpObjective::MaxSpeed`] (no objective cones: 2N − 1 fewer variables,
//! 2N fewer cones, 6N fewer rows), and its answer is taken if Clarabel
//! solved it and its duration is within `GAP` of the bound — else the
//! duration program is solved as before. Pseudo-jerk keeps the duration
//! program. 1e-6 is the accuracy the duration program itself reaches (5e-7
//! slower than reachability on the space arm with wrinkling cones). The
//! bound lies 2.9e-4, 4.3e-7, 5.3e-8 and 6.5e-9 below reachability's
//! duration at N = 100, 500, 1000, 2000 on the criterion benches' 7-DOF
//! path (vmax 1.7–2.6, amax 5–8; at N = 100 the convex optimum is 9e-5
//! faster than reachability), 1.5e-4, 4.6e-7, 5.0e-8, 6.7e-9 on `popup
//! bench`'s, and 1.5e-7 on its space arm with and without wrinkling cones.
//!
//! Rows near binding first (`active`): the program is solved on the rows
//! whose slack at reachability's profile is within 1 % (0.1 % for the
//! linear objective where it stands in: its answer is that profile), plus
//! the implied bounds b_k ≤ max K_k; dropped rows its answer violates are
//! added and it is solved again (whole program after three rounds).
//! Equilibration is off for the linear objective (its rows are of unit norm
//! in z already: 21 → 17 iterations at N = 1000; the duration program needs
//! one more iteration without it, so keeps it).
//!
//! Measured (timescale_figures bench, 2-core machine shared with other
//! builds, best of 5; `popup bench` figures in the README): 7-DOF bench path
//! at N = 1000, linear objective on 2.4k rows (of 5.7k after the rows that
//! cannot bind in their stage are dropped), 17 iterations, 6.6 ms (66 ms
//! before: duration program, 11.7k rows, 2k cones, 21 iterations); space arm
//! with 1000 kg and wrinkling cones at N = 1000, 4.2k rows with 1.1k stage
//! cones (of 4k; 5.5k rows and 1.5k cones at [`NEAR_GREATEST`] = 1e-3), 18
//! iterations, 20–23 ms (~110 ms before: 22.3k rows, 6k cones); durations
//! within 2e-9 of the duration program's. Where the time
//! goes with cones: Clarabel's LDLᵀ factor and solve (~26 %) and its
//! second-order-cone step length and scaling (~22 %); reachability, the
//! bound and the assembly ~2 ms. No gain from looser gap tolerances (one
//! or two iterations, durations moved by 1e-7), a larger step fraction, or
//! tangent cuts for the stage cones (outer linearisation, added where
//! violated: five LP rounds to reach 1e-8, slower than the cones).
//!
//! Before scaling, at N = 1000 (7-DOF velocity + acceleration bench): 11.7k
//! rows, 2k cones, 27 iterations, 65–100 ms; the KKT factor has only 32k
//! nonzeros, so Clarabel's per-row and per-cone work dominates, not the
//! factorisation.
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

use std::time::Instant;

use super::active::{Selection, NEAR, NEAR_GREATEST};
use super::greatest::duration_lower_bound;
use super::outcome::{duration_of, Status, TimeScalingOutcome};
use super::prepared::PreparedProblem;
use super::ra::{check_last, finish, solve_ra_sets, Reach};
use super::settings::SocpObjective;
use super::stages::Stages;

/// Clarabel form `A z + s = rhs`, s in the cones, assembled row by row in
/// the scaled variables z (see [`Scales`]).
struct Form {
    ii: Vec<usize>,
    jj: Vec<usize>,
    vv: Vec<f64>,
    rhs: Vec<f64>,
    /// Column scales: the unscaled variable of column j is `col[j]·z_j`.
    col: Vec<f64>,
}

/// A variable: column index (of the unscaled variable, the column's scale is
/// applied when the row is written) or fixed value.
#[derive(Clone, Copy)]
enum Var {
    Col(usize),
    Fixed(f64),
}

impl Form {
    /// Euclidean norm of the scaled column coefficients of `terms`.
    fn norm2(&self, terms: &[(Var, f64)]) -> f64 {
        terms
            .iter()
            .map(|&(v, c)| match v {
                Var::Col(j) => (c * self.col[j]).powi(2),
                Var::Fixed(_) => 0.0,
            })
            .sum()
    }

    /// Row of s = rhs − A z where the row must satisfy Σ coef·var + constant,
    /// everything multiplied by `w` > 0:
    /// `sign = 1` writes s = w(Σ coef·var + constant) (cone component),
    /// `sign = −1` writes s = w(constant − Σ coef·var) (a "≤ constant" row).
    fn row_w(&mut self, terms: &[(Var, f64)], constant: f64, sign: f64, w: f64) {
        let r = self.rhs.len();
        let mut rhs = constant;
        for &(v, c) in terms {
            match v {
                Var::Col(j) => {
                    if c != 0.0 {
                        self.ii.push(r);
                        self.jj.push(j);
                        self.vv.push(-sign * c * self.col[j] * w);
                    }
                }
                Var::Fixed(val) => rhs += sign * c * val,
            }
        }
        self.rhs.push(rhs * w);
    }

    /// A "≤ constant" row divided by the larger of its coefficient norm in z
    /// and its right-hand side.
    fn le(&mut self, terms: &[(Var, f64)], constant: f64) {
        let n = self
            .norm2(terms)
            .sqrt()
            .max(fixed_part(terms, constant, -1.0).abs());
        let w = if n > 1e-300 { 1.0 / n } else { 1.0 };
        self.row_w(terms, constant, -1.0, w);
    }

    /// A cone component row (unweighted).
    fn row(&mut self, terms: &[(Var, f64)], constant: f64, sign: f64) {
        self.row_w(terms, constant, sign, 1.0);
    }
}

/// The constant of a row after the fixed variables are moved into it.
fn fixed_part(terms: &[(Var, f64)], constant: f64, sign: f64) -> f64 {
    terms.iter().fold(constant, |acc, &(v, c)| match v {
        Var::Fixed(val) => acc + sign * c * val,
        Var::Col(_) => acc,
    })
}

/// Scales of the variables: b_k = β_k·z, c_k = √β_k·z, and the objective
/// variable of interval k, d_k = z/(√β_k + √β_{k+1}), so that every
/// variable is of order one at the optimum and the objective cones hold
/// numbers of order one. β is reachability's profile (the pointwise largest
/// feasible ṡ², which bounds the convex optimum from above), floored at
/// 1e-9 of its largest value; where reachability finds no profile, the
/// largest finite velocity bound (or 1).
struct Scales {
    beta: Vec<f64>,
}

impl Scales {
    fn of(p: &PreparedProblem, ra: &TimeScalingOutcome, n: usize) -> Self {
        let from_ra: Option<Vec<f64>> = ra
            .is_optimal()
            .then(|| ra.sd.iter().map(|v| v * v).collect());
        let beta = match from_ra {
            Some(b) if b.iter().cloned().fold(0.0, f64::max) > 0.0 => {
                let top = b.iter().cloned().fold(0.0, f64::max);
                b.iter().map(|&v| v.max(1e-9 * top)).collect()
            }
            _ => {
                let top = p
                    .stages
                    .iter()
                    .map(|s| s.x_hi)
                    .filter(|x| x.is_finite() && *x > 0.0)
                    .fold(0.0, f64::max);
                vec![if top > 0.0 { top } else { 1.0 }; n + 1]
            }
        };
        Self { beta }
    }

    fn gamma(&self, k: usize) -> f64 {
        self.beta[k].sqrt()
    }
}

/// Size and timing of one convex solve.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SocpStats {
    /// Variables and constraint rows of the (last) Clarabel problem.
    pub variables: usize,
    pub rows: usize,
    /// Second-order cones.
    pub cones: usize,
    /// Interior-point iterations over all Clarabel runs.
    pub iterations: u32,
    /// Nonzeros of the KKT matrix and of its LDLᵀ factor.
    pub kkt_nnz: usize,
    pub factor_nnz: usize,
    /// The objective of the answer: the settings', or
    /// [`SocpObjective::MaxSpeed`] in place of the duration where the
    /// feasible set is shown to have a greatest element (`lattice`).
    pub objective: SocpObjective,
    /// Programs assembled and solved (a second when the linear objective's
    /// answer is not reachability's duration and the duration is solved).
    pub programs: u32,
    /// Wall times (s), summed over the programs: assembly of A, b, cones
    /// (with the reachability solve whose profile scales the variables);
    /// `DefaultSolver::new`; `solve` (both Clarabel runs when the first one
    /// is repeated with refinement).
    pub assembly: f64,
    pub setup: f64,
    pub solve: f64,
}

/// Solve by the convex program.
pub(crate) fn solve_socp(p: &PreparedProblem) -> TimeScalingOutcome {
    solve_socp_stats(p).0
}

/// Solve by the convex program, with size and timing.
pub(crate) fn solve_socp_stats(p: &PreparedProblem) -> (TimeScalingOutcome, SocpStats) {
    let mut stats = SocpStats::default();
    let t0 = Instant::now();
    let out = solve_inner(p, &mut stats, t0, true);
    (out, stats)
}

/// One program solved by Clarabel: its status and the profile b = ṡ² at
/// the grid points (the fixed ends included).
struct Run {
    status: SolverStatus,
    b: Vec<f64>,
}

/// `linear_where_greatest`: solve the linear objective in place of the
/// duration where reachability's profile is shown to be the greatest
/// feasible one (always, but in the tests that compare the two).
fn solve_inner(
    p: &PreparedProblem,
    stats: &mut SocpStats,
    t0: Instant,
    linear_where_greatest: bool,
) -> TimeScalingOutcome {
    let stages = &p.pruned().stages;
    if let Some(out) = check_last(p, stages, &mut Vec::new()) {
        return out;
    }
    let n = stages.len() - 1;
    // Reachability's profile (≈1 ms at N = 1000) scales the variables, and
    // answers if the convex solver cannot; its controllable sets bound ṡ².
    let Reach { outcome: ra, kset } = solve_ra_sets(p, stages);
    let sc = Scales::of(p, &ra, n);
    let asked = p.settings.socp_objective;
    // Where no feasible profile can be faster than reachability's by more
    // than GAP, the linear objective's answer is the duration's minimiser
    // to within GAP (see the module docs).
    let bound = if linear_where_greatest
        && asked == SocpObjective::Duration
        && p.pseudo_jerk.is_none()
        && ra.is_optimal()
    {
        duration_lower_bound(p, stages, &kset)
    } else {
        f64::NEG_INFINITY
    };
    let lattice = ra.duration - bound <= GAP * ra.duration;
    let first = if lattice {
        SocpObjective::MaxSpeed
    } else {
        asked
    };
    let near = if lattice { NEAR_GREATEST } else { NEAR };
    let mut run = match solve_active(p, stages, &sc, first, (&ra, &kset, near), stats, t0) {
        Ok(r) => r,
        Err(out) => return *out,
    };
    stats.objective = first;
    if lattice && !within_gap(p, &run, bound) {
        // The greatest element is the duration's minimiser; an answer that
        // is not reachability's duration means a numerical failure of one
        // of them: the duration program decides, as without the shortcut.
        run = match solve_active(
            p,
            stages,
            &sc,
            SocpObjective::Duration,
            (&ra, &kset, NEAR),
            stats,
            Instant::now(),
        ) {
            Ok(r) => r,
            Err(out) => return *out,
        };
        stats.objective = SocpObjective::Duration;
    }
    answer(p, stages, run, ra)
}

/// Largest relative excess over the lower bound of every feasible duration
/// with which the linear objective's answer stands for the duration's
/// minimiser: the accuracy the duration program itself reaches (it answered
/// 5e-7 slower than reachability on the space arm with wrinkling cones).
pub(crate) const GAP: f64 = 1e-6;

/// Whether `run` solved and its duration is within [`GAP`] of `bound`
/// (above it, or below by no more than GAP: a profile faster than every
/// feasible one is not an answer).
fn within_gap(p: &PreparedProblem, run: &Run, bound: f64) -> bool {
    let t = duration_of(&p.grid, &run.b);
    run.status == SolverStatus::Solved && (t - bound).abs() <= GAP * t
}

/// Solve the program with `objective` on the rows near binding at
/// reachability's profile `ra` (relative slack up to `near`, with the
/// bounds of its controllable sets `kset`), adding
/// the dropped rows its answer violates ([`super::active`]); the whole
/// program where that does not settle in three rounds or Clarabel does not
/// solve it, and where reachability has no profile or pseudo-jerk couples
/// the stages (reachability's profile is no guide to its binding rows).
// The Err is the final outcome (a failed solve), built once per time scaling.
#[allow(clippy::result_large_err)]
fn solve_active(
    p: &PreparedProblem,
    stages: &Stages,
    sc: &Scales,
    objective: SocpObjective,
    (ra, kset, near): (&TimeScalingOutcome, &[(f64, f64)], f64),
    stats: &mut SocpStats,
    t0: Instant,
) -> Result<Run, Box<TimeScalingOutcome>> {
    if !ra.is_optimal() || p.pseudo_jerk.is_some() || kset.len() != stages.len() {
        return solve_program(p, stages, sc, objective, None, stats, t0);
    }
    let b: Vec<f64> = ra.sd.iter().map(|v| v * v).collect();
    let mut sel = Selection::near(stages, &b, near);
    let mut t = t0;
    for _ in 0..3 {
        let run = solve_program(p, stages, sc, objective, Some((&sel, kset)), stats, t)?;
        if run.status != SolverStatus::Solved {
            break;
        }
        if sel.add_violated(stages, &run.b) == 0 {
            return Ok(run);
        }
        t = Instant::now();
    }
    solve_program(p, stages, sc, objective, None, stats, Instant::now())
}

/// Assemble the program with `objective` in the scaled variables — with
/// the rows of `active` and the bounds b_k ≤ max K_k of its controllable
/// sets, or all rows — and solve it (once more with iterative refinement if
/// Clarabel does not finish).
#[allow(clippy::result_large_err)]
fn solve_program(
    p: &PreparedProblem,
    stages: &Stages,
    sc: &Scales,
    objective: SocpObjective,
    active: Option<(&Selection, &[(f64, f64)])>,
    stats: &mut SocpStats,
    t0: Instant,
) -> Result<Run, Box<TimeScalingOutcome>> {
    let n = stages.len() - 1;
    let (b0, bn) = (p.settings.sd_start.powi(2), p.settings.sd_end.powi(2));
    let nb = n - 1;
    let bvar = |k: usize| {
        if k == 0 {
            Var::Fixed(b0)
        } else if k == n {
            Var::Fixed(bn)
        } else {
            Var::Col(k - 1)
        }
    };
    let cvar = |k: usize| {
        if k == 0 {
            Var::Fixed(b0.sqrt())
        } else if k == n {
            Var::Fixed(bn.sqrt())
        } else {
            Var::Col(nb + k - 1)
        }
    };
    let exact = objective == SocpObjective::Duration;
    let dcol = |k: usize| 2 * nb + k;
    let nvar = if exact { 2 * nb + n } else { nb };
    // S_k = √β_k + √β_{k+1}: the scale of c_k + c_{k+1}.
    let ssum = |k: usize| sc.gamma(k) + sc.gamma(k + 1);
    let mut col = vec![1.0; nvar];
    for k in 1..n {
        col[k - 1] = sc.beta[k];
        if exact {
            col[nb + k - 1] = sc.gamma(k);
        }
    }
    for k in (0..n).filter(|_| exact) {
        col[dcol(k)] = 1.0 / ssum(k);
    }
    let est = stages.iter().map(|s| s.half.len() + 2).sum::<usize>() + 6 * n;
    let mut f = Form {
        ii: Vec::with_capacity(3 * est),
        jj: Vec::with_capacity(3 * est),
        vv: Vec::with_capacity(3 * est),
        rhs: Vec::with_capacity(est),
        col,
    };
    // Linear rows (one nonnegative cone), each of unit norm in z.
    let keep_half = |j: usize| active.is_none_or(|(s, _)| s.half[j]);
    let keep_cone = |j: usize| active.is_none_or(|(s, _)| s.cones[j]);
    for (k, st) in stages[..n].iter().enumerate() {
        let t = 1.0 / (2.0 * st.delta);
        for (i, h) in stages.half(k).iter().enumerate() {
            if !keep_half(st.half.start + i) {
                continue;
            }
            // au·(b_{k+1} − b_k)/(2Δ) + ax·b_k ≤ r
            f.le(&[(bvar(k), h.ax - h.au * t), (bvar(k + 1), h.au * t)], h.r);
        }
        if k > 0 {
            match active {
                // max K_k ≤ x_hi: implied by the whole program.
                Some((_, kset)) if kset[k].1.is_finite() => {
                    f.le(&[(bvar(k), 1.0)], kset[k].1);
                }
                _ if st.x_hi.is_finite() && st.x_hi_binds => {
                    f.le(&[(bvar(k), 1.0)], st.x_hi);
                }
                _ => {}
            }
            if st.x_lo > 0.0 {
                f.le(&[(bvar(k), -1.0)], -st.x_lo);
            }
        }
    }
    if let Some(j) = p.pseudo_jerk {
        for k in 0..n.saturating_sub(1) {
            let (d0, d1) = (stages[k].delta, stages[k + 1].delta);
            let lim = j * 0.5 * (d0 + d1);
            let (t0, t1) = (1.0 / (2.0 * d0), 1.0 / (2.0 * d1));
            // a_{k+1} − a_k = t1 (b_{k+2} − b_{k+1}) − t0 (b_{k+1} − b_k)
            let terms = [(bvar(k), t0), (bvar(k + 1), -t0 - t1), (bvar(k + 2), t1)];
            f.le(&terms, lim);
            let neg = [(bvar(k), -t0), (bvar(k + 1), t0 + t1), (bvar(k + 2), -t1)];
            f.le(&neg, lim);
        }
    }
    let nlin = f.rhs.len();
    let mut cones: Vec<SupportedConeT<f64>> = Vec::with_capacity(2 * n + 1);
    if nlin > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(nlin));
    }
    // Stage cones, each scaled as a whole (a cone is invariant under a
    // positive factor) by the largest of the Frobenius norm of its rows in
    // z, the norm of its constant and its bound.
    for (k, st) in stages[..n].iter().enumerate() {
        let t = 1.0 / (2.0 * st.delta);
        let first = st.cones.start;
        for (_, c) in
            (stages.cones(k).iter().enumerate()).filter(|&(i, c)| c.dim > 0 && keep_cone(first + i))
        {
            let terms = |i: usize| [(bvar(k), c.gb[i] - c.ga[i] * t), (bvar(k + 1), c.ga[i] * t)];
            let n2: f64 = (0..c.dim).map(|i| f.norm2(&terms(i))).sum();
            let g2: f64 = (0..c.dim)
                .map(|i| fixed_part(&terms(i), c.gc[i], 1.0).powi(2))
                .sum();
            let n = n2.sqrt().max(g2.sqrt()).max(c.bound.abs());
            let w = if n > 1e-300 { 1.0 / n } else { 1.0 };
            f.row_w(&[], c.bound, 1.0, w);
            for i in 0..c.dim {
                f.row_w(&terms(i), c.gc[i], 1.0, w);
            }
            cones.push(SupportedConeT::SecondOrderConeT(1 + c.dim));
        }
    }
    let mut q = vec![0.0; nvar];
    if !exact {
        // Maximise Σ w_k b_k, normalised to Σ |q| = 1 in z.
        for k in 1..n {
            q[k - 1] = -0.5 * (stages[k - 1].delta + stages[k].delta) * sc.beta[k];
        }
        let tot: f64 = q.iter().map(|v| v.abs()).sum();
        if tot > 0.0 {
            q.iter_mut().for_each(|v| *v /= tot);
        }
    }
    // c_k² ≤ b_k as c̃_k² ≤ b̃_k: ‖(2c̃_k, b̃_k − 1)‖ ≤ b̃_k + 1 (the
    // coefficients are written for the unscaled variables, hence 1/β).
    for k in (1..n).filter(|_| exact) {
        let (ib, ic) = (1.0 / sc.beta[k], 1.0 / sc.gamma(k));
        f.row(&[(bvar(k), ib)], 1.0, 1.0);
        f.row(&[(cvar(k), 2.0 * ic)], 0.0, 1.0);
        f.row(&[(bvar(k), ib)], -1.0, 1.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
    }
    // d_k (c_k + c_{k+1}) ≥ 1 as d̃_k X_k ≥ 1 with d̃_k = S_k d_k and
    // X_k = (c_k + c_{k+1})/S_k: ‖(2, X_k − d̃_k)‖ ≤ X_k + d̃_k.
    // The duration Σ 2Δ_k d_k is divided by its value at the scale profile.
    let t_est: f64 = (0..n).map(|k| 2.0 * stages[k].delta / ssum(k)).sum();
    for k in (0..n).filter(|_| exact) {
        let d = Var::Col(dcol(k));
        let (is, s) = (1.0 / ssum(k), ssum(k));
        f.row(&[(cvar(k), is), (cvar(k + 1), is), (d, s)], 0.0, 1.0);
        f.row(&[], 2.0, 1.0);
        f.row(&[(cvar(k), is), (cvar(k + 1), is), (d, -s)], 0.0, 1.0);
        cones.push(SupportedConeT::SecondOrderConeT(3));
        q[dcol(k)] = 2.0 * stages[k].delta / s / t_est;
    }
    let m = f.rhs.len();
    let a = CscMatrix::new_from_triplets(m, nvar, f.ii, f.jj, f.vv);
    let pm = CscMatrix::zeros((nvar, nvar));
    stats.variables = nvar;
    stats.rows = m;
    stats.cones = cones.len() - usize::from(nlin > 0);
    stats.programs += 1;
    stats.assembly += t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut settings = DefaultSettings::<f64>::default();
    settings.verbose = false;
    settings.iterative_refinement_enable = false;
    settings.max_iter = p.settings.max_iter;
    // The linear program's rows are already of unit norm in z and its
    // objective of unit sum: equilibration only costs (7-DOF bench path at
    // N = 1000: 21 -> 17 iterations, 9 -> 7.5 ms; the duration program
    // needs one more iteration without it).
    settings.equilibrate_enable = exact;
    let mut solver = match DefaultSolver::new(&pm, &q, &a, &f.rhs, &cones, settings.clone()) {
        Ok(s) => s,
        Err(e) => {
            return Err(Box::new(TimeScalingOutcome::failed(
                Status::SolverFailure {
                    clarabel_status: format!("setup failed: {e}"),
                },
                p.grid.clone(),
                p.warnings.clone(),
            )))
        }
    };
    stats.setup += t1.elapsed().as_secs_f64();
    let t2 = Instant::now();
    solver.solve();
    stats.iterations += solver.solution.iterations;
    let mut status = solver.solution.status;
    if !matches!(
        status,
        SolverStatus::Solved | SolverStatus::PrimalInfeasible | SolverStatus::DualInfeasible
    ) {
        // Once more with iterative refinement of the KKT solves (off by
        // default: it doubles the time per iteration).
        settings.iterative_refinement_enable = true;
        if let Ok(mut s2) = DefaultSolver::new(&pm, &q, &a, &f.rhs, &cones, settings) {
            s2.solve();
            stats.iterations += s2.solution.iterations;
            let better = match s2.solution.status {
                SolverStatus::Solved => true,
                SolverStatus::AlmostSolved => status != SolverStatus::AlmostSolved,
                _ => false,
            };
            if better {
                status = s2.solution.status;
                solver = s2;
            }
        }
    }
    stats.solve += t2.elapsed().as_secs_f64();
    stats.kkt_nnz = solver.info.linsolver.nnzA;
    stats.factor_nnz = solver.info.linsolver.nnzL;
    let z = &solver.solution.x;
    let mut b = vec![0.0; n + 1];
    b[0] = b0;
    b[n] = bn;
    for k in 1..n {
        b[k] = (sc.beta[k] * z[k - 1]).max(0.0);
    }
    Ok(Run { status, b })
}

/// The outcome of a solved program (reachability's where Clarabel fails and
/// reachability can stand in for it).
fn answer(
    p: &PreparedProblem,
    stages: &Stages,
    run: Run,
    ra: TimeScalingOutcome,
) -> TimeScalingOutcome {
    let n = stages.len() - 1;
    let status = run.status;
    let mut warnings = p.warnings.clone();
    match status {
        SolverStatus::Solved => {}
        SolverStatus::AlmostSolved => warnings.push(
            "the convex solver (clarabel) stopped at reduced accuracy (AlmostSolved): the time scaling is not certified optimal".into(),
        ),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            // Locate the infeasibility with reachability analysis.
            if let Status::Infeasible { .. } = ra.status {
                return TimeScalingOutcome { warnings, ..ra };
            }
            let constraint = if p.pseudo_jerk.is_some() {
                "pseudo_jerk"
            } else {
                "unknown"
            };
            return TimeScalingOutcome::failed(
                Status::Infeasible {
                    stage: 0,
                    s: p.grid[0],
                    constraint: constraint.into(),
                    detail: format!(
                        "clarabel {status:?}; the stage constraints alone are feasible (reachability found a scaling), so the coupling rows are the cause"
                    ),
                },
                p.grid.clone(),
                warnings,
            );
        }
        other => {
            // Reachability solves the same stage constraints exactly; it
            // ignores only pseudo-jerk, so it cannot stand in for it.
            if ra.is_optimal() && p.pseudo_jerk.is_none() {
                warnings.push(format!(
                    "the convex solver (clarabel) failed ({other:?}) even with iterative refinement; reachability (ra, the same constraints) answered"
                ));
                return TimeScalingOutcome { warnings, ..ra };
            }
            return TimeScalingOutcome::failed(
                Status::SolverFailure {
                    clarabel_status: format!("{other:?}"),
                },
                p.grid.clone(),
                warnings,
            );
        }
    }
    let b = run.b;
    let a: Vec<f64> = (0..n)
        .map(|k| (b[k + 1] - b[k]) / (2.0 * stages[k].delta))
        .collect();
    let mut out = finish(p, b, a, warnings);
    out.reduced_accuracy = status == SolverStatus::AlmostSolved;
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spline::CubicSpline;
    use crate::timescale::greatest::duration_lower_bound;
    use crate::timescale::prepared::uniform_grid;
    use crate::timescale::ra::solve_ra_sets;
    use crate::timescale::{Constraint, JointAcceleration, JointVelocity, TimeScalingSettings};
    use nalgebra::DVector;

    fn problem(n: usize) -> PreparedProblem {
        let w = [
            [0.0, -0.4, 0.2, -1.2, 0.0, 0.8, 0.0],
            [0.6, -0.1, 0.5, -0.9, 0.4, 1.1, -0.3],
            [1.1, 0.3, 0.1, -1.5, 0.9, 0.7, 0.5],
            [0.7, 0.6, -0.4, -1.0, 0.5, 0.2, 1.0],
            [0.2, 0.2, -0.1, -0.6, -0.2, 0.5, 0.4],
        ];
        let pts: Vec<DVector<f64>> = w.iter().map(|p| DVector::from_row_slice(p)).collect();
        let path = CubicSpline::not_a_knot_uniform(&pts).unwrap();
        let cons: Vec<Box<dyn Constraint>> = vec![
            Box::new(JointVelocity::new(vec![1.7, 1.7, 1.7, 1.7, 2.6, 2.6, 2.6])),
            Box::new(JointAcceleration::new(vec![
                5.0, 5.0, 5.0, 5.0, 8.0, 8.0, 8.0,
            ])),
        ];
        let grid = uniform_grid(0.0, 1.0, n);
        PreparedProblem::new(&path, None, &cons, &grid, &TimeScalingSettings::default()).unwrap()
    }

    #[test]
    fn the_linear_objective_answers_only_where_reachability_is_shown_optimal_and_agrees() {
        for (n, linear) in [(100, false), (500, true), (1000, true), (2000, true)] {
            let p = problem(n);
            let (fast, st) = solve_socp_stats(&p);
            let mut st2 = SocpStats::default();
            let exact = solve_inner(&p, &mut st2, Instant::now(), false);
            assert_eq!(st.objective == SocpObjective::MaxSpeed, linear, "N = {n}");
            assert_eq!(st2.objective, SocpObjective::Duration);
            // The bound holds against the duration program's optimum
            // (an independent formulation) ...
            let stages = &p.pruned().stages;
            let bound = duration_lower_bound(&p, stages, &solve_ra_sets(&p, stages).kset);
            assert!(
                bound <= exact.duration * (1.0 + 1e-9),
                "N = {n}: {bound} > {}",
                exact.duration
            );
            // ... and where it lets the linear objective answer, that answer
            // is the duration program's within the gap.
            let rel = (fast.duration - exact.duration).abs() / exact.duration;
            assert!(
                rel < GAP,
                "N = {n}: {} vs {}: {rel:e}",
                fast.duration,
                exact.duration
            );
        }
    }
}
