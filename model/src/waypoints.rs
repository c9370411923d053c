//! Joint-path CSV files (`popup retime PATH.csv`): one row per waypoint, one
//! column per joint (rad or m), an optional first column `s` (the path
//! parameter, increasing) and an optional header row naming the columns.
//! Every error names the file, the line and what was expected.

use std::path::{Path, PathBuf};

use nalgebra::DVector;

use crate::robot::Model;

/// Largest number of waypoints in a path file: 1e6 (a path sampled at 1 kHz
/// for 17 minutes; the spline and the time-scaling grid scale with it).
pub const MAX_WAYPOINTS: usize = 1_000_000;
/// Largest number of joint columns: 64.
pub const MAX_JOINT_COLUMNS: usize = 64;
/// Largest magnitude of a joint value (rad or m): 100 (16 turns). The path
/// length (and with it the duration, the sample count and the run time of the
/// plan) grows with it: a waypoint at 1e4 rad retimed at 1 rad/s ran for more
/// than 20 s. A revolute joint's range is a few radians, a prismatic one's a
/// few metres.
pub const MAX_JOINT_VALUE: f64 = 100.0;
/// Largest magnitude of the path parameter `s`: 1e9 (it is mapped onto
/// [0, 1]; beyond this the mapped steps lose their precision).
pub const MAX_PATH_PARAMETER: f64 = 1e9;

/// Waypoints of a path file.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    /// The path parameter column, if the file has one (strictly increasing).
    pub s: Option<Vec<f64>>,
    /// One joint vector per waypoint.
    pub q: Vec<DVector<f64>>,
    /// Joint names of the header row (without `s`), if the file has one.
    pub names: Option<Vec<String>>,
}

/// Why a path file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum PathCsvError {
    /// The file could not be read.
    #[error("{}: cannot read path: {source}", file.display())]
    Io {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A line is not comma-separated numbers (or a number is out of range).
    #[error("{}: line {line}: {message}", file.display())]
    Line {
        file: PathBuf,
        /// 1-based line number.
        line: usize,
        message: String,
    },
    /// The file as a whole does not describe a path.
    #[error("{}: {message}", file.display())]
    Invalid { file: PathBuf, message: String },
}

impl Waypoints {
    /// The waypoints with their columns in the robot's joint order. A header
    /// that names the robot's joints maps the columns by name (in any order);
    /// a header naming only some of them, one twice, or other columns beside
    /// them is an error; a header that names none of them is taken as labels,
    /// the columns in the robot's order (dropped, with a note to say so).
    pub fn in_joint_order(
        self,
        file: &Path,
        joints: &[&str],
    ) -> Result<(Self, Option<String>), PathCsvError> {
        let Some(names) = &self.names else {
            return Ok((self, None));
        };
        let invalid = |message: String| PathCsvError::Invalid {
            file: file.to_path_buf(),
            message,
        };
        if !names.iter().any(|c| joints.contains(&c.as_str())) {
            let note = format!(
                "{}: the header names none of the robot's joints ({}): columns taken in that order",
                file.display(),
                joints.join(", ")
            );
            return Ok((
                Self {
                    names: None,
                    ..self
                },
                Some(note),
            ));
        }
        let mut order = Vec::with_capacity(joints.len());
        for j in joints {
            let cols: Vec<usize> = (0..names.len()).filter(|&c| names[c] == *j).collect();
            match cols.as_slice() {
                [c] => order.push(*c),
                [] => {
                    return Err(invalid(format!(
                        "the header names joints of the robot but not `{}`: expected a column for each of {}",
                        shown(j),
                        joints.join(", ")
                    )))
                }
                _ => return Err(invalid(format!("the header names joint `{}` twice", shown(j)))),
            }
        }
        if let Some(c) = names.iter().find(|c| !joints.contains(&c.as_str())) {
            return Err(invalid(format!(
                "header column `{}` is not a joint of the robot ({})",
                shown(c),
                joints.join(", ")
            )));
        }
        let q = self
            .q
            .iter()
            .map(|r| DVector::from_iterator(order.len(), order.iter().map(|&c| r[c])))
            .collect();
        Ok((
            Self {
                s: self.s,
                q,
                names: Some(joints.iter().map(|j| j.to_string()).collect()),
            },
            None,
        ))
    }

    /// The path against the robot it is retimed for: a header's joint names
    /// must be the robot's, in its order (columns are mapped by position), and
    /// every waypoint within the joint limits (the URDF's `<limit>`).
    pub fn check_robot(&self, file: &Path, model: &Model) -> Result<(), PathCsvError> {
        let invalid = |message: String| PathCsvError::Invalid {
            file: file.to_path_buf(),
            message,
        };
        let joints = model.joint_names();
        if let Some(names) = &self.names {
            if names.iter().map(String::as_str).ne(joints.iter().copied()) {
                return Err(invalid(format!(
                    "the header names the joints {:?}; expected the robot's joints in its order {joints:?} (columns are mapped by position)",
                    names.iter().map(|n| shown(n)).collect::<Vec<_>>()
                )));
            }
        }
        let (lower, upper) = (model.lower_limits(), model.upper_limits());
        for (k, q) in self.q.iter().enumerate() {
            if q.len() != joints.len() {
                return Err(invalid(format!(
                    "waypoint {} has {} joint values, expected {}",
                    k + 1,
                    q.len(),
                    joints.len()
                )));
            }
            for j in 0..q.len() {
                let tol = 1e-9 * (1.0 + q[j].abs());
                if q[j] < lower[j] - tol || q[j] > upper[j] + tol {
                    return Err(invalid(format!(
                        "waypoint {} has {} = {}: expected a value within the joint limits [{}, {}] of the URDF",
                        k + 1,
                        joints[j],
                        q[j],
                        lower[j],
                        upper[j]
                    )));
                }
            }
        }
        Ok(())
    }
}

/// A cell for messages: at most 40 characters, control characters escaped.
fn shown(cell: &str) -> String {
    let mut s: String = cell.chars().take(40).flat_map(char::escape_debug).collect();
    if cell.chars().count() > 40 {
        s.push('…');
    }
    s
}

/// Read a waypoint CSV. `joints`: the robot's joint count if known (then a file
/// without header having one more column has `s` first).
pub fn read_waypoints(file: &Path, joints: Option<usize>) -> Result<Waypoints, PathCsvError> {
    let text = std::fs::read_to_string(file).map_err(|source| PathCsvError::Io {
        file: file.to_path_buf(),
        source,
    })?;
    parse_waypoints(&text, file, joints)
}

/// [`read_waypoints`] of the text of `file` (`file` names it in errors).
pub fn parse_waypoints(
    text: &str,
    file: &Path,
    joints: Option<usize>,
) -> Result<Waypoints, PathCsvError> {
    let line_err = |line: usize, message: String| PathCsvError::Line {
        file: file.to_path_buf(),
        line,
        message,
    };
    let invalid = |message: String| PathCsvError::Invalid {
        file: file.to_path_buf(),
        message,
    };
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut header: Option<Vec<String>> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if rows.len() >= MAX_WAYPOINTS {
            return Err(line_err(
                i + 1,
                format!("more than {MAX_WAYPOINTS} waypoints; expected at most {MAX_WAYPOINTS}"),
            ));
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() > MAX_JOINT_COLUMNS + 1 {
            return Err(line_err(
                i + 1,
                format!(
                    "{} columns; expected at most {} (s and {MAX_JOINT_COLUMNS} joints)",
                    cells.len(),
                    MAX_JOINT_COLUMNS + 1
                ),
            ));
        }
        let parsed: Result<Vec<f64>, _> = cells.iter().map(|c| c.parse::<f64>()).collect();
        match parsed {
            Ok(v) => {
                if let Some(bad) = v.iter().position(|x| !x.is_finite()) {
                    return Err(line_err(
                        i + 1,
                        format!("column {} is {}, expected a finite number", bad + 1, v[bad]),
                    ));
                }
                rows.push(v)
            }
            Err(_) if rows.is_empty() && header.is_none() => {
                header = Some(cells.iter().map(|c| c.to_string()).collect());
            }
            Err(e) => {
                let bad = cells
                    .iter()
                    .find(|c| c.parse::<f64>().is_err())
                    .map_or(String::new(), |c| format!(" `{}`", shown(c)));
                return Err(line_err(
                    i + 1,
                    format!("{e}{bad}; expected comma-separated numbers"),
                ));
            }
        }
    }
    if rows.len() < 2 {
        return Err(invalid(format!(
            "{} waypoint(s), expected at least 2",
            rows.len()
        )));
    }
    let width = rows[0].len();
    if let Some(i) = rows.iter().position(|r| r.len() != width) {
        return Err(invalid(format!(
            "waypoint {} has {} columns, expected {width} like the first",
            i + 1,
            rows[i].len()
        )));
    }
    let has_s = match (&header, joints) {
        (Some(h), _) => h.first().is_some_and(|c| c.eq_ignore_ascii_case("s")),
        (None, Some(n)) => width == n + 1,
        (None, None) => false,
    };
    let first = usize::from(has_s);
    let n = width - first;
    if n == 0 {
        return Err(invalid("no joint columns".into()));
    }
    if let Some(h) = &header {
        if h.len() != width {
            return Err(invalid(format!(
                "the header has {} columns, the waypoints {width}",
                h.len()
            )));
        }
    }
    if let Some(nq) = joints {
        if n != nq {
            return Err(invalid(format!(
                "{n} joint columns, expected {nq} (the robot's joints)"
            )));
        }
    }
    for (k, r) in rows.iter().enumerate() {
        if let Some(c) = (first..width).find(|&c| r[c].abs() > MAX_JOINT_VALUE) {
            return Err(invalid(format!(
                "waypoint {} column {} is {:e}: expected a joint value in [-{MAX_JOINT_VALUE}, {MAX_JOINT_VALUE}] (rad or m)",
                k + 1,
                c + 1,
                r[c]
            )));
        }
    }
    let s = has_s.then(|| rows.iter().map(|r| r[0]).collect::<Vec<_>>());
    if let Some(s) = &s {
        if let Some(i) = s.iter().position(|v| v.abs() > MAX_PATH_PARAMETER) {
            return Err(invalid(format!(
                "waypoint {} has s = {:e}: expected a path parameter in [-{MAX_PATH_PARAMETER:e}, {MAX_PATH_PARAMETER:e}]",
                i + 1,
                s[i]
            )));
        }
        if let Some(i) = (1..s.len()).find(|&i| s[i] <= s[i - 1]) {
            return Err(invalid(format!(
                "column s must increase; waypoint {} has s = {} after {}",
                i + 1,
                s[i],
                s[i - 1]
            )));
        }
    }
    let q = rows
        .iter()
        .map(|r| DVector::from_column_slice(&r[first..]))
        .collect();
    let names = header.map(|h| h[first..].to_vec());
    Ok(Waypoints { s, q, names })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(t: &str) -> Result<Waypoints, PathCsvError> {
        parse_waypoints(t, Path::new("p.csv"), None)
    }

    #[test]
    fn reads_header_and_s() {
        let w = parse("s,a,b\n0,0,1\n1,2,3\n").unwrap();
        assert_eq!(w.s, Some(vec![0.0, 1.0]));
        assert_eq!(w.names, Some(vec!["a".to_string(), "b".to_string()]));
        assert_eq!(w.q[1][1], 3.0);
    }

    #[test]
    fn rejects_huge_values_naming_the_waypoint() {
        let e = parse("0,0\n1e9,1\n").unwrap_err().to_string();
        assert!(
            e.contains("p.csv") && e.contains("waypoint 2 column 1"),
            "{e}"
        );
        // issue 13: 1e4 rad at 1 rad/s retimed for more than 20 s.
        let e = parse("0,0\n1,1e4\n").unwrap_err().to_string();
        assert!(
            e.contains("waypoint 2 column 2 is 1e4") && e.contains("[-100, 100]"),
            "{e}"
        );
        let e = parse("s,a\n0,0\n1e20,1\n").unwrap_err().to_string();
        assert!(e.contains("s = 1e20"), "{e}");
    }

    /// issue 13: a header naming the joints in another order was mapped by
    /// position; a waypoint outside the joint limits was accepted.
    #[test]
    fn checks_names_and_limits_against_the_robot() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/popup_prototype.urdf");
        let model = crate::robot::load_robot(urdf).expect("shipped robot");
        let f = Path::new("p.csv");
        let ok = parse("joint1,joint2,joint3\n0,1,-2\n1,0.3,-2.4\n").unwrap();
        ok.check_robot(f, &model).unwrap();
        let swapped = parse("joint2,joint1,joint3\n1,0,-2\n0.3,1,-2.4\n").unwrap();
        let e = swapped
            .clone()
            .check_robot(f, &model)
            .unwrap_err()
            .to_string();
        assert!(e.contains("in its order") && e.contains("p.csv"), "{e}");
        // Mapped by name first, it is the ordered path.
        let (mapped, note) = swapped.in_joint_order(f, &model.joint_names()).unwrap();
        assert!(note.is_none());
        assert_eq!(mapped, ok);
        mapped.check_robot(f, &model).unwrap();
        let partial = parse("joint1,joint2,elbow\n0,1,-2\n1,0.3,-2.4\n").unwrap();
        let e = partial
            .in_joint_order(f, &model.joint_names())
            .unwrap_err()
            .to_string();
        assert!(e.contains("joint3") && e.contains("p.csv"), "{e}");
        let labels = parse("a,b,c\n0,1,-2\n1,0.3,-2.4\n").unwrap();
        let (l, note) = labels.in_joint_order(f, &model.joint_names()).unwrap();
        assert!(note.is_some_and(|n| n.contains("names none")) && l.names.is_none());
        let outside = parse("0,1,-2\n1,0.3,-5\n").unwrap();
        let e = outside.check_robot(f, &model).unwrap_err().to_string();
        assert!(
            e.contains("waypoint 2 has joint3 = -5") && e.contains("joint limits"),
            "{e}"
        );
    }

    #[test]
    fn rejects_a_header_of_another_width() {
        let e = parse("a,b,c\n0,0\n1,1\n").unwrap_err().to_string();
        assert!(e.contains("header has 3 columns"), "{e}");
    }
}
