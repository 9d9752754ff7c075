//! The page, written here and compiled into the binary: no CDN, no external URL.

/// The page.
pub const INDEX_HTML: &str = include_str!("../assets/index.html");
/// Its script (charts drawn as SVG by hand).
pub const APP_JS: &str = include_str!("../assets/app.js");
/// Its style.
pub const APP_CSS: &str = include_str!("../assets/app.css");
