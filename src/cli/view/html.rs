//! The page: `viewer.html` with the vendored three.js, the page's script
//! `viewer.js` and the replay's data pasted in. Everything is inside the one
//! file; nothing is fetched when it is opened.

use anyhow::{bail, Result};

use super::data::ViewData;

/// three.js 0.147.0, global build (`vendor/three/README.md`).
const THREE_JS: &str = include_str!("../../../vendor/three/three.min.js");
/// The page and its script.
const TEMPLATE: &str = include_str!("viewer.html");
const VIEWER_JS: &str = include_str!("viewer.js");

/// JSON text safe inside a `<script>` element: every `<` (only ever inside
/// a JSON string) written `\u003c`, so that neither `</script` nor `<!--`
/// can occur; the same value to `JSON.parse`.
fn json_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
}

/// Whether `code` can be pasted into a `<script>` element as it is.
fn script_ok(code: &str) -> bool {
    let lower = code.to_ascii_lowercase();
    !lower.contains("</script") && !lower.contains("<!--")
}

/// Text safe in HTML element content.
fn html_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The template with each `{{NAME}}` marker replaced once, in one pass (what
/// is pasted in is never searched for markers).
fn fill(template: &str, values: &[(&str, &str)]) -> Result<String> {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        let Some(len) = rest[start..].find("}}") else {
            break;
        };
        let name = &rest[start + 2..start + len];
        let Some((_, value)) = values.iter().find(|(n, _)| *n == name) else {
            bail!("viewer template: unknown marker {{{{{name}}}}}");
        };
        out.push_str(&rest[..start]);
        out.push_str(value);
        rest = &rest[start + len + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The self-contained HTML page of `data`.
pub fn render(data: &ViewData) -> Result<String> {
    let json = serde_json::to_string(data)?;
    for (name, code) in [
        ("vendor/three/three.min.js", THREE_JS),
        ("viewer.js", VIEWER_JS),
    ] {
        if !script_ok(code) {
            bail!("{name} contains `</script` or `<!--`: it cannot be inlined");
        }
    }
    let title = html_text(&format!("popup view: {} ({})", data.plan, data.robot));
    fill(
        TEMPLATE,
        &[
            ("TITLE", &title),
            ("THREE", THREE_JS),
            ("VIEWER", VIEWER_JS),
            ("DATA", &json_safe(&json)),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markers_are_filled_once_and_pasted_text_is_not_searched() {
        let out = fill("a{{X}}b{{Y}}c", &[("X", "{{Y}}"), ("Y", "2")]).unwrap();
        assert_eq!(out, "a{{Y}}b2c");
        assert!(fill("{{Z}}", &[]).is_err());
    }

    #[test]
    fn script_text_cannot_close_its_element() {
        let s = json_safe(r#"{"name":"</script><!--x"}"#);
        assert!(!s.contains('<'));
        let v: serde_json::Value = serde_json::from_str(&s).unwrap();
        assert_eq!(v["name"], "</script><!--x");
        assert!(script_ok(THREE_JS) && script_ok(VIEWER_JS));
        assert!(!script_ok("a</SCRIPT>"));
    }
}
