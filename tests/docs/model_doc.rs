//! Citations of docs/model.md: every "docs/model.md §x.y" in the repository (and every "§x.y" in
//! docs/model.md itself) names a section the document has, and nothing cites the engineering
//! specification, which is not in the repository.

use std::collections::BTreeSet;
use std::path::Path;

use crate::{text_files, ROOT};

/// The section numbers of docs/model.md's headings ("## 1. Plant" is 1, "### 1.2 …" is 1.2).
fn sections(doc: &str) -> BTreeSet<String> {
    doc.lines()
        .filter(|l| l.starts_with('#'))
        .filter_map(|l| {
            let title = l.trim_start_matches('#').trim_start();
            let number: String = title.chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
            let number = number.trim_end_matches('.');
            (!number.is_empty()).then(|| number.to_string())
        })
        .collect()
}

/// The section numbers cited in `text` after each `marker`: "§1.2", "§3, §4", "§2.2–§2.4",
/// "§1 and §5".
fn citations(text: &str, marker: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (i, _) in text.match_indices(marker) {
        let mut rest = &text[i + marker.len()..];
        while let Some(after) = rest.strip_prefix('§') {
            let number: String = after.chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
            out.push(number.trim_end_matches('.').to_string());
            rest = &after[number.len()..];
            match [", ", "–", "-", " and ", " to "].iter().find(|sep| rest.starts_with(&format!("{sep}§"))) {
                Some(sep) => rest = &rest[sep.len()..],
                None => break,
            }
        }
    }
    out
}

#[test]
fn citations_of_the_model_document_name_existing_sections() {
    let doc = std::fs::read_to_string(format!("{ROOT}/docs/model.md")).unwrap();
    let known = sections(&doc);
    assert!(known.contains("1.2") && known.contains("7"), "docs/model.md's sections: {known:?}");
    let mut files = Vec::new();
    text_files(Path::new(ROOT), &mut files);
    let mut dangling = Vec::new();
    let mut cited = 0;
    // This file's examples are not citations.
    for (path, text) in files.iter().filter(|(p, _)| !p.ends_with(file!())) {
        let marker = if path.ends_with("docs/model.md") { "" } else { "model.md " };
        let found = if marker.is_empty() { citations(text, "") } else { citations(text, marker) };
        cited += found.len();
        dangling.extend(found.into_iter().filter(|s| !known.contains(s)).map(|s| format!("{}: §{s}", path.display())));
    }
    assert!(cited > 50, "only {cited} citations found: is the scan reading the tree?");
    assert!(dangling.is_empty(), "citations of sections docs/model.md does not have:\n{}", dangling.join("\n"));
}

#[test]
fn nothing_cites_the_specification() {
    let old = concat!("SPEC", " §");
    let mut files = Vec::new();
    text_files(Path::new(ROOT), &mut files);
    let hits: Vec<_> = files
        .iter()
        .flat_map(|(path, text)| {
            text.lines()
                .enumerate()
                .filter(|(_, l)| l.contains(old) || l.contains(concat!("SPEC", " section")))
                .map(move |(n, _)| format!("{}:{}", path.display(), n + 1))
        })
        .collect();
    assert!(hits.is_empty(), "cite docs/model.md sections instead of the specification:\n{}", hits.join("\n"));
}

#[test]
fn citation_parsing() {
    let t = "see docs/model.md §1.2, docs/model.md §3, §4. and docs/model.md §2.2–§2.4; model.md §9 x";
    assert_eq!(citations(t, "model.md "), ["1.2", "3", "4", "2.2", "2.4", "9"]);
    assert_eq!(
        sections("# T\n## 1. Plant\n### 1.2 Table\n## References\n"),
        BTreeSet::from(["1".into(), "1.2".into()])
    );
}

/// Figures docs/model.md quotes from results/summary.md: the words before the number in the
/// document, and the summary row (case, α, algorithm) and column header it comes from.
const QUOTED: &[(&str, [&str; 3], &str)] = &[("ask for peak |u| = ", ["large", "25", "mfsmc"], "peak \\|u\\|")];

/// The cell of results/summary.md's first table in the row starting with `key`, column `header`.
fn summary_cell(summary: &str, key: [&str; 3], header: &str) -> String {
    let cells = |l: &str| l.trim().trim_matches('|').split(" | ").map(str::trim).map(String::from).collect::<Vec<_>>();
    let head = summary.lines().find(|l| l.starts_with("| case |")).map(cells).expect("the summary table");
    let column = head.iter().position(|h| h.starts_with(header)).unwrap_or_else(|| panic!("no column {header}"));
    let row = summary.lines().map(cells).find(|r| r.len() > 3 && r[..3] == key).expect("the row");
    row[column].clone()
}

#[test]
fn figures_quoted_in_the_model_document_are_the_results() {
    let doc = std::fs::read_to_string(format!("{ROOT}/docs/model.md")).unwrap();
    let summary = std::fs::read_to_string(format!("{ROOT}/results/summary.md")).unwrap();
    for (before, key, header) in QUOTED {
        let quoted = doc.split(before).nth(1).unwrap_or_else(|| panic!("docs/model.md no longer says `{before}`"));
        let quoted: String = quoted.chars().take_while(|c| c.is_ascii_digit() || *c == ',' || *c == '.').collect();
        let measured = summary_cell(&summary, *key, header);
        assert_eq!(quoted.replace(',', ""), measured, "docs/model.md `{before}{quoted}` vs results/summary.md {key:?}");
    }
}
