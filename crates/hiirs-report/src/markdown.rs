//! Renders a [`Document`] as Markdown with the same tables as the HTML page; figures are
//! linked SVG files (`figures/<id>.svg`) with their captions.

use crate::doc::{Block, Document, Table};

fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

fn table(t: &Table) -> String {
    let mut out = format!("**{}** <a id=\"{}\"></a>\n\n", cell(&t.caption), t.id);
    out.push_str(&format!(
        "| {} |\n",
        t.header
            .iter()
            .map(|h| cell(h))
            .collect::<Vec<_>>()
            .join(" | ")
    ));
    out.push_str(&format!(
        "|{}|\n",
        t.header
            .iter()
            .enumerate()
            .map(|(k, _)| if k == 0 { " :-- " } else { " --: " })
            .collect::<Vec<_>>()
            .join("|")
    ));
    for row in &t.rows {
        let cells: Vec<String> = row
            .iter()
            .map(|c| {
                if c.flagged {
                    format!("**{}**", cell(&c.text))
                } else {
                    cell(&c.text)
                }
            })
            .collect();
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out.push('\n');
    out
}

/// The Markdown text.
pub fn render(document: &Document) -> String {
    let mut out = format!("# {}\n\n", document.title);
    for p in &document.intro {
        out.push_str(&format!("{p}\n\n"));
    }
    for s in &document.sections {
        out.push_str(&format!("## {}\n\n", s.title));
        for block in &s.blocks {
            match block {
                Block::Paragraph(p) => out.push_str(&format!("{p}\n\n")),
                Block::List(items) => {
                    for i in items {
                        out.push_str(&format!("- {i}\n"));
                    }
                    out.push('\n');
                }
                Block::Table(t) => out.push_str(&table(t)),
                Block::Figure(f) => out.push_str(&format!(
                    "![{id}](figures/{id}.svg)\n\n*{caption}*\n\n",
                    id = f.id,
                    caption = f.caption.replace('*', "\\*")
                )),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::{Figure, Section};

    #[test]
    fn tables_figures_and_lists_render_as_markdown() {
        let mut t = Table::new("t1", "Table 1. a|b", &["index", "ours", "paper", "diff"]);
        t.compare(&["J1"], 1.2, Some(1.0));
        let document = Document {
            title: "Study".into(),
            intro: vec!["Intro.".into()],
            sections: vec![Section {
                id: "s1".into(),
                title: "One".into(),
                blocks: vec![
                    Block::List(vec!["a".into(), "b".into()]),
                    Block::Table(t),
                    Block::Figure(Figure {
                        id: "fig1".into(),
                        caption: "Fig. 1 *ours*".into(),
                        svg: String::new(),
                    }),
                ],
            }],
        };
        assert_eq!(
            render(&document),
            "# Study\n\nIntro.\n\n## One\n\n- a\n- b\n\n\
             **Table 1. a\\|b** <a id=\"t1\"></a>\n\n\
             | index | ours | paper | diff |\n| :-- | --: | --: | --: |\n\
             | J1 | 1.2 | 1 | **+20.0 % ⚠** |\n\n\
             ![fig1](figures/fig1.svg)\n\n*Fig. 1 \\*ours\\**\n\n"
        );
    }
}
