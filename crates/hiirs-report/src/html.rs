//! Renders a [`Document`] as one self-contained HTML page: inline CSS and SVG, no script,
//! no external reference.

use crate::doc::{Block, Cell, Document, Table};

/// Escapes text for HTML content and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

const STYLE: &str = "
body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; margin: 0 auto;
  max-width: 1100px; padding: 1.5em 2em 4em; color: #1b1b1b; line-height: 1.45; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; }
h2 { border-bottom: 2px solid #ccd; padding-bottom: 0.2em; margin-top: 2.2em; }
nav ol { columns: 2; font-size: 0.95em; }
table { border-collapse: collapse; margin: 0.6em 0 1.4em; font-size: 0.9em; }
caption { caption-side: top; text-align: left; font-weight: 600; padding-bottom: 0.4em; }
th, td { border: 1px solid #c8c8d0; padding: 0.25em 0.6em; text-align: left; }
th { background: #eef0f6; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr:nth-child(even) td { background: #fafafd; }
td.flag { background: #ffe1d6 !important; color: #8a1c00; font-weight: 600; }
figure { margin: 1em 0 2em; }
figure svg { width: 100%; max-width: 820px; height: auto; border: 1px solid #e3e3ea; }
figcaption { font-size: 0.92em; color: #333; max-width: 820px; margin-top: 0.3em; }
.note { color: #555; font-size: 0.92em; }
";

fn table(t: &Table) -> String {
    let mut out = format!(
        "<table id=\"{}\">\n<caption>{}</caption>\n<thead><tr>",
        escape(&t.id),
        escape(&t.caption)
    );
    for h in &t.header {
        out.push_str(&format!("<th>{}</th>", escape(h)));
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in &t.rows {
        out.push_str("<tr>");
        for Cell { text, flagged } in row {
            let class = match (*flagged, numeric(text)) {
                (true, true) => " class=\"num flag\"",
                (true, false) => " class=\"flag\"",
                (false, true) => " class=\"num\"",
                (false, false) => "",
            };
            out.push_str(&format!("<td{class}>{}</td>", escape(text)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody></table>\n");
    out
}

/// Whether a cell holds one number (right-aligned): a number, optionally with " %", " ⚠"
/// or "± half-width", or "–" / "n/a".
fn numeric(text: &str) -> bool {
    let t = text
        .trim()
        .trim_end_matches('⚠')
        .trim_end()
        .trim_end_matches('%')
        .trim_end();
    if t == "–" || t == "n/a" {
        return true;
    }
    t.split(" ± ")
        .all(|part| part.trim().parse::<f64>().is_ok())
}

/// The SVG as inline markup: without an XML declaration, and without the namespace
/// declaration (the HTML parser puts `<svg>` in the SVG namespace itself), so the page holds
/// no URL at all.
fn inline_svg(svg: &str) -> String {
    let body = match svg.find("<svg") {
        Some(i) => &svg[i..],
        None => svg,
    };
    body.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1)
}

/// The page.
pub fn render(document: &Document) -> String {
    let mut out = String::new();
    out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    out.push_str(&format!("<title>{}</title>\n", escape(&document.title)));
    out.push_str(&format!("<style>{STYLE}</style>\n</head>\n<body>\n"));
    out.push_str(&format!("<h1>{}</h1>\n", escape(&document.title)));
    for p in &document.intro {
        out.push_str(&format!("<p>{}</p>\n", escape(p)));
    }
    out.push_str("<nav><ol>\n");
    for s in &document.sections {
        out.push_str(&format!(
            "<li><a href=\"#{}\">{}</a></li>\n",
            escape(&s.id),
            escape(&s.title)
        ));
    }
    out.push_str("</ol></nav>\n");
    for s in &document.sections {
        out.push_str(&format!(
            "<section id=\"{}\">\n<h2>{}</h2>\n",
            escape(&s.id),
            escape(&s.title)
        ));
        for block in &s.blocks {
            match block {
                Block::Paragraph(p) => out.push_str(&format!("<p>{}</p>\n", escape(p))),
                Block::List(items) => {
                    out.push_str("<ul>\n");
                    for i in items {
                        out.push_str(&format!("<li>{}</li>\n", escape(i)));
                    }
                    out.push_str("</ul>\n");
                }
                Block::Table(t) => out.push_str(&table(t)),
                Block::Figure(f) => out.push_str(&format!(
                    "<figure id=\"{}\">\n{}\n<figcaption>{}</figcaption>\n</figure>\n",
                    escape(&f.id),
                    inline_svg(&f.svg),
                    escape(&f.caption)
                )),
            }
        }
        out.push_str("</section>\n");
    }
    out.push_str("</body>\n</html>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::{Figure, Section};

    fn document() -> Document {
        let mut t = Table::new(
            "t1",
            "Table 1. <J1> & J2",
            &["index", "ours", "paper", "diff"],
        );
        t.compare(&["J1"], 1.2, Some(1.0));
        t.compare(&["J2"], 1.0, None);
        Document {
            title: "A \"study\"".into(),
            intro: vec!["x < y".into()],
            sections: vec![Section {
                id: "s1".into(),
                title: "One".into(),
                blocks: vec![
                    Block::Table(t),
                    Block::Figure(Figure {
                        id: "fig1".into(),
                        caption: "Fig. 1".into(),
                        svg: "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"><rect/></svg>".into(),
                    }),
                ],
            }],
        }
    }

    #[test]
    fn the_page_escapes_text_and_holds_no_url() {
        let page = render(&document());
        assert!(page.contains("<title>A &quot;study&quot;</title>"));
        assert!(page.contains("<p>x &lt; y</p>"));
        assert!(page.contains("<caption>Table 1. &lt;J1&gt; &amp; J2</caption>"));
        assert!(!page.contains("http") && !page.contains("<?xml"), "{page}");
        assert!(page.contains("<figure id=\"fig1\">\n<svg><rect/></svg>"));
        assert!(page.contains("<a href=\"#s1\">One</a>"));
    }

    #[test]
    fn numbers_align_right_and_large_differences_are_marked() {
        let page = render(&document());
        assert!(page.contains("<td>J1</td><td class=\"num\">1.2</td><td class=\"num\">1</td><td class=\"num flag\">+20.0 % ⚠</td>"), "{page}");
        assert!(page.contains("<td>J2</td><td class=\"num\">1</td><td class=\"num\">–</td>"));
        assert!(numeric("1.25 ± 0.02") && numeric("n/a") && numeric("-7.3 %"));
        assert!(!numeric("J1") && !numeric("1.2 m"));
    }
}
