//! PNG stills of a run for reports: the viewer page, paused at chosen times
//! (`viewer.html#t=<seconds>`), rendered by headless Chromium with its software WebGL.
//!
//! Chromium is the one renderer of the page we test against (`tests/headless_chromium.rs`), so a
//! still looks like the page does; it is found at `ROVERDYN_CHROMIUM` or `/usr/bin/chromium`
//! (Debian's `chromium` package). Without it the command says so and writes nothing.

use crate::ViewerError;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The browser flags: headless, no network of its own, software WebGL.
pub const CHROMIUM_FLAGS: [&str; 10] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--hide-scrollbars",
];

/// Longest a still may take before the browser is stopped.
const TIMEOUT: Duration = Duration::from_secs(90);

/// The browser to render with: `ROVERDYN_CHROMIUM` if set, else the first of Debian's and
/// the usual install paths that exists.
pub fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("ROVERDYN_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    [
        "/usr/bin/chromium",
        "/usr/bin/chromium-browser",
        "/usr/bin/google-chrome",
    ]
    .into_iter()
    .map(PathBuf::from)
    .find(|p| p.is_file())
}

/// The still's file name for time `t_s`: `still_<t>s.png`, the time as written.
pub fn still_name(t_s: f64) -> String {
    format!("still_{t_s}s.png")
}

/// Renders `page` (a viewer page) at each of `times_s` into `out_dir`, `width × height` pixels,
/// with `browser`; returns the files written, in order.
pub fn render_stills(
    browser: &Path,
    page: &Path,
    times_s: &[f64],
    out_dir: &Path,
    (width, height): (u32, u32),
) -> Result<Vec<PathBuf>, ViewerError> {
    if !page.is_file() {
        return Err(ViewerError::input(
            page,
            "no viewer page; run `roverdyn view` first",
        ));
    }
    if let Some(t) = times_s.iter().find(|t| !t.is_finite() || **t < 0.0) {
        return Err(ViewerError::input(
            page,
            format!("still time must be >= 0, got {t}"),
        ));
    }
    let page = page
        .canonicalize()
        .map_err(|e| ViewerError::input(page, e.to_string()))?;
    times_s
        .iter()
        .map(|&t| {
            let png = out_dir.join(still_name(t));
            screenshot(browser, &page, t, &png, (width, height))?;
            Ok(png)
        })
        .collect()
}

/// One headless screenshot of `page` paused at `t_s`.
fn screenshot(
    browser: &Path,
    page: &Path,
    t_s: f64,
    png: &Path,
    (width, height): (u32, u32),
) -> Result<(), ViewerError> {
    let profile = std::env::temp_dir().join(format!(
        "roverdyn-still-{}-{}",
        std::process::id(),
        png.file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    ));
    let fail = |reason: String| ViewerError::input(browser, reason);
    let mut child = Command::new(browser)
        .args(CHROMIUM_FLAGS)
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--window-size={width},{height}"))
        .arg(format!("--screenshot={}", png.display()))
        .arg(format!("file://{}#t={t_s}", page.display()))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| fail(format!("cannot start the browser: {e}")))?;
    let deadline = Instant::now() + TIMEOUT;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() > deadline => {
                let _ = child.kill();
                let _ = std::fs::remove_dir_all(&profile);
                return Err(fail(format!("no still after {} s", TIMEOUT.as_secs())));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return Err(fail(e.to_string())),
        }
    };
    let _ = std::fs::remove_dir_all(&profile);
    if !status.success() || !png.is_file() {
        return Err(fail(format!(
            "the browser exited with {status} and wrote no {}",
            png.display()
        )));
    }
    Ok(())
}
