//! Range checks of a loaded plan file: every physical value finite and in
//! range, the samples consistent, each issue named by its key path
//! (e.g. `conditions.pressures[0].pressure`). A plan is checked as strictly
//! as a scene: `popup verify` and `popup export` trust what it says (a
//! negative pressure, say, turns the wrinkling check off).

use std::collections::HashSet;

use super::{Margin, PlanFile};
use crate::beam::Formulation;
use crate::scene::Issue;

/// Sanity bound on a joint coordinate, rad or m: nothing the arm does comes
/// near it (1000 rad is 160 turns), and beyond it interpolated values lose
/// meaning (`1e308` overflows to infinity in a Hermite interpolation).
pub const MAX_JOINT_POSITION: f64 = 1e3;
/// Sanity bound on a joint velocity, rad/s or m/s.
pub const MAX_JOINT_VELOCITY: f64 = 1e4;
/// Sanity bound on a joint acceleration, rad/s² or m/s².
pub const MAX_JOINT_ACCELERATION: f64 = 1e6;

#[derive(Default)]
struct Check {
    issues: Vec<Issue>,
}

impl Check {
    fn fail(
        &mut self,
        key: impl Into<String>,
        found: impl Into<String>,
        expected: impl Into<String>,
    ) {
        self.issues.push(Issue {
            key: key.into(),
            found: found.into(),
            expected: expected.into(),
        });
    }

    fn finite(&mut self, key: impl FnOnce() -> String, v: f64, unit: &str) {
        if !v.is_finite() {
            self.fail(
                key(),
                format!("{v:?}"),
                format!("a finite number{}", unit_of(unit)),
            );
        }
    }

    fn finite_all(&mut self, key: &str, v: &[f64], unit: &str) {
        if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            self.fail(
                format!("{key}[{i}]"),
                format!("{x:?}"),
                format!("a finite number{}", unit_of(unit)),
            );
        }
    }

    fn positive(&mut self, key: impl FnOnce() -> String, v: f64, unit: &str) {
        if !(v.is_finite() && v > 0.0) {
            self.fail(
                key(),
                format!("{v:?}"),
                format!("a finite number > 0{}", unit_of(unit)),
            );
        }
    }

    fn at_least(&mut self, key: impl FnOnce() -> String, v: f64, lo: f64, unit: &str) {
        if !(v.is_finite() && v >= lo) {
            self.fail(
                key(),
                format!("{v:?}"),
                format!("a finite number >= {lo}{}", unit_of(unit)),
            );
        }
    }

    fn bounded(&mut self, key: &str, v: &[f64], bound: f64, unit: &str) {
        if let Some((i, x)) = v
            .iter()
            .enumerate()
            .find(|(_, x)| !(x.is_finite() && x.abs() <= bound))
        {
            self.fail(
                format!("{key}[{i}]"),
                format!("{x:?}"),
                format!("a finite number of magnitude <= {bound:e}{}", unit_of(unit)),
            );
        }
    }

    fn name(&mut self, key: impl FnOnce() -> String, v: &str) {
        if v.trim().is_empty() {
            self.fail(key(), format!("{v:?}"), "a non-empty name");
        }
    }

    fn margin(&mut self, key: &str, m: &Option<Margin>) {
        if let Some(m) = m {
            self.finite(|| format!("{key}.value"), m.value, "");
            self.finite(|| format!("{key}.t"), m.t, "s");
        }
    }
}

/// The `deployment` object: values finite and in range, the deployment on t ≤ 0, the
/// withdrawal from t = `duration`, events in time order, every checked motion within M_w.
fn deployment(c: &mut Check, d: &super::deployment::PlanDeployment, duration: f64) {
    c.positive(
        || "deployment.regulator_pressure".into(),
        d.regulator_pressure,
        "Pa",
    );
    if d.links.is_empty() {
        c.fail("deployment.links", "[]", "at least one link");
    }
    for (k, l) in d.links.iter().enumerate() {
        c.name(|| format!("deployment.links[{k}].link"), &l.link);
        c.name(|| format!("deployment.links[{k}].joint"), &l.joint);
        c.positive(|| format!("deployment.links[{k}].volume"), l.volume, "m^3");
    }
    let n = d.links.len();
    let tol = 1e-9 * (1.0 + duration.abs());
    for (name, q) in [("deployment", &d.deployment), ("withdrawal", &d.withdrawal)] {
        let key = |f: &str| format!("deployment.{name}.{f}");
        c.finite(|| key("start"), q.start, "s");
        c.finite(|| key("end"), q.end, "s");
        if q.end.is_nan() || q.start.is_nan() || q.end < q.start {
            c.fail(key("end"), format!("{:?}", q.end), "a time >= start (s)");
        }
        let anchored = if name == "deployment" {
            (
                q.end.abs() <= tol,
                "0 (the deployment ends when the task starts)",
                q.end,
                "end",
            )
        } else {
            (
                (q.start - duration).abs() <= tol,
                "`duration` (the withdrawal starts when the task ends)",
                q.start,
                "start",
            )
        };
        if !anchored.0 {
            c.fail(key(anchored.3), format!("{:?}", anchored.2), anchored.1);
        }
        c.at_least(|| key("gas_drawn"), q.gas_drawn, 0.0, "kg");
        c.at_least(|| key("gas_vented"), q.gas_vented, 0.0, "kg");
        let mut last = f64::NEG_INFINITY;
        for (i, e) in q.events.iter().enumerate() {
            let k = || key(&format!("events[{i}].t"));
            if !(e.t.is_finite() && e.t >= last && e.t >= q.start - tol && e.t <= q.end + tol) {
                c.fail(
                    k(),
                    format!("{:?}", e.t),
                    "a finite time, in order, within the sequence (s)",
                );
            }
            last = e.t;
            match (e.action.as_str(), &e.valve, &e.end) {
                ("open" | "close", Some(_), None) => {}
                ("unroll" | "roll", None, Some(end)) if end.is_finite() && *end >= e.t => {}
                _ => c.fail(
                    key(&format!("events[{i}]")),
                    format!("{:?}", e.action),
                    "a valve `open`/`close` with its valve, or a motion `unroll`/`roll` with its end",
                ),
            }
        }
        for (i, p) in q.phases.iter().enumerate() {
            let k = |f: &str| key(&format!("phases[{i}].{f}"));
            for (f, v) in [
                ("valve_open", p.valve_open),
                ("motion_start", p.motion_start),
                ("motion_end", p.motion_end),
                ("valve_close", p.valve_close),
            ] {
                c.finite(|| k(f), v, "s");
            }
            c.at_least(|| k("pressure_start"), p.pressure_start, 0.0, "Pa");
            c.at_least(|| k("pressure_end"), p.pressure_end, 0.0, "Pa");
            c.at_least(|| k("gas_drawn"), p.gas_drawn, -1e-12, "kg");
            c.at_least(|| k("gas_vented"), p.gas_vented, -1e-12, "kg");
        }
        for (i, s) in q.samples.iter().enumerate() {
            let k = |f: &str| key(&format!("samples[{i}].{f}"));
            c.finite(|| k("t"), s.t, "s");
            c.at_least(|| k("tank_pressure"), s.tank_pressure, 0.0, "Pa");
            if s.link_pressure.len() != n {
                c.fail(
                    k("link_pressure"),
                    format!("{} values", s.link_pressure.len()),
                    format!("{n} (one per link)"),
                );
            }
            for (j, &p) in s.link_pressure.iter().enumerate() {
                c.at_least(|| k(&format!("link_pressure[{j}]")), p, 0.0, "Pa");
            }
            c.finite(|| k("gas_drawn"), s.gas_drawn, "kg");
        }
    }
    let g = &d.gas;
    for (f, v) in [
        ("usable", g.usable),
        ("deployment", g.deployment),
        ("closed_form", g.closed_form),
        ("mission_drawn", g.mission_drawn),
        ("mission_leaked", g.mission_leaked),
        ("mission_vented", g.mission_vented),
        ("margin", g.margin),
    ] {
        c.at_least(|| format!("deployment.gas.{f}"), v, 0.0, "kg");
    }
    if g.mission_drawn > g.usable * (1.0 + 1e-9) {
        c.fail(
            "deployment.gas.mission_drawn",
            format!("{:?}", g.mission_drawn),
            format!("at most the usable gas {:?} kg", g.usable),
        );
    }
    for (i, m) in d.motions.iter().enumerate() {
        let k = |f: &str| format!("deployment.motions[{i}].{f}");
        c.finite(|| k("start"), m.start, "s");
        c.finite(|| k("end"), m.end, "s");
        c.positive(|| k("travel"), m.travel, "rad");
        for (j, l) in m.links.iter().enumerate() {
            let k = |f: &str| format!("deployment.motions[{i}].links[{j}].{f}");
            c.at_least(|| k("pressure"), l.pressure, 0.0, "Pa");
            c.at_least(|| k("moment"), l.moment, 0.0, "N·m");
            match l.ratio {
                Some(r) if r.is_finite() && r >= 0.0 && (!l.checked || r <= 1.0) => {}
                None if !l.checked => {}
                other => c.fail(
                    k("ratio"),
                    format!("{other:?}"),
                    "a ratio in [0, 1] for a checked link (the motion within M_w), >= 0 or absent otherwise",
                ),
            }
        }
    }
}

fn unit_of(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}

fn is_sha256(s: &str) -> bool {
    s.len() == 64
        && s.bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// Every invalid value of `plan`, by key path (empty: the plan is valid).
pub fn validate(plan: &PlanFile) -> Vec<Issue> {
    let mut c = Check::default();
    let name = plan.name.as_str();
    if name.trim().is_empty() || name == "." || name == ".." || name.contains(['/', '\\']) {
        c.fail(
            "name",
            format!("{name:?}"),
            "a non-empty name without path separators (it names output folders)",
        );
    }
    let i = &plan.inputs;
    for (key, h) in [
        ("inputs.scene", i.scene.as_ref()),
        ("inputs.urdf", Some(&i.urdf)),
        ("inputs.sidecar", i.sidecar.as_ref()),
        ("inputs.path", i.path.as_ref()),
    ] {
        if let Some(h) = h {
            c.name(|| format!("{key}.path"), &h.path);
            if !is_sha256(&h.sha256) {
                c.fail(
                    format!("{key}.sha256"),
                    format!("{:?}", h.sha256),
                    "a SHA-256: 64 lower-case hex digits",
                );
            }
        }
    }
    let n = plan.joint_names.len();
    if n == 0 {
        c.fail("joint_names", "[]", "at least one joint");
    }
    let mut seen = HashSet::new();
    for (j, name) in plan.joint_names.iter().enumerate() {
        c.name(|| format!("joint_names[{j}]"), name);
        if !seen.insert(name.as_str()) {
            c.fail(
                format!("joint_names[{j}]"),
                format!("{name:?}"),
                "a joint named once",
            );
        }
    }

    let k = &plan.conditions;
    c.finite_all("conditions.gravity", &k.gravity, "m/s²");
    c.finite_all("conditions.base_xyz", &k.base_xyz, "m");
    c.finite_all("conditions.base_rpy", &k.base_rpy, "rad");
    if let Some(p) = &k.payload {
        c.name(|| "conditions.payload.link".into(), &p.link);
        c.at_least(|| "conditions.payload.mass".into(), p.mass, 0.0, "kg");
        c.finite_all("conditions.payload.com", &p.com, "m");
        c.finite_all("conditions.payload.inertia", &p.inertia, "kg·m²");
        for (d, axis) in ["ixx", "iyy", "izz"].iter().enumerate() {
            if p.inertia[d].is_finite() && p.inertia[d] < 0.0 {
                c.fail(
                    format!("conditions.payload.inertia[{d}]"),
                    format!("{:?}", p.inertia[d]),
                    format!("a moment of inertia {axis} >= 0 (kg·m²)"),
                );
            }
        }
    }
    let mut links = HashSet::new();
    for (j, p) in k.pressures.iter().enumerate() {
        c.name(|| format!("conditions.pressures[{j}].link"), &p.link);
        if !links.insert(p.link.as_str()) {
            c.fail(
                format!("conditions.pressures[{j}].link"),
                format!("{:?}", p.link),
                "each link's pressure given once",
            );
        }
        c.at_least(
            || format!("conditions.pressures[{j}].pressure"),
            p.pressure,
            crate::bounds::MIN_PRESSURE_PA,
            "Pa",
        );
    }
    if Formulation::from_name(&k.formulation).is_none() {
        c.fail(
            "conditions.formulation",
            format!("{:?}", k.formulation),
            format!(
                "one of {}",
                Formulation::ALL
                    .iter()
                    .map(|f| f.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        );
    }
    c.at_least(
        || "conditions.safety_factor".into(),
        k.safety_factor,
        1.0,
        "",
    );

    for (j, s) in plan.sections.iter().enumerate() {
        c.name(|| format!("sections[{j}].name"), &s.name);
        c.name(|| format!("sections[{j}].link"), &s.link);
        c.positive(
            || format!("sections[{j}].wrinkling_moment"),
            s.wrinkling_moment,
            "N·m",
        );
        c.positive(
            || format!("sections[{j}].collapse_moment"),
            s.collapse_moment,
            "N·m",
        );
        c.positive(
            || format!("sections[{j}].allowed_moment"),
            s.allowed_moment,
            "N·m",
        );
    }

    c.at_least(|| "duration".into(), plan.duration, 0.0, "s");
    if let Some(d) = plan.thesis_law_duration {
        c.at_least(|| "thesis_law_duration".into(), d, 0.0, "s");
    }
    for (j, b) in plan.binding.iter().enumerate() {
        for (f, v) in [
            ("s_first", b.s_first),
            ("s_last", b.s_last),
            ("t_first", b.t_first),
            ("t_last", b.t_last),
        ] {
            c.finite(|| format!("binding[{j}].{f}"), v, "");
        }
    }
    let m = &plan.margins;
    c.margin("margins.max_moment_ratio", &m.max_moment_ratio);
    c.margin("margins.min_clearance", &m.min_clearance);
    c.margin("margins.max_base_force_ratio", &m.max_base_force_ratio);
    c.margin("margins.max_base_torque_ratio", &m.max_base_torque_ratio);
    if let Some(cam) = &m.camera {
        for (f, v) in [
            ("angular_margin", cam.angular_margin),
            ("required_margin", cam.required_margin),
            ("distance", cam.distance),
            ("max_range", cam.max_range),
        ] {
            c.finite(|| format!("margins.camera.{f}"), v, "");
        }
    }
    if let Some(f) = &m.flexible {
        if f.verdict != "pass" && f.verdict != "fail" {
            c.fail(
                "margins.flexible.verdict",
                format!("{:?}", f.verdict),
                "`pass` or `fail`",
            );
        }
        c.at_least(
            || "margins.flexible.max_moment_ratio".into(),
            f.max_moment_ratio,
            0.0,
            "",
        );
        if let Some(e) = f.numerical_error {
            c.at_least(|| "margins.flexible.numerical_error".into(), e, 0.0, "");
        }
        c.positive(
            || "margins.flexible.dynamic_scale".into(),
            f.dynamic_scale,
            "",
        );
    }

    c.positive(|| "rate".into(), plan.rate, "Hz");
    if let Some(k) = &plan.compensation {
        let ns = plan.samples.len();
        if k.rigid_q.len() != ns || k.predicted_ee.len() != ns {
            c.fail(
                "compensation.rigid_q",
                format!("{} / {} rows", k.rigid_q.len(), k.predicted_ee.len()),
                format!("one row per sample ({ns}) in rigid_q and predicted_ee"),
            );
        }
        for (j, q) in k.rigid_q.iter().enumerate() {
            if q.len() != n {
                c.fail(
                    format!("compensation.rigid_q[{j}]"),
                    format!("{} value(s)", q.len()),
                    format!("one value per joint ({n})"),
                );
                break;
            }
            c.bounded(
                &format!("compensation.rigid_q[{j}]"),
                q,
                MAX_JOINT_POSITION,
                "rad or m",
            );
        }
        for (j, p) in k.predicted_ee.iter().enumerate() {
            c.finite_all(&format!("compensation.predicted_ee[{j}]"), p, "m");
        }
        c.margin(
            "compensation.max_uncompensated_offset",
            &Some(k.max_uncompensated_offset.clone()),
        );
        c.margin(
            "compensation.max_correction",
            &Some(k.max_correction.clone()),
        );
        c.finite(|| "compensation.max_residual".into(), k.max_residual, "m");
    }
    if let Some(d) = &plan.deployment {
        deployment(&mut c, d, plan.duration);
    }
    if plan.samples.is_empty() {
        c.fail("samples", "[]", "at least one sample");
    }
    let mut last_t = f64::NEG_INFINITY;
    for (j, s) in plan.samples.iter().enumerate() {
        let key = |f: &str| format!("samples[{j}].{f}");
        if !(s.t.is_finite() && s.t >= 0.0) {
            c.fail(key("t"), format!("{:?}", s.t), "a finite time >= 0 (s)");
        } else if s.t <= last_t {
            c.fail(
                key("t"),
                format!("{:?}", s.t),
                format!("a time > the previous sample's {last_t:?} (strictly increasing, s)"),
            );
        }
        if s.t.is_finite() {
            last_t = last_t.max(s.t);
        }
        for (f, v, bound, unit) in [
            ("q", &s.q, MAX_JOINT_POSITION, "rad or m"),
            ("qd", &s.qd, MAX_JOINT_VELOCITY, "rad/s or m/s"),
            ("qdd", &s.qdd, MAX_JOINT_ACCELERATION, "rad/s² or m/s²"),
        ] {
            if v.len() != n {
                c.fail(
                    key(f),
                    format!("{} value(s)", v.len()),
                    format!("one value per joint of `joint_names` ({n})"),
                );
            } else {
                c.bounded(&key(f), v, bound, unit);
            }
        }
        if !s.tau.is_empty() && s.tau.len() != n {
            c.fail(
                key("tau"),
                format!("{} value(s)", s.tau.len()),
                format!("none, or one value per joint of `joint_names` ({n})"),
            );
        }
        c.finite_all(&key("tau"), &s.tau, "N·m or N");
        if s.sections.len() != plan.sections.len() {
            c.fail(
                key("sections"),
                format!("{} value(s)", s.sections.len()),
                format!("one per entry of `sections` ({})", plan.sections.len()),
            );
        }
        for (x, sec) in s.sections.iter().enumerate() {
            c.at_least(
                || format!("samples[{j}].sections[{x}].moment"),
                sec.moment,
                0.0,
                "N·m",
            );
            c.at_least(
                || format!("samples[{j}].sections[{x}].ratio"),
                sec.ratio,
                0.0,
                "",
            );
        }
        let e = &s.ee;
        c.finite_all(&key("ee.position"), &e.position, "m");
        c.finite_all(&key("ee.quaternion"), &e.quaternion, "");
        for (f, v) in [
            ("ee.speed", e.speed),
            ("ee.angular_speed", e.angular_speed),
            ("ee.accel", e.accel),
            ("ee.angular_accel", e.angular_accel),
        ] {
            c.at_least(|| key(f), v, 0.0, "");
        }
        if c.issues.len() > 200 {
            break;
        }
    }
    c.issues
}
