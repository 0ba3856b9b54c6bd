//! Every string the app can show is drawable by its fonts: each string literal of the
//! code behind the app's labels, notes, tooltips, status texts and error messages
//! (everything in `src/` but the command line, the SVG figures, the page's own messages
//! and the modes' command-line reports; tests and doc comments left out, the messages of
//! `#[error(…)]` included) is looked up glyph by glyph in the fonts the app installs, as
//! egui draws them (an undrawable character would show as a box).

use std::path::{Path, PathBuf};
use std::str::FromStr;

use proc_macro2::{Delimiter, TokenStream, TokenTree};

/// Files and folders under `src/` whose strings the app never shows.
const NOT_SHOWN: &[&str] = &["cli", "figures", "main.rs", "web.rs", "test_support.rs"];
/// Functions whose strings only the command line prints: a mode's report (its summary
/// table and JSON; the app draws a summary of its own) and its CLI files.
const CLI_ONLY_FNS: &[&str] = &["report", "cli_files", "summary_table"];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let p = entry.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if NOT_SHOWN.contains(&name.as_str()) || name == "tests.rs" {
            continue;
        }
        if p.is_dir() {
            rust_files(&p, out);
        } else if name.ends_with(".rs") {
            out.push(p);
        }
    }
}

/// The string literals of `tokens` (with their line), leaving out doc comments and the
/// items under `#[cfg(test)]` or `#[test]`.
fn strings(tokens: TokenStream, out: &mut Vec<(usize, String)>) {
    let mut skip_next_item = false;
    let mut after_fn = false;
    let mut iter = tokens.into_iter().peekable();
    while let Some(t) = iter.next() {
        if let TokenTree::Ident(id) = &t {
            if after_fn && CLI_ONLY_FNS.contains(&id.to_string().as_str()) {
                skip_next_item = true;
            }
            after_fn = *id == "fn";
            continue;
        }
        after_fn = false;
        match t {
            TokenTree::Punct(p) if p.as_char() == '#' => {
                // An attribute: `#[doc = "…"]`, `#![doc = "…"]`, `#[cfg(test)]`, `#[test]`, …
                if matches!(iter.peek(), Some(TokenTree::Punct(p)) if p.as_char() == '!') {
                    iter.next();
                }
                if let Some(TokenTree::Group(g)) = iter.peek()
                    && g.delimiter() == Delimiter::Bracket
                {
                    let text = g.stream().to_string().replace(' ', "");
                    if text == "cfg(test)" || text == "test" {
                        skip_next_item = true;
                    }
                    if text.starts_with("error(") {
                        // The message of an error, shown in the app's notes.
                        strings(g.stream(), out);
                    }
                    iter.next();
                }
            }
            TokenTree::Group(g) => {
                if skip_next_item && g.delimiter() == Delimiter::Brace {
                    skip_next_item = false;
                } else {
                    strings(g.stream(), out);
                }
            }
            TokenTree::Literal(l) => {
                if let Ok(s) = syn::parse_str::<syn::LitStr>(&l.to_string()) {
                    out.push((l.span().start().line, s.value()));
                }
            }
            TokenTree::Punct(p) if p.as_char() == ';' => skip_next_item = false,
            _ => {}
        }
    }
}

/// Every (file, line, string, characters the app's fonts cannot draw) under `src`.
fn undrawable(src: &Path, ctx: &egui::Context) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files.sort();
    let font = egui::FontId::proportional(14.0);
    let mut out = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let tokens = TokenStream::from_str(&text).unwrap_or_else(|e| panic!("{f:?}: {e}"));
        let mut found = Vec::new();
        strings(tokens, &mut found);
        for (line, s) in found {
            let missing: String = s
                .chars()
                .filter(|c| !c.is_control())
                .filter(|&c| !ctx.fonts_mut(|fonts| fonts.has_glyph(&font, c)))
                .collect();
            if !missing.is_empty() {
                let rel = f.strip_prefix(src.parent().unwrap()).unwrap_or(f);
                out.push(format!("{}:{line}: {missing:?} in {s:?}", rel.display()));
            }
        }
    }
    out
}

/// The fonts the app draws with, loaded (egui installs them in its first frame).
fn app_fonts() -> egui::Context {
    let ctx = egui::Context::default();
    let mut output = ctx.run_ui(egui::RawInput::default(), |_| {});
    output.textures_delta.clear();
    ctx
}

#[test]
fn every_string_the_app_shows_is_drawable_by_its_fonts() {
    let ctx = app_fonts();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let bad = undrawable(&src, &ctx);
    assert!(
        bad.is_empty(),
        "{} strings with characters the app's fonts cannot draw:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn the_check_finds_an_undrawable_character_and_skips_tests_and_docs() {
    let ctx = app_fonts();
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("src");
    std::fs::create_dir_all(&src).unwrap();
    std::fs::write(
        src.join("a.rs"),
        "/// A doc comment with ← is not shown.\n\
         pub fn f() -> &'static str {\n    \"step with Shift + ← / →\"\n}\n\
         #[cfg(test)]\nmod tests {\n    const X: &str = \"→ in a test\";\n}\n\
         pub const OK: &str = \"κ, ζ0, Φ, µm, ≤ 1 %\";\n\
         fn report() -> String {\n    \"‖q − q_d‖ in the CLI's table\".into()\n}\n\
         #[derive(thiserror::Error)]\n#[error(\"x ← y\")]\npub struct E;\n",
    )
    .unwrap();
    let bad = undrawable(&src, &ctx);
    assert_eq!(bad.len(), 2, "{bad:?}");
    assert!(bad[0].starts_with("src/a.rs:3: \"←→\""), "{bad:?}");
    assert!(bad[1].starts_with("src/a.rs:14: \"←\""), "{bad:?}");
}
