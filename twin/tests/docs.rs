//! The documentation holds together: the README stays the front door (under 200 lines), it
//! links every page of `docs/`, and every page is included in the crate for rustdoc, so
//! its code blocks run as doctests (the README's are, as the crate's own documentation).

mod common;

use common::root;

fn pages() -> Vec<String> {
    let mut pages: Vec<String> = std::fs::read_dir(root().join("docs"))
        .expect("docs/")
        .filter_map(|entry| {
            let name = entry.ok()?.file_name().into_string().ok()?;
            name.ends_with(".md").then_some(name)
        })
        .collect();
    pages.sort();
    pages
}

#[test]
fn the_readme_is_short_and_links_every_page_and_every_page_is_doctested() {
    let readme = std::fs::read_to_string(root().join("README.md")).expect("README.md");
    let lib = std::fs::read_to_string(root().join("src/lib.rs")).expect("src/lib.rs");
    let lines = readme.lines().count();
    println!("README.md: {lines} lines; docs pages: {:?}", pages());
    assert!(lines <= 200, "README.md has {lines} lines, at most 200");
    assert!(lib.contains("#![doc = include_str!(\"../README.md\")]"));
    let pages = pages();
    assert!(pages.len() >= 10, "{pages:?}");
    for page in &pages {
        assert!(
            readme.contains(&format!("(docs/{page})")),
            "README.md does not link docs/{page}"
        );
        assert!(
            lib.contains(&format!("include_str!(\"../docs/{page}\")")),
            "src/lib.rs does not include docs/{page} for its doctests"
        );
    }
}

#[test]
fn no_page_refers_to_a_file_outside_the_repository() {
    for page in pages()
        .iter()
        .map(|p| format!("docs/{p}"))
        .chain(["README.md".into()])
    {
        let text = std::fs::read_to_string(root().join(&page)).expect("a page");
        assert!(!text.contains("../shared"), "{page} refers to ../shared");
    }
}
