//! The library's modules depend on each other one way (issue #14): no cycle among the
//! top-level modules of `src/` (the binary's `cli/` aside). Dependencies are read from the
//! code (`crate::module` outside comments and outside `#[cfg(test)]` modules).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

fn sources(dir: &Path, out: &mut Vec<(String, String)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push((
                path.to_string_lossy().into_owned(),
                std::fs::read_to_string(&path).unwrap(),
            ));
        }
    }
}

/// The top-level module a file under `src/` belongs to.
fn module_of(file: &str) -> Option<String> {
    let rel = file.strip_prefix("src/")?;
    let first = rel.split('/').next()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    (!matches!(name, "lib" | "main" | "cli")).then(|| name.to_string())
}

/// The top-level modules named as `crate::x` in the code (comments and test modules out).
fn dependencies(src: &str) -> BTreeSet<String> {
    let code = src.split("#[cfg(test)]").next().unwrap_or(src);
    let mut deps = BTreeSet::new();
    for line in code.lines() {
        let line = line.split("//").next().unwrap_or("");
        let mut rest = line;
        while let Some(i) = rest.find("crate::") {
            rest = &rest[i + "crate::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                .collect();
            if !name.is_empty() {
                deps.insert(name);
            }
        }
    }
    deps
}

#[test]
fn the_library_modules_have_no_import_cycle() {
    let mut files = Vec::new();
    sources(Path::new("src"), &mut files);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (file, src) in &files {
        let Some(m) = module_of(file) else { continue };
        let deps = dependencies(src);
        let entry = graph.entry(m.clone()).or_default();
        entry.extend(deps.into_iter().filter(|d| *d != m));
    }
    assert!(graph.len() > 10, "modules found: {:?}", graph.keys());
    if let Some(cycle) = find_cycle(&graph) {
        panic!("import cycle: {}", cycle.join(" -> "));
    }
}

/// A cycle of the graph, by name, if it has one (depth-first search for a back edge).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        m: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(m.to_string(), 1);
        stack.push(m.to_string());
        for d in graph.get(m).into_iter().flatten() {
            match state.get(d.as_str()).copied().unwrap_or(0) {
                1 => {
                    let from = stack.iter().position(|s| s == d).unwrap();
                    let mut cycle = stack[from..].to_vec();
                    cycle.push(d.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(d, graph, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(m.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in graph.keys() {
        if state.get(m.as_str()).copied().unwrap_or(0) == 0
            && let Some(c) = visit(m, graph, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

#[test]
fn the_cycle_check_catches_a_cycle() {
    // The checker itself: two modules naming each other are a cycle.
    let a = dependencies("use crate::grid::Grid;\n// crate::sim in a comment\n");
    assert_eq!(a, BTreeSet::from(["grid".to_string()]));
    let b = dependencies("fn f() { crate::world::World::new(); }\n#[cfg(test)]\nuse crate::x;");
    assert_eq!(b, BTreeSet::from(["world".to_string()]));
    let graph = |edges: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            g.entry(a.to_string()).or_default().insert(b.to_string());
        }
        g
    };
    let cyclic = graph(&[("grid", "math"), ("grid", "planner"), ("planner", "grid")]);
    let cycle = find_cycle(&cyclic).expect("grid <-> planner is a cycle");
    assert!(cycle.contains(&"grid".to_string()) && cycle.contains(&"planner".to_string()));
    assert_eq!(
        find_cycle(&graph(&[("a", "b"), ("b", "c"), ("a", "c")])),
        None
    );
}

/// The README's library snippet is the crate's first doctest, line for line (issue #39): the
/// doctest compiles and runs it, so the README's copy cannot drift into code that does not
/// build.
#[test]
fn the_readme_library_snippet_is_the_crates_doctest() {
    let readme = std::fs::read_to_string("README.md").unwrap();
    let start = readme
        .find("```rust\n")
        .expect("a rust block in the README")
        + "```rust\n".len();
    let snippet: Vec<&str> = readme[start..]
        .lines()
        .take_while(|l| *l != "```")
        .collect();
    let lib = std::fs::read_to_string("src/lib.rs").unwrap();
    let doc: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l).to_string())
        .collect();
    // The first fence line that is exactly ``` closes the data-flow picture (```text); the
    // second opens the doctest.
    let fences: Vec<usize> = (0..doc.len()).filter(|&i| doc[i] == "```").collect();
    assert!(fences.len() >= 3, "no doctest in src/lib.rs's docs");
    let blocks: Vec<&str> = doc[fences[1] + 1..fences[2]]
        .iter()
        .map(String::as_str)
        .collect();
    assert_eq!(
        snippet, blocks,
        "README's snippet and src/lib.rs's doctest differ"
    );
}
