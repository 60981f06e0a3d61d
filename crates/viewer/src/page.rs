//! The page: the HTML, CSS and JavaScript under `assets/` (our own, embedded at compile time)
//! with the run's data inlined as JSON, so one file opens offline with nothing fetched.

use crate::page_data::PageData;

const HTML: &str = include_str!("../assets/viewer.html");
const CSS: &str = include_str!("../assets/viewer.css");
/// The scripts, in load order: each uses only those before it.
const JS: [&str; 6] = [
    include_str!("../assets/mat4.js"),
    include_str!("../assets/meshes.js"),
    include_str!("../assets/renderer.js"),
    include_str!("../assets/plot.js"),
    include_str!("../assets/app.js"),
    include_str!("../assets/controls.js"),
];

/// The self-contained page showing `data`.
pub fn render_page(data: &PageData) -> Result<String, serde_json::Error> {
    let json = serde_json::to_string(data)?;
    // A JSON text can hold `</` only inside strings, where `<\/` means the same; this keeps a
    // name like `</script>` from closing the data element.
    let json = json.replace("</", "<\\/");
    let title = html_escape(data.name.as_deref().unwrap_or("roverdyn run"));
    Ok(HTML
        .replace("{{TITLE}}", &title)
        .replace("/*{{CSS}}*/", CSS)
        .replace("/*{{JS}}*/", &JS.join("\n"))
        .replace("{{DATA}}", &json))
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
