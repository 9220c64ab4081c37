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
    let root = root();
    for page in pages()
        .iter()
        .map(|p| format!("docs/{p}"))
        .chain(["README.md".into()])
    {
        let path = root.join(&page);
        let text = std::fs::read_to_string(&path).expect("a page");
        let folder = path.parent().expect("a page lies in a folder");
        for reference in parent_relative_paths(&text) {
            let resolved = lexically_normal(&folder.join(reference));
            assert!(
                resolved.starts_with(&root),
                "{page} refers to {reference}, outside the repository ({})",
                resolved.display()
            );
        }
    }
}

/// Every path in `text` that climbs to a parent folder (`../...`), as written: up to the
/// first space, quote, backtick or bracket.
fn parent_relative_paths(text: &str) -> Vec<&str> {
    let ends = |c: char| c.is_whitespace() || "`'\"()[]<>,;".contains(c);
    text.match_indices("../")
        .filter(|(at, _)| text[..*at].chars().next_back().is_none_or(ends))
        .map(|(at, _)| {
            let rest = &text[at..];
            &rest[..rest.find(ends).unwrap_or(rest.len())]
        })
        .collect()
}

/// `path` with its `.` and `..` components taken out, without touching the file system.
fn lexically_normal(path: &std::path::Path) -> std::path::PathBuf {
    let mut normal = std::path::PathBuf::new();
    for component in path.components() {
        match component {
            std::path::Component::ParentDir => {
                normal.pop();
            }
            std::path::Component::CurDir => {}
            other => normal.push(other),
        }
    }
    normal
}

#[test]
fn a_path_that_leaves_the_repository_is_found() {
    // The check above would catch a page pointing one level above the workspace.
    let root = root();
    let folder = root.join("docs");
    let outside = parent_relative_paths("see [notes](../../notes/x.md) and `../README.md`.");
    assert_eq!(outside, ["../../notes/x.md", "../README.md"]);
    assert!(!lexically_normal(&folder.join(outside[0])).starts_with(&root));
    assert!(lexically_normal(&folder.join(outside[1])).starts_with(&root));
}
