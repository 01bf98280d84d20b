//! The published sources flapsynth's models and committed problems are drawn from, each under
//! the short name reports and problem files use for it, and the "Sources" section a report
//! ends with: the full reference of every short name its text uses. README's Sources section
//! lists the same references (a test holds the two together).

/// One published source: the short name the text uses, and its full reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Source {
    /// The name text cites it by, e.g. `Sarda 2022`.
    pub short: &'static str,
    /// Authors, title, venue, year and identifier, as one Markdown line.
    pub reference: &'static str,
}

/// Every source, in the order of the committed problems' file names (`seed000_...` to
/// `seed004_...`).
pub const SOURCES: &[Source] = &[
    Source {
        short: "Bat-wing 2025",
        reference: "B. D., Z. C., J. L., S. W., B. J. and A. S. (Zhejiang University), \
                    \"Aerodynamic Lift Modeling and Analysis of a Bat-like Flexible \
                    Flapping-Wing Robot\", *Modelling* 6(4), 117, 2025, \
                    doi:10.3390/modelling6040117 (the copy read names its authors only by the \
                    initials of its contributions statement).",
    },
    Source {
        short: "Fold-wing 2025",
        reference: "S. Y., Y. Z., P. G., H. X. and S. J. (Hunan University of Technology), \
                    \"Design and Aerodynamic Analysis of a Flapping Mechanism for Foldable \
                    Biomimetic Aircraft\", *Biomimetics* 10(1), 61, 2025, \
                    doi:10.3390/biomimetics10010061 (the copy read names its authors only by the \
                    initials of its contributions statement).",
    },
    Source {
        short: "Stowers & Lentink 2015",
        reference: "A. K. Stowers and D. Lentink, \"Folding in and out: passive morphing in \
                    flapping wings\", *Bioinspiration & Biomimetics* 10(2), 025001, 2015, \
                    doi:10.1088/1748-3190/10/2/025001.",
    },
    Source {
        short: "Sarda 2022",
        reference: "Y. Sarda, \"Design, Development and Aerodynamic Analysis of an \
                    Ornithopter\", B.Tech. project report, Discipline of Mechanical \
                    Engineering, Indian Institute of Technology Indore, May 2022 (supervised \
                    by D. Deshmukh).",
    },
    Source {
        short: "Zhu 2022",
        reference: "D. Zhu, \"A Study on the Dynamic Effects of Active Pitch Control in an \
                    Flapping Wing Robot with Elastic Element\", M.S. thesis, Mechanical \
                    Engineering, University of California San Diego, 2022 (committee chair \
                    N. Gravish).",
    },
];

/// The Markdown line of one source: its short name in bold, then its reference.
pub fn line(source: &Source) -> String {
    format!("- **{}**: {}", source.short, source.reference)
}

/// The sources `text` names, in [`SOURCES`] order.
pub fn cited_in(text: &str) -> Vec<&'static Source> {
    SOURCES.iter().filter(|s| text.contains(s.short)).collect()
}

/// `text` (a report's Markdown) with a closing "Sources" section giving the full reference of
/// every source it names, when it names any.
pub fn with_sources(mut text: String) -> String {
    let cited = cited_in(&text);
    if cited.is_empty() {
        return text;
    }
    if !text.ends_with("\n\n") {
        text.push('\n');
    }
    text.push_str("## Sources\n\n");
    for source in cited {
        text.push_str(&line(source));
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_report_lists_what_it_names_and_nothing_else() {
        let text = with_sources("# A\n\nAs Sarda 2022 and Zhu 2022 find.\n".to_string());
        assert!(text.ends_with(&format!(
            "## Sources\n\n{}\n{}\n",
            line(&SOURCES[3]),
            line(&SOURCES[4])
        )));
        assert!(!text.contains("Stowers"));
        let plain = "# A\n\nNo source here.\n".to_string();
        assert_eq!(with_sources(plain.clone()), plain);
    }

    #[test]
    fn readme_gives_every_reference_as_written_here() {
        let readme = include_str!("../../README.md");
        let section = &readme[readme.find("\n## Sources\n").expect("README has Sources")..];
        for source in SOURCES {
            assert!(
                section.contains(&line(source)),
                "README's Sources lacks {:?}",
                source.short
            );
        }
    }
}
