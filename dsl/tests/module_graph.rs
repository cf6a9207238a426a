//! The import graph between the top-level modules of the crate (each file or folder directly
//! under `src/`), read from the sources: module `A` imports `B` when code in `A` names
//! `crate::B`, `::mcmotion::B` (the crate's own name) or, from where `super` is the crate
//! root, `super::B` (`use` groups included; comments and string literals are skipped).
//! The test prints every arrow and fails on an import circle (a strongly connected component
//! of more than one module), naming the files behind each arrow of the circle.
//!
//! `cargo test -p mcmotion --test module_graph -- --nocapture` prints the graph; set
//! `MODULE_GRAPH_SRC=path/to/src` to read another tree (for instance an older checkout).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// `from -> to -> files behind the arrow`.
type Graph = BTreeMap<String, BTreeMap<String, BTreeSet<String>>>;

/// Tokens of Rust code: identifiers, `::` and single punctuation characters; comments,
/// string, byte-string and character literals are dropped, lifetimes become punctuation.
fn tokens(src: &str) -> Vec<String> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    while i < c.len() {
        let ch = c[i];
        if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = skip_string(&c, i + 1);
        } else if (ch == 'r' || ch == 'b') && raw_string_start(&c, i).is_some() {
            let (hashes, open) = raw_string_start(&c, i).unwrap();
            i = open + 1;
            while i < c.len() && !(c[i] == '"' && (1..=hashes).all(|k| at(i + k) == '#')) {
                i += 1;
            }
            i += 1 + hashes;
        } else if ch == 'b' && at(i + 1) == '"' {
            i = skip_string(&c, i + 2);
        } else if ch == '\'' {
            if at(i + 1) == '\\' {
                i += 2;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if at(i + 2) == '\'' {
                i += 3;
            } else {
                i += 1; // a lifetime
            }
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            let word: String = c[start..i].iter().collect();
            if word == "r" && at(i) == '#' {
                i += 1; // a raw identifier: the next word stands for itself
            } else {
                out.push(word);
            }
        } else if ch == ':' && at(i + 1) == ':' {
            out.push("::".into());
            i += 2;
        } else {
            if !ch.is_whitespace() {
                out.push(ch.to_string());
            }
            i += 1;
        }
    }
    out
}

/// The index after the string literal whose content starts at `i`.
fn skip_string(c: &[char], mut i: usize) -> usize {
    while i < c.len() && c[i] != '"' {
        i += if c[i] == '\\' { 2 } else { 1 };
    }
    i + 1
}

/// `(number of #, index of the opening quote)` when a raw string starts at `i`.
fn raw_string_start(c: &[char], i: usize) -> Option<(usize, usize)> {
    let mut j = i + usize::from(c[i] == 'b');
    if c.get(j) != Some(&'r') || (i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_')) {
        return None;
    }
    j += 1;
    let hashes = c[j..].iter().take_while(|&&h| h == '#').count();
    (c.get(j + hashes) == Some(&'"')).then_some((hashes, j + hashes))
}

/// The first names of the paths that start at token `i` (`X` or each item of `{X, Y::z}`).
fn path_heads(t: &[String], i: usize) -> Vec<String> {
    match t.get(i).map(String::as_str) {
        Some("{") => {
            let mut heads = Vec::new();
            let mut depth = 0;
            let mut item_start = true;
            for tok in &t[i..] {
                match tok.as_str() {
                    "{" => {
                        depth += 1;
                        item_start = depth == 1;
                        continue;
                    }
                    "}" => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    "," if depth == 1 => {
                        item_start = true;
                        continue;
                    }
                    word if item_start && depth == 1 => heads.push(word.to_string()),
                    _ => {}
                }
                item_start = false;
            }
            heads
        }
        Some(word) => vec![word.to_string()],
        None => vec![],
    }
}

/// The top-level modules named by the code of a file `depth` modules below the crate root.
fn imports(src: &str, depth: usize, crate_name: &str) -> BTreeSet<String> {
    let t = tokens(src);
    let mut out = BTreeSet::new();
    let mut braces = 0usize;
    // Brace depths at which inline `mod name { .. }` blocks opened.
    let mut inline_mods: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < t.len() {
        let tok = t[i].as_str();
        let next = t.get(i + 1).map(String::as_str);
        match tok {
            "{" => braces += 1,
            "}" => {
                braces -= 1;
                if inline_mods.last() == Some(&braces) {
                    inline_mods.pop();
                }
            }
            "mod" if t.get(i + 2).map(String::as_str) == Some("{") => {
                inline_mods.push(braces);
                braces += 1;
                i += 3;
                continue;
            }
            _ => {}
        }
        // Not the continuation of another path (`a::crate_name`), `::crate_name` is.
        let leading_path =
            i == 0 || t[i - 1] != "::" || (i >= 2 && !(is_word(&t[i - 2]) || t[i - 2] == ">"));
        if leading_path && (tok == "crate" || tok == crate_name) && next == Some("::") {
            out.extend(path_heads(&t, i + 2));
        } else if leading_path && tok == "super" {
            let mut steps = 0;
            let mut j = i;
            while t.get(j).map(String::as_str) == Some("super")
                && t.get(j + 1).map(String::as_str) == Some("::")
            {
                steps += 1;
                j += 2;
            }
            if steps > 0 && steps == depth + inline_mods.len() {
                out.extend(path_heads(&t, j));
            }
            i = j.max(i + 1);
            continue;
        }
        i += 1;
    }
    out
}

fn is_word(tok: &str) -> bool {
    tok.chars().all(|c| c.is_alphanumeric() || c == '_')
}

/// Every `.rs` file below `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            out.extend(rust_files(&p));
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
    out
}

/// The import graph of the crate whose sources are in `src`.
fn graph(src: &Path, crate_name: &str) -> Graph {
    let mut modules = BTreeSet::new();
    for e in fs::read_dir(src).unwrap() {
        let p = e.unwrap().path();
        let stem = p.file_stem().unwrap().to_string_lossy().to_string();
        if p.is_dir() || (p.extension().is_some_and(|x| x == "rs") && stem != "lib") {
            modules.insert(stem);
        }
    }
    let mut g = Graph::new();
    for file in rust_files(src) {
        let rel = file.strip_prefix(src).unwrap();
        let parts: Vec<String> = rel
            .iter()
            .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
            .collect();
        if parts.len() == 1 && parts[0] == "lib" {
            continue;
        }
        let depth = parts.len() - usize::from(parts.last().unwrap() == "mod");
        let from = parts[0].clone();
        let arrows = g.entry(from.clone()).or_default();
        for to in imports(&fs::read_to_string(&file).unwrap(), depth, crate_name) {
            if to != from && modules.contains(&to) {
                let files = arrows.entry(to).or_default();
                files.insert(rel.to_string_lossy().to_string());
            }
        }
    }
    for m in modules {
        g.entry(m).or_default();
    }
    g
}

/// Strongly connected components with more than one module.
fn circles(g: &Graph) -> Vec<Vec<String>> {
    let names: Vec<&String> = g.keys().collect();
    let n = names.len();
    let index = |m: &String| names.iter().position(|x| *x == m).unwrap();
    let mut reach = vec![vec![false; n]; n];
    for (from, arrows) in g {
        for to in arrows.keys() {
            reach[index(from)][index(to)] = true;
        }
    }
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                reach[i][j] |= reach[i][k] && reach[k][j];
            }
        }
    }
    let mut seen = vec![false; n];
    let mut out = Vec::new();
    for i in 0..n {
        if seen[i] {
            continue;
        }
        let scc: Vec<usize> = (0..n)
            .filter(|&j| j == i || (reach[i][j] && reach[j][i]))
            .collect();
        for &j in &scc {
            seen[j] = true;
        }
        if scc.len() > 1 {
            out.push(scc.iter().map(|&j| names[j].clone()).collect());
        }
    }
    out
}

#[test]
fn top_level_modules_import_each_other_without_circles() {
    let src = std::env::var_os("MODULE_GRAPH_SRC")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let g = graph(&src, &env!("CARGO_PKG_NAME").replace('-', "_"));
    println!(
        "imports between the top-level modules of {}:",
        src.display()
    );
    for (from, arrows) in &g {
        let to: Vec<&str> = arrows.keys().map(String::as_str).collect();
        println!("  {from} -> {}", to.join(", "));
    }
    let found = circles(&g);
    for c in &found {
        println!("circle: {}", c.join(", "));
        for from in c {
            for (to, files) in &g[from] {
                if c.contains(to) {
                    let files: Vec<&str> = files.iter().map(String::as_str).collect();
                    println!("  {from} -> {to} in {}", files.join(", "));
                }
            }
        }
    }
    if found.is_empty() {
        println!("no circle");
    }
    assert!(found.is_empty(), "import circles: {found:?}");
}

/// The custom-constraint trait and its context (`custom/`) sit below the problem statement,
/// which holds custom constraints: they must not reach back into the crate.
#[test]
fn custom_constraints_depend_on_core_only() {
    let custom = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/custom");
    for file in rust_files(&custom) {
        let depth = if file.ends_with("mod.rs") { 1 } else { 2 };
        let names = imports(&fs::read_to_string(&file).unwrap(), depth, "mcmotion");
        // `crate::core` is `mcmotion-core`; anything else of the crate is not allowed.
        let others: Vec<&String> = names.iter().filter(|n| *n != "core").collect();
        assert!(others.is_empty(), "{} imports {others:?}", file.display());
    }
}

#[test]
fn the_reader_sees_groups_super_and_skips_comments_and_strings() {
    let src = r##"
        // use crate::commented;
        /* crate::block /* nested */ crate::block2 */
        use crate::{alpha::x, beta, gamma::{y, z}};
        use super::delta;
        fn f<'a>(s: &'a str) -> char { let _ = "crate::in_string"; let _ = r#"crate::raw"#; 'x' }
        mod inner { use super::not_top; use super::super::epsilon; }
        #[::mcmotion::zeta]
        fn g() { other::crate_like::eta(); }
    "##;
    let got: Vec<String> = imports(src, 1, "mcmotion").into_iter().collect();
    assert_eq!(got, ["alpha", "beta", "delta", "epsilon", "gamma", "zeta"]);
    // Two levels down, `super::` stays inside the module.
    assert!(imports("use super::x;", 2, "mcmotion").is_empty());
}
