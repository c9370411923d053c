//! The rows of each stage that can bind within it, and the first stage that
//! is infeasible on its own, by clipping the stage's box (`nonredundant`).
//!
//! The convex program needs both (fewer rows, fewer iterations:
//! notes/clarabel-topp.md). Reachability needs neither — its LPs see the
//! same feasible sets with or without the dropped rows — so it asks for them
//! only to explain an infeasible result ([`super::prepared::PreparedProblem`]
//! computes them once, on first use).
use super::outcome::Status;
use super::prepared::name_in;
use super::stage::{nonredundant, HalfPlane, Stage};
use super::stages::Stages;

/// The stages after row dropping, and the own-infeasibility of the first
/// stage whose rows admit no point.
#[derive(Debug, Clone)]
pub(crate) struct Pruned {
    pub stages: Stages,
    pub infeasible: Option<Status>,
}

/// Drop the rows of `stages` that cannot bind within their own stage (if
/// `drop`; else only find the stages infeasible on their own).
pub(crate) fn prune(stages: &Stages, names: &[String], drop: bool) -> Pruned {
    let mut out = Stages::default();
    let mut infeasible = None;
    for (k, st) in stages.iter().enumerate() {
        match nonredundant(stages.half(k), st.x_lo, st.x_hi) {
            Ok((keep, x_hi_binds)) if drop => out.push_kept(stages, k, Some(&keep), x_hi_binds),
            Ok(_) => out.push_kept(stages, k, None, st.x_hi_binds),
            Err(row) => {
                if infeasible.is_none() {
                    infeasible = Some(own_infeasibility(k, st, stages.half(k), row, names));
                }
                out.push_kept(stages, k, None, st.x_hi_binds);
            }
        }
    }
    Pruned {
        stages: out,
        infeasible,
    }
}

/// The status of stage `k` whose rows `half` admit no point, `row` the
/// half-plane that emptied its polygon (`usize::MAX`: its ṡ² bounds cross).
fn own_infeasibility(
    k: usize,
    st: &Stage,
    half: &[HalfPlane],
    row: usize,
    names: &[String],
) -> Status {
    let (src, item, what) = if row == usize::MAX {
        let s = st.x_lo_src.or(st.x_hi_src).unwrap_or((u32::MAX, 0));
        (
            s.0,
            s.1,
            format!("ṡ² bounds cross: [{}, {}]", st.x_lo, st.x_hi),
        )
    } else {
        let h = half[row];
        (
            h.source,
            h.item,
            format!(
                "row {:.6e}·s̈ + {:.6e}·ṡ² ≤ {:.6e} (normalised) leaves no point with ṡ² ∈ [{}, {}] together with the rows before it",
                h.au, h.ax, h.r, st.x_lo, st.x_hi
            ),
        )
    };
    let name = name_in(names, src);
    Status::Infeasible {
        stage: k,
        s: st.s,
        constraint: name.clone(),
        detail: format!("{name} (item {item}): {what}"),
    }
}
