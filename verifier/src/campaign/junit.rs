//! JUnit XML for CI systems (GitLab, Jenkins, GitHub Actions reporters):
//! `<testsuites>` / `<testsuite>` / `<testcase>` with `<failure>` (a FAIL
//! verdict, the violations as message and text) or `<error>` (the verifier
//! refused the input). Deterministic: no timestamps, no host names, no
//! `time` attributes.

use crate::report::Report;

use super::summary::{CampaignSummary, SampleRecord, SampleVerdict, ViolationBrief};

/// How a test case ended.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseOutcome {
    Pass,
    /// `type` (the first violation kind), one-line message, full text.
    Failure {
        kind: String,
        message: String,
        text: String,
    },
    Error {
        message: String,
    },
}

/// One test case.
#[derive(Debug, Clone, PartialEq)]
pub struct TestCase {
    pub classname: String,
    pub name: String,
    pub outcome: CaseOutcome,
    /// `<system-out>` text (e.g. the drawn defects), omitted when empty.
    pub output: String,
}

/// One test suite.
#[derive(Debug, Clone, PartialEq)]
pub struct TestSuite {
    pub name: String,
    /// `<properties>`.
    pub properties: Vec<(String, String)>,
    pub cases: Vec<TestCase>,
}

/// Escapes text for XML attributes and character data: `& < > " '`, and
/// control characters XML 1.0 cannot carry become U+FFFD.
pub fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            '\n' => s.push_str("&#10;"),
            '\t' => s.push_str("&#9;"),
            '\r' => s.push_str("&#13;"),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => s.push('\u{FFFD}'),
            c => s.push(c),
        }
    }
    s
}

/// Escapes character data (newlines kept as they are).
fn escape_text(text: &str) -> String {
    escape(text).replace("&#10;", "\n")
}

fn counts(cases: &[TestCase]) -> (usize, usize) {
    let f = cases
        .iter()
        .filter(|c| matches!(c.outcome, CaseOutcome::Failure { .. }))
        .count();
    let e = cases
        .iter()
        .filter(|c| matches!(c.outcome, CaseOutcome::Error { .. }))
        .count();
    (f, e)
}

/// The XML document.
pub fn to_xml(name: &str, suites: &[TestSuite]) -> String {
    let all: Vec<&TestCase> = suites.iter().flat_map(|s| &s.cases).collect();
    let tests = all.len();
    let failures = all
        .iter()
        .filter(|c| matches!(c.outcome, CaseOutcome::Failure { .. }))
        .count();
    let errors = all
        .iter()
        .filter(|c| matches!(c.outcome, CaseOutcome::Error { .. }))
        .count();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x += &format!(
        "<testsuites name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\">\n",
        escape(name)
    );
    for s in suites {
        let (f, e) = counts(&s.cases);
        x += &format!(
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{f}\" errors=\"{e}\" skipped=\"0\">\n",
            escape(&s.name),
            s.cases.len()
        );
        if !s.properties.is_empty() {
            x += "    <properties>\n";
            for (k, v) in &s.properties {
                x += &format!(
                    "      <property name=\"{}\" value=\"{}\"/>\n",
                    escape(k),
                    escape(v)
                );
            }
            x += "    </properties>\n";
        }
        for c in &s.cases {
            let open = format!(
                "    <testcase classname=\"{}\" name=\"{}\"",
                escape(&c.classname),
                escape(&c.name)
            );
            let out = if c.output.is_empty() {
                String::new()
            } else {
                format!(
                    "      <system-out>{}</system-out>\n",
                    escape_text(&c.output)
                )
            };
            match &c.outcome {
                CaseOutcome::Pass if out.is_empty() => x += &format!("{open}/>\n"),
                CaseOutcome::Pass => x += &format!("{open}>\n{out}    </testcase>\n"),
                CaseOutcome::Failure {
                    kind,
                    message,
                    text,
                } => {
                    x += &format!(
                        "{open}>\n      <failure type=\"{}\" message=\"{}\">{}</failure>\n{out}    </testcase>\n",
                        escape(kind),
                        escape(message),
                        escape_text(text)
                    );
                }
                CaseOutcome::Error { message } => {
                    x += &format!(
                        "{open}>\n      <error type=\"error\" message=\"{}\">{}</error>\n{out}    </testcase>\n",
                        escape(message),
                        escape_text(message)
                    );
                }
            }
        }
        x += "  </testsuite>\n";
    }
    x += "</testsuites>\n";
    x
}

fn kind_name<T: serde::Serialize>(k: &T) -> String {
    serde_json::to_value(k)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

fn num(v: Option<f64>) -> String {
    v.map_or("n/a".into(), |v| format!("{v:.4}"))
}

fn violation_line(v: &ViolationBrief) -> String {
    format!(
        "{} at {}: {} (limit {}) at t = {} s",
        kind_name(&v.kind),
        v.at,
        num(v.value),
        num(v.limit),
        num(v.t_worst)
    )
}

fn failure(lines: Vec<String>, first_kind: String) -> CaseOutcome {
    let message = match lines.len() {
        0 => "fail".to_string(),
        1 => lines[0].clone(),
        n => format!("{} (+{} more)", lines[0], n - 1),
    };
    CaseOutcome::Failure {
        kind: first_kind,
        message,
        text: lines.join("\n"),
    }
}

/// The test case of a `popup verify` run.
pub fn case_from_report(classname: &str, name: &str, r: &Report) -> TestCase {
    let outcome = if r.passed() {
        CaseOutcome::Pass
    } else {
        let lines = r
            .violations
            .iter()
            .map(|v| {
                violation_line(&ViolationBrief {
                    kind: v.kind,
                    at: v.at.clone(),
                    t_worst: Some(v.t_worst).filter(|x| x.is_finite()),
                    value: Some(v.value).filter(|x| x.is_finite()),
                    limit: Some(v.limit).filter(|x| x.is_finite()),
                })
            })
            .collect();
        failure(
            lines,
            r.violations
                .first()
                .map_or("fail".into(), |v| kind_name(&v.kind)),
        )
    };
    TestCase {
        classname: classname.to_string(),
        name: name.to_string(),
        outcome,
        output: String::new(),
    }
}

/// The test case of a campaign sample.
pub fn case_from_sample(classname: &str, r: &SampleRecord) -> TestCase {
    let outcome = match r.verdict {
        SampleVerdict::Pass => CaseOutcome::Pass,
        SampleVerdict::Fail => failure(
            r.violations.iter().map(violation_line).collect(),
            r.violations
                .first()
                .map_or("fail".into(), |v| kind_name(&v.kind)),
        ),
        SampleVerdict::Error => CaseOutcome::Error {
            message: r.error.clone().unwrap_or_else(|| "error".into()),
        },
    };
    let output = r
        .drawn
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join("\n");
    TestCase {
        classname: classname.to_string(),
        name: format!("sample {:04} (seed {})", r.index, r.seed),
        outcome,
        output,
    }
}

/// The JUnit document of a campaign (one test case per sample).
pub fn campaign_xml(s: &CampaignSummary) -> String {
    let c = &s.campaign;
    let classname = format!("popup.campaign.{}", c.scene);
    let suite = TestSuite {
        name: match &s.shard {
            Some(sh) => format!("campaign {} seed {} shard {sh}", c.scene, c.seed),
            None => format!("campaign {} seed {}", c.scene, c.seed),
        },
        properties: vec![
            ("scene".into(), c.scene.clone()),
            ("plan_sha256".into(), c.plan_sha256.clone()),
            ("seed".into(), c.seed.to_string()),
            ("n_samples".into(), c.n_samples.to_string()),
            ("from".into(), kind_name(&c.from)),
            ("capture_mode".into(), kind_name(&c.capture_mode)),
            (
                "pass_rate".into(),
                s.pass_rate.map_or("n/a".into(), |p| format!("{p:.4}")),
            ),
            (
                "pass_rate_ci95".into(),
                format!("{:.4}-{:.4}", s.pass_rate_ci95[0], s.pass_rate_ci95[1]),
            ),
        ],
        cases: s
            .samples
            .iter()
            .map(|r| case_from_sample(&classname, r))
            .collect(),
    };
    to_xml(&format!("popup campaign {}", c.scene), &[suite])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_markup_quotes_and_control_characters() {
        assert_eq!(
            escape("a<b & \"c\" 'd' >\u{1}"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos; &gt;\u{FFFD}"
        );
        assert_eq!(escape("x\ny"), "x&#10;y");
        assert_eq!(escape_text("x\ny<"), "x\ny&lt;");
    }

    #[test]
    fn writes_suites_cases_failures_and_errors() {
        let suite = TestSuite {
            name: "s <1>".into(),
            properties: vec![("seed".into(), "7".into())],
            cases: vec![
                TestCase {
                    classname: "c".into(),
                    name: "ok".into(),
                    outcome: CaseOutcome::Pass,
                    output: String::new(),
                },
                TestCase {
                    classname: "c".into(),
                    name: "bad & worse".into(),
                    outcome: CaseOutcome::Failure {
                        kind: "wrinkling".into(),
                        message: "M/M_w 1.2 > 1".into(),
                        text: "line 1\nline <2>".into(),
                    },
                    output: "pressure_scale = 0.9".into(),
                },
                TestCase {
                    classname: "c".into(),
                    name: "err".into(),
                    outcome: CaseOutcome::Error {
                        message: "unknown joint \"j9\"".into(),
                    },
                    output: String::new(),
                },
            ],
        };
        let x = to_xml("all", &[suite]);
        assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"all\" tests=\"3\" failures=\"1\" errors=\"1\">"), "{x}");
        assert!(x.contains("<testsuite name=\"s &lt;1&gt;\" tests=\"3\" failures=\"1\" errors=\"1\" skipped=\"0\">"));
        assert!(x.contains("<property name=\"seed\" value=\"7\"/>"));
        assert!(x.contains("<testcase classname=\"c\" name=\"ok\"/>"));
        assert!(x.contains("<testcase classname=\"c\" name=\"bad &amp; worse\">\n      <failure type=\"wrinkling\" message=\"M/M_w 1.2 &gt; 1\">line 1\nline &lt;2&gt;</failure>"), "{x}");
        assert!(x.contains("<system-out>pressure_scale = 0.9</system-out>"));
        assert!(x.contains("<error type=\"error\" message=\"unknown joint &quot;j9&quot;\">"));
        assert!(x.ends_with("</testsuites>\n"));
        assert_eq!(x.matches("<testcase ").count(), 3);
        assert_eq!(x.matches("</testcase>").count(), 2);
        assert!(!x.contains("time="));
    }
}
