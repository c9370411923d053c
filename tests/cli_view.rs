//! End-to-end: `popup view` of the lab plan and its verify report, opened in
//! headless Chromium (Debian's `chromium`, WebGL through SwiftShader): the
//! page loads without errors, the screenshots at t = 0 and mid-motion show
//! the arm, and the slider moves it. Bad inputs exit 2 with the file named.
//!
//! The browser is `$POPUP_CHROMIUM`, else `chromium` on the PATH (`.ci/run`
//! installs it). Without one the browser test fails, unless
//! `POPUP_SKIP_BROWSER=1` (then it only checks the page's text).

mod common;

use common::{plan, popup, popup_ok, text, tmp};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The page's background, `#dde4ec` (viewer.html).
const BACKGROUND: [u8; 3] = [0xdd, 0xe4, 0xec];
const WIDTH: u32 = 1280;
const HEIGHT: u32 = 800;

/// Plan the lab scene and verify it into `d`: (plan, verify folder).
fn lab_plan_and_report(d: &Path) -> (PathBuf, PathBuf) {
    let plan = plan("lab_target_a", &d.join("plan"));
    let report = d.join("verify");
    popup_ok(&[
        "verify",
        plan.to_str().unwrap(),
        "-o",
        report.to_str().unwrap(),
    ]);
    (plan, report)
}

/// The browser to drive, if any.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("POPUP_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("chromium"))
        .find(|p| p.is_file())
}

/// Run headless Chromium on `url` with `extra` flags (a fresh profile in
/// `scratch`); its standard output. Killed after two minutes.
fn browse(browser: &Path, scratch: &Path, url: &str, extra: &[String]) -> String {
    let profile = scratch.join(format!("profile-{}", extra.len()));
    let _ = std::fs::remove_dir_all(&profile);
    // To a file, not a pipe: the dumped DOM is larger than a pipe's buffer.
    let stdout = scratch.join("browser-stdout.html");
    let sink = std::fs::File::create(&stdout).unwrap();
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            &format!("--user-data-dir={}", profile.display()),
            &format!("--window-size={WIDTH},{HEIGHT}"),
            "--virtual-time-budget=4000",
        ])
        .args(extra)
        .arg(url)
        .stdout(sink)
        .stderr(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{}: {e}", browser.display()));
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            panic!("{} {url}: no result after 120 s", browser.display());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let _ = std::fs::remove_dir_all(&profile);
    String::from_utf8_lossy(&std::fs::read(&stdout).unwrap()).into_owned()
}

/// A screenshot of `url` as RGB rows.
fn screenshot(browser: &Path, scratch: &Path, url: &str, name: &str) -> Vec<[u8; 3]> {
    let png_path = scratch.join(name);
    browse(
        browser,
        scratch,
        url,
        &[format!("--screenshot={}", png_path.display())],
    );
    let file = std::fs::File::open(&png_path)
        .unwrap_or_else(|e| panic!("{}: no screenshot ({e})", png_path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (WIDTH, HEIGHT), "{name}");
    let channels = info.color_type.samples();
    buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// The pixels of the 3-D view not covered by the panels (the legend is at
/// the top left, 320 px; the run panel at the top right, 290 px; the time bar
/// at the bottom, 64 px).
fn in_view(i: usize) -> bool {
    let (x, y) = ((i as u32) % WIDTH, (i as u32) / WIDTH);
    x > 330 && x < WIDTH - 300 && y < HEIGHT - 70
}

fn differs(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(&b).any(|(x, y)| x.abs_diff(*y) > 12)
}

/// Share of the view's pixels that are not background.
fn drawn(img: &[[u8; 3]]) -> f64 {
    let (mut n, mut d) = (0usize, 0usize);
    for (_, p) in img.iter().enumerate().filter(|(i, _)| in_view(*i)) {
        n += 1;
        d += usize::from(differs(*p, BACKGROUND));
    }
    d as f64 / n as f64
}

/// Share of the view's pixels that differ between two screenshots.
fn changed(a: &[[u8; 3]], b: &[[u8; 3]]) -> f64 {
    let (mut n, mut d) = (0usize, 0usize);
    for i in (0..a.len()).filter(|i| in_view(*i)) {
        n += 1;
        d += usize::from(differs(a[i], b[i]));
    }
    d as f64 / n as f64
}

/// The value of `attr="..."` on the `<html>` element of a dumped DOM.
fn html_attr(dom: &str, attr: &str) -> Option<String> {
    let start = dom.find("<html")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let at = tag.find(&format!("{attr}=\""))? + attr.len() + 2;
    Some(tag[at..at + tag[at..].find('"')?].to_string())
}

#[test]
fn the_lab_replay_opens_in_headless_chromium_and_shows_the_moving_arm() {
    let d = tmp("cli-view", "lab");
    let (plan, report) = lab_plan_and_report(&d);
    let page = d.join("view.html");
    popup_ok(&[
        "view",
        plan.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "-o",
        page.to_str().unwrap(),
    ]);
    let html = std::fs::read_to_string(&page).unwrap();
    // Self-contained: the library and the data inline, nothing loaded by reference.
    assert!(html.contains("Three.js Authors") && html.contains("id=\"popup-data\""));
    for reference in ["<script src", "<link", "<img", "<iframe"] {
        assert!(!html.contains(reference), "the page loads `{reference}`");
    }
    assert!(html.len() < 4_000_000, "{} bytes", html.len());

    if std::env::var_os("POPUP_SKIP_BROWSER").is_some() {
        eprintln!("POPUP_SKIP_BROWSER set: the page is not opened in a browser");
        return;
    }
    let browser = chromium().expect(
        "no `chromium` on the PATH (apt-get install -y chromium, or POPUP_CHROMIUM=/path); POPUP_SKIP_BROWSER=1 skips this check",
    );
    let url = format!("file://{}", page.display());
    let duration = common::json(&plan)["duration"].as_f64().unwrap();
    let mid = 0.5 * duration;

    // Loads without errors (the page writes them into the DOM), data read.
    let dom = browse(&browser, &d, &format!("{url}#t=0"), &["--dump-dom".into()]);
    assert_eq!(
        html_attr(&dom, "data-status").as_deref(),
        Some("ready"),
        "{}",
        &dom[..dom.len().min(3000)]
    );
    assert_eq!(
        html_attr(&dom, "data-errors").as_deref(),
        Some("0"),
        "{dom}"
    );
    assert!(dom.contains("<pre id=\"errors\"></pre>"), "errors shown");
    // Nothing fetched: the browser's resource timing has no entry.
    assert_eq!(
        html_attr(&dom, "data-resources").as_deref(),
        Some("0"),
        "resources fetched"
    );
    assert!(
        dom.contains("verdict: <span class=\"pass\">PASS</span>"),
        "run panel"
    );

    // The slider (an `input` event on it) sets the time.
    let dom = browse(
        &browser,
        &d,
        &format!("{url}#slider={mid}"),
        &["--dump-dom".into()],
    );
    assert_eq!(
        html_attr(&dom, "data-errors").as_deref(),
        Some("0"),
        "{dom}"
    );
    assert!(
        dom.contains(&format!("t = {mid:.2} / ")),
        "time label after the slider moved"
    );

    // Screenshots: the arm is drawn, and it moved.
    let start = screenshot(&browser, &d, &format!("{url}#t=0"), "t0.png");
    let middle = screenshot(&browser, &d, &format!("{url}#slider={mid}"), "mid.png");
    let (a, b) = (drawn(&start), drawn(&middle));
    assert!(
        a > 0.02 && b > 0.02,
        "drawn share of the view: t=0 {a:.4}, mid {b:.4}"
    );
    let moved = changed(&start, &middle);
    eprintln!("drawn share of the view: t=0 {a:.4}, t={mid:.2} {b:.4}; changed {moved:.4}");
    assert!(
        moved > 0.01,
        "t = 0 and t = {mid} differ in {moved:.4} of the view"
    );
    if std::env::var_os("POPUP_KEEP_SCREENSHOTS").is_some() {
        eprintln!("screenshots kept in {}", d.display());
    } else {
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn the_same_inputs_give_the_same_page_and_dash_writes_it_to_stdout() {
    let d = tmp("cli-view", "determinism");
    let (plan, report) = lab_plan_and_report(&d);
    let args = |out: &str| {
        vec![
            "view".to_string(),
            plan.display().to_string(),
            "--report".into(),
            report.display().to_string(),
            "-o".into(),
            out.to_string(),
        ]
    };
    let a = d.join("a.html");
    let out = popup(&args("-").iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.status.success(), "{}", text(&out));
    popup_ok(
        &args(a.to_str().unwrap())
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert_eq!(
        out.stdout,
        std::fs::read(&a).unwrap(),
        "stdout and file differ"
    );
    assert!(out.stdout.starts_with(b"<!DOCTYPE html>"));
    // The default output: view.html beside the plan; without a report.
    popup_ok(&["view", plan.to_str().unwrap()]);
    let html = std::fs::read_to_string(plan.with_file_name("view.html")).unwrap();
    assert!(html.contains("\"runs\":[]"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_inputs_exit_2_naming_the_file() {
    let d = tmp("cli-view", "errors");
    let (plan, report) = lab_plan_and_report(&d);
    let plan_s = plan.to_str().unwrap();
    let expect_2 = |args: &[&str], needles: &[&str]| {
        let out = popup(args);
        let t = text(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {t}");
        assert!(!t.contains("panicked"), "{t}");
        for n in needles {
            assert!(t.contains(n), "{args:?}: `{n}` not in {t}");
        }
    };
    let missing = d.join("nope.json");
    expect_2(&["view", missing.to_str().unwrap()], &["nope.json"]);
    // A folder without report.json.
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    expect_2(
        &["view", plan_s, "--report", empty.to_str().unwrap()],
        &["report.json"],
    );
    // A time series of other joints.
    let other = d.join("other");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::copy(report.join("report.json"), other.join("report.json")).unwrap();
    let csv = std::fs::read_to_string(report.join("timeseries.csv")).unwrap();
    std::fs::write(
        other.join("timeseries.csv"),
        csv.replacen("q_joint2", "q_elbow", 1),
    )
    .unwrap();
    expect_2(
        &["view", plan_s, "--report", other.to_str().unwrap()],
        &["timeseries.csv", "q_joint2", "joint1, joint2, joint3"],
    );
    // The output may not be the plan.
    expect_2(&["view", plan_s, "-o", plan_s], &["plan being viewed"]);
    let _ = std::fs::remove_dir_all(&d);
}
