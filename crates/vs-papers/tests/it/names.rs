//! Only vs-papers knows the papers (`docs/ARCHITECTURE.md`): in every other crate of the
//! workspace's `crates/` folder, the words "paper", "theorem", "assumption" and "lemma" may
//! appear in comments and doc comments (citations), never in code — not in an item's name, a
//! field, a variant, a string or an identifier of a test. This test reads the sources and
//! fails on a violation, naming the file, the line and the word.

use std::path::{Path, PathBuf};

/// The words that mark paper material outside a citation.
const WORDS: [&str; 4] = ["paper", "theorem", "assumption", "lemma"];

/// Crates under `crates/` that are not toolkit crates: this one, and the fuzz targets (their
/// own workspace, exercising the same public API).
const EXEMPT: [&str; 2] = ["vs-papers", "fuzz"];

/// The code of one line, without its comment: everything before a `//` that is not inside a
/// string literal. Doc attributes (`#[doc = …]`) count as comments.
fn code_of(line: &str) -> &str {
    let trimmed = line.trim_start();
    if trimmed.starts_with("#[doc") || trimmed.starts_with("#![doc") {
        return "";
    }
    let bytes = line.as_bytes();
    let mut in_string = false;
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'\\' if in_string => i += 1,
            b'"' => in_string = !in_string,
            b'/' if !in_string && bytes.get(i + 1) == Some(&b'/') => return &line[..i],
            _ => {}
        }
        i += 1;
    }
    line
}

/// Every (line number, word) of `source` where a marked word appears in code.
fn violations(source: &str) -> Vec<(usize, &'static str)> {
    let mut found = Vec::new();
    for (number, line) in source.lines().enumerate() {
        let code = code_of(line).to_lowercase();
        for word in WORDS {
            if code.contains(word) {
                found.push((number + 1, word));
            }
        }
    }
    found
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn the_checker_finds_names_strings_and_identifiers_but_not_citations() {
    let source = r#"
//! Implements eq. (12) of paper A (Theorem 4.1).
/// The law of the paper's Lemma 2.
pub fn paper_a() {}
pub struct Law { theorem_number: usize }
const S: &str = "Assumption 2.1 fails"; // the paper's wording
let url = "https://example.org/x"; // a comment after a string with // inside
#[doc = "paper"]
fn ok() {}
"#;
    let v = violations(source);
    assert_eq!(
        v,
        vec![(4, "paper"), (5, "theorem"), (6, "assumption")],
        "{v:?}"
    );
}

#[test]
fn no_toolkit_crate_names_a_paper_outside_citations() {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut checked = 0;
    let mut report = Vec::new();
    let entries = std::fs::read_dir(&crates).expect("the crates folder");
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if EXEMPT.contains(&name.as_str()) || !entry.path().is_dir() {
            continue;
        }
        let mut files = Vec::new();
        for part in ["src", "tests", "examples", "benches"] {
            rust_files(&entry.path().join(part), &mut files);
        }
        for file in files {
            let source = std::fs::read_to_string(&file).expect("a readable source file");
            checked += 1;
            for (line, word) in violations(&source) {
                report.push(format!(
                    "{}:{line}: `{word}` outside a comment",
                    file.display()
                ));
            }
        }
    }
    assert!(
        checked > 50,
        "only {checked} files found under {}",
        crates.display()
    );
    assert!(
        report.is_empty(),
        "paper material in toolkit crates (move it to vs-papers or into a citation):\n{}",
        report.join("\n")
    );
}
