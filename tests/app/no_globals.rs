//! No process-wide mutable state on the app side (`src/app`, `src/ui`, `src/view`): what a
//! view keeps between frames is a field of its struct (see `JobModeView`), so two apps in
//! one process (the tests run many in parallel) never share a slider. The check parses
//! every file with `syn` and refuses a `static mut`, a `static` of a type that can change
//! behind a shared reference (atomics, locks, cells, lazily set values) and
//! `thread_local!`. Its own tests show it refusing each.

use std::path::Path;

use syn::visit::{self, Visit};

/// The app side's folders under `src/`.
const APP_SIDE: &[&str] = &["app", "ui", "view"];

/// Type names that make a `static` mutable behind a shared reference.
const INTERIOR: &[&str] = &[
    "AtomicBool",
    "AtomicU8",
    "AtomicU16",
    "AtomicU32",
    "AtomicU64",
    "AtomicUsize",
    "AtomicI8",
    "AtomicI16",
    "AtomicI32",
    "AtomicI64",
    "AtomicIsize",
    "AtomicPtr",
    "Mutex",
    "RwLock",
    "Cell",
    "RefCell",
    "OnceCell",
    "OnceLock",
    "LazyCell",
    "LazyLock",
    "Lazy",
];

#[derive(Default)]
struct Finder {
    found: Vec<String>,
}

impl Finder {
    fn at(&mut self, span: proc_macro2::Span, what: &str) {
        let line = span.start().line;
        self.found.push(format!("line {line}: {what}"));
    }
}

/// Whether `ty` names one of [`INTERIOR`] anywhere (e.g. `Mutex<Vec<u8>>`).
fn interior(ty: &syn::Type) -> Option<String> {
    #[derive(Default)]
    struct Names(Option<String>);
    impl<'a> Visit<'a> for Names {
        fn visit_path_segment(&mut self, s: &'a syn::PathSegment) {
            let name = s.ident.to_string();
            if INTERIOR.contains(&name.as_str()) {
                self.0.get_or_insert(name);
            }
            visit::visit_path_segment(self, s);
        }
    }
    let mut n = Names::default();
    n.visit_type(ty);
    n.0
}

impl<'a> Visit<'a> for Finder {
    fn visit_item_static(&mut self, s: &'a syn::ItemStatic) {
        if matches!(s.mutability, syn::StaticMutability::Mut(_)) {
            self.at(s.ident.span(), &format!("`static mut {}`", s.ident));
        } else if let Some(t) = interior(&s.ty) {
            self.at(s.ident.span(), &format!("`static {}` of a {t}", s.ident));
        }
        visit::visit_item_static(self, s);
    }

    fn visit_macro(&mut self, m: &'a syn::Macro) {
        if m.path.is_ident("thread_local") {
            let span = m.path.segments[0].ident.span();
            self.at(span, "`thread_local!`");
        }
        visit::visit_macro(self, m);
    }
}

/// What in the source `text` is process-wide mutable state.
fn globals(text: &str) -> Result<Vec<String>, syn::Error> {
    let file = syn::parse_file(text)?;
    let mut f = Finder::default();
    f.visit_file(&file);
    Ok(f.found)
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn the_app_side_keeps_no_process_wide_mutable_state() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    for dir in APP_SIDE {
        rust_files(&src.join(dir), &mut files);
    }
    // `app.rs` beside its folder.
    files.push(src.join("app.rs"));
    assert!(files.len() > 40, "{} files: the wrong folder?", files.len());
    let mut found = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let name = f.strip_prefix(&src).unwrap().display().to_string();
        match globals(&text) {
            Ok(g) => found.extend(g.into_iter().map(|g| format!("src/{name}, {g}"))),
            Err(e) => found.push(format!("src/{name} does not parse: {e}")),
        }
    }
    assert!(
        found.is_empty(),
        "process-wide mutable state on the app side (keep it in the view's struct):\n{}",
        found.join("\n")
    );
}

#[test]
fn the_check_refuses_each_kind_of_global() {
    let cases = [
        (
            "static SHOWN: AtomicUsize = AtomicUsize::new(0);",
            "`static SHOWN` of a AtomicUsize",
        ),
        ("static mut N: usize = 0;", "`static mut N`"),
        (
            "static M: std::sync::Mutex<Vec<u8>> = std::sync::Mutex::new(Vec::new());",
            "`static M` of a Mutex",
        ),
        (
            "fn f() { static L: OnceLock<u8> = OnceLock::new(); }",
            "`static L` of a OnceLock",
        ),
        (
            "thread_local! { static S: RefCell<u8> = RefCell::new(0); }",
            "`thread_local!`",
        ),
    ];
    for (text, what) in cases {
        let found = globals(text).unwrap();
        assert_eq!(found, vec![format!("line 1: {what}")], "{text}");
    }
    // Constants and immutable statics are fine.
    let fine = "const A: usize = 1; static NAMES: &[&str] = &[\"a\"]; \
                fn g() -> std::cell::Cell<u8> { std::cell::Cell::new(0) }";
    assert!(globals(fine).unwrap().is_empty());
}
