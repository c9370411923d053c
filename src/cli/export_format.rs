//! The files `popup export` writes: CSV, JSON and ROS 2 JointTrajectory YAML
//! (the message, or wrapped as a FollowJointTrajectory goal), each carrying
//! the plan's SHA-256 and its verification (the reports that passed it, or
//! UNVERIFIED).

use serde_json::json;

use super::export_gate::GateResult;

pub use popup_model::planfile::resample::Row;

/// Everything an export file says.
pub struct Export<'a> {
    pub plan_name: &'a str,
    pub joint_names: &'a [String],
    /// "joint" or "motor".
    pub side: &'a str,
    /// "rad" or "deg".
    pub unit: &'a str,
    pub rate: f64,
    pub rows: &'a [Row],
    /// Factor on positions, velocities and accelerations (gear ratio, degrees).
    pub scale: &'a [f64],
    /// Factor on efforts (1 / gear ratio at the motor).
    pub effort_scale: &'a [f64],
    pub gate: &'a GateResult,
    /// The plan's deployment and withdrawal steps on the plan's clock (empty without a
    /// `deployment` in the plan): valve commands and the unroll / roll motions.
    pub events: &'a [popup_model::planfile::deployment::PlanEvent],
}

/// One event as a CSV / YAML comment line:
/// `# event,<t s>,<action>,<valve or joint>,<link>,<end s or empty>`.
fn event_line(e: &popup_model::planfile::deployment::PlanEvent) -> String {
    format!(
        "# event,{},{},{},{},{}\n",
        num(e.t, 6),
        e.action,
        e.valve.as_deref().or(e.joint.as_deref()).unwrap_or(""),
        e.link,
        e.end.map(|t| num(t, 6)).unwrap_or_default()
    )
}

/// The event lines of the events at or before `t` (`before`) or after it.
fn event_lines(e: &Export, t: f64, before: bool) -> String {
    e.events
        .iter()
        .filter(|v| (v.t <= t) == before)
        .map(event_line)
        .collect()
}

/// `v + 0.0` turns -0.0 into 0.0, so no "-0" is written.
fn num(v: f64, decimals: usize) -> String {
    format!("{:.decimals$}", v + 0.0)
}

/// The verification in one line, for comments and messages.
pub fn verification_line(g: &GateResult) -> String {
    if g.passed() {
        let parts: Vec<String> = g
            .accepted
            .iter()
            .map(|a| {
                format!(
                    "{} PASS ({} sha256 {})",
                    a.set,
                    a.report.display(),
                    a.sha256
                )
            })
            .collect();
        format!("verified: {}", parts.join("; "))
    } else {
        format!(
            "UNVERIFIED (exported with --unverified; missing: {}) -- do not upload to hardware",
            g.missing.join("; ")
        )
    }
}

/// The `#` lines every text export starts with.
fn comment_header(e: &Export) -> String {
    format!(
        "# popup export of {} ({} side), {} Hz\n# plan sha256 {}\n# {}\n",
        e.plan_name,
        e.side,
        e.rate,
        e.gate.plan_sha256,
        verification_line(e.gate).replace('\n', " ")
    )
}

fn scaled(v: &[f64], s: &[f64]) -> Vec<f64> {
    v.iter().zip(s).map(|(v, s)| v * s + 0.0).collect()
}

pub fn csv(e: &Export) -> String {
    let mut s = comment_header(e);
    // the deployment's steps (t < the first row) before the columns, the withdrawal's after
    // the last row
    let first = e.rows.first().map_or(0.0, |r| r.t);
    if !e.events.is_empty() {
        s.push_str("# event,t [s],action,valve or joint,link,end [s]\n");
        s.push_str(&event_lines(e, first, true));
    }
    s.push_str("t [s]");
    let u = e.unit;
    let effort = e.rows.iter().all(|r| r.tau.is_some());
    for j in e.joint_names {
        s.push_str(&format!(",{j} [{u}]"));
    }
    for j in e.joint_names {
        s.push_str(&format!(",{j}_vel [{u}/s]"));
    }
    for j in e.joint_names {
        s.push_str(&format!(",{j}_acc [{u}/s^2]"));
    }
    if effort {
        for j in e.joint_names {
            s.push_str(&format!(",{j}_effort [N*m]"));
        }
    }
    s.push('\n');
    for r in e.rows {
        s.push_str(&num(r.t, 6));
        for v in scaled(&r.q, e.scale)
            .into_iter()
            .chain(scaled(&r.qd, e.scale))
            .chain(scaled(&r.qdd, e.scale))
        {
            s.push(',');
            s.push_str(&num(v, 9));
        }
        if let (true, Some(tau)) = (effort, &r.tau) {
            for v in scaled(tau, e.effort_scale) {
                s.push(',');
                s.push_str(&num(v, 6));
            }
        }
        s.push('\n');
    }
    s.push_str(&event_lines(e, first, false));
    s
}

pub fn json(e: &Export) -> serde_json::Result<Vec<u8>> {
    let effort = e.rows.iter().all(|r| r.tau.is_some());
    let g = e.gate;
    let mut v = json!({
        "plan": e.plan_name,
        "plan_sha256": g.plan_sha256,
        "verification": {
            "status": if g.passed() { "verified" } else { "UNVERIFIED" },
            "reports": g.accepted.iter().map(|a| json!({
                "set": a.set, "report": a.report.display().to_string(), "sha256": a.sha256,
            })).collect::<Vec<_>>(),
            "missing": g.missing,
        },
        "side": e.side,
        "joint_names": e.joint_names,
        "units": {
            "t": "s", "position": e.unit, "velocity": format!("{}/s", e.unit),
            "acceleration": format!("{}/s^2", e.unit), "effort": "N*m",
        },
        "rate": e.rate,
        "t": e.rows.iter().map(|r| r.t).collect::<Vec<_>>(),
        "positions": e.rows.iter().map(|r| scaled(&r.q, e.scale)).collect::<Vec<_>>(),
        "velocities": e.rows.iter().map(|r| scaled(&r.qd, e.scale)).collect::<Vec<_>>(),
        "accelerations": e.rows.iter().map(|r| scaled(&r.qdd, e.scale)).collect::<Vec<_>>(),
        "efforts": if effort {
            json!(e.rows.iter().map(|r| scaled(r.tau.as_deref().unwrap_or(&[]), e.effort_scale)).collect::<Vec<_>>())
        } else {
            serde_json::Value::Null
        },
    });
    if !e.events.is_empty() {
        v["valve_events"] = serde_json::to_value(e.events)?;
    }
    serde_json::to_vec_pretty(&v)
}

/// `time_from_start` as ROS 2's `builtin_interfaces/Duration`: whole seconds
/// and nanoseconds in [0, 1e9).
pub fn ros_duration(t: f64) -> (i64, u32) {
    let ns = (t * 1e9).round() as i64;
    (
        ns.div_euclid(1_000_000_000),
        ns.rem_euclid(1_000_000_000) as u32,
    )
}

fn yaml_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{}", x + 0.0)).collect();
    format!("[{}]", items.join(", "))
}

/// A YAML double-quoted string (joint names are URDF names; quote anyway).
fn yaml_str(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// The JointTrajectory message, indented by `indent` spaces.
fn trajectory_yaml(e: &Export, indent: usize) -> String {
    let pad = " ".repeat(indent);
    let effort = e.rows.iter().all(|r| r.tau.is_some());
    let names: Vec<String> = e.joint_names.iter().map(|n| yaml_str(n)).collect();
    let mut s = format!(
        "{pad}header:\n{pad}  stamp:\n{pad}    sec: 0\n{pad}    nanosec: 0\n{pad}  frame_id: \"\"\n{pad}joint_names: [{}]\n{pad}points:\n",
        names.join(", ")
    );
    for r in e.rows {
        let (sec, nanosec) = ros_duration(r.t);
        s += &format!("{pad}- positions: {}\n", yaml_list(&r.q));
        s += &format!("{pad}  velocities: {}\n", yaml_list(&r.qd));
        s += &format!("{pad}  accelerations: {}\n", yaml_list(&r.qdd));
        let tau = match (&r.tau, effort) {
            (Some(t), true) => yaml_list(t),
            _ => "[]".into(),
        };
        s += &format!("{pad}  effort: {tau}\n");
        s +=
            &format!("{pad}  time_from_start:\n{pad}    sec: {sec}\n{pad}    nanosec: {nanosec}\n");
    }
    s
}

/// `trajectory_msgs/msg/JointTrajectory`.
/// The YAML header: the `#` lines, then every deployment / withdrawal event as a `#` line
/// (a JointTrajectory has no field for valves; the JSON export has them as data).
fn yaml_header(e: &Export) -> String {
    let mut s = comment_header(e);
    if !e.events.is_empty() {
        s.push_str("# event,t [s],action,valve or joint,link,end [s] (t on the trajectory's clock: the deployment before 0, the withdrawal after the last point)\n");
        s.extend(e.events.iter().map(event_line));
    }
    s
}

pub fn ros2_yaml(e: &Export) -> String {
    format!("{}{}", yaml_header(e), trajectory_yaml(e, 0))
}

/// `control_msgs/action/FollowJointTrajectory` goal: the trajectory under
/// `trajectory:` (the tolerances left at the controller's defaults).
pub fn ros2_goal_yaml(e: &Export) -> String {
    format!("{}trajectory:\n{}", yaml_header(e), trajectory_yaml(e, 2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ros_durations_split_into_seconds_and_nanoseconds() {
        assert_eq!(ros_duration(0.0), (0, 0));
        assert_eq!(ros_duration(0.01), (0, 10_000_000));
        assert_eq!(ros_duration(190.02), (190, 20_000_000));
        assert_eq!(ros_duration(2.999_999_999_9), (3, 0));
    }

    #[test]
    fn yaml_lists_have_no_minus_zero_and_names_are_quoted() {
        assert_eq!(yaml_list(&[-0.0, 1.5, -2.0]), "[0, 1.5, -2]");
        assert_eq!(yaml_str("joint1"), "\"joint1\"");
    }
}
