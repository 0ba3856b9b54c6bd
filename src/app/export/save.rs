//! Where an exported file goes: natively into a directory (checked before the work, the
//! file written atomically through [`crate::output`]); in the browser it is downloaded
//! (a Blob and an anchor with `download`; nothing leaves the page).

/// The option name in the one-line errors of [`crate::output`].
#[cfg(not(target_arch = "wasm32"))]
const OPTION: &str = "Export";

/// The extension of a file name, lower case.
fn extension(file: &str) -> String {
    file.rsplit_once('.')
        .map(|(_, e)| e.to_ascii_lowercase())
        .unwrap_or_default()
}

/// The MIME type of an export (what a browser download is labelled with).
#[cfg(any(target_arch = "wasm32", test))]
pub fn mime(file: &str) -> &'static str {
    match extension(file).as_str() {
        "png" => "image/png",
        "svg" => "image/svg+xml",
        "gif" => "image/gif",
        "csv" => "text/csv",
        "toml" => "application/toml",
        _ => "application/octet-stream",
    }
}

/// Where files go: a directory natively, the browser's downloads on the web.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Destination {
    /// Native: the directory written into (shown and edited in the menu).
    pub dir: String,
}

impl Default for Destination {
    /// The current directory.
    fn default() -> Self {
        Self { dir: ".".into() }
    }
}

impl Destination {
    /// Natively: the path `file` would be written to.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn path(&self, file: &str) -> std::path::PathBuf {
        let dir = if self.dir.trim().is_empty() {
            "."
        } else {
            self.dir.trim()
        };
        std::path::Path::new(dir).join(file)
    }

    /// Checks, before any work, that `file` can be written (natively: the directory
    /// exists and takes new files, the extension fits).
    pub fn check(&self, file: &str) -> Result<(), String> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            crate::output::check_file(OPTION, &self.path(file), &[&extension(file)])
                .map_err(|e| e.to_string())
        }
        #[cfg(target_arch = "wasm32")]
        {
            let _ = file;
            Ok(())
        }
    }

    /// Writes (natively) or downloads (web) `bytes` as `file`; the note says where.
    pub fn save(&self, file: &str, bytes: &[u8]) -> Result<String, String> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let path = self.path(file);
            crate::output::check_file(OPTION, &path, &[&extension(file)])
                .map_err(|e| e.to_string())?;
            crate::output::write_file(OPTION, &path, |w| w.write_all(bytes))
                .map_err(|e| e.to_string())?;
            Ok(format!("wrote {}", path.display()))
        }
        #[cfg(target_arch = "wasm32")]
        {
            download(file, mime(file), bytes)?;
            Ok(format!("downloaded {file}"))
        }
    }
}

/// Hands `bytes` to the browser as a download named `file`.
#[cfg(target_arch = "wasm32")]
fn download(file: &str, mime: &str, bytes: &[u8]) -> Result<(), String> {
    use wasm_bindgen::JsCast;
    use wasm_bindgen::closure::Closure;
    let js = |e: wasm_bindgen::JsValue| format!("the browser refused the download: {e:?}");
    let window = web_sys::window().ok_or("no browser window")?;
    let document = window.document().ok_or("no document")?;
    let parts = js_sys::Array::new();
    parts.push(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options).map_err(js)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
    let anchor: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(js)?
        .dyn_into()
        .map_err(|_| "not an anchor element".to_string())?;
    anchor.set_href(&url);
    anchor.set_download(file);
    let body = document.body().ok_or("the page has no body")?;
    body.append_child(&anchor).map_err(js)?;
    anchor.click();
    // The URL and the anchor go once the browser has taken the file.
    let cleanup = Closure::once_into_js(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
        anchor.remove();
    });
    window
        .set_timeout_with_callback_and_timeout_and_arguments_0(cleanup.unchecked_ref(), 10_000)
        .map_err(js)?;
    Ok(())
}

/// Writes settings as preset TOML, atomically (`crate::output`: a temporary file beside
/// it, renamed). Natively only: in the browser the Export menu's "Settings TOML"
/// downloads the same text.
#[cfg(not(target_arch = "wasm32"))]
pub fn save_preset(settings: &crate::sim::Settings, path: &std::path::Path) -> Result<(), String> {
    let text = crate::sim::task::presets::to_toml(settings).map_err(|e| e.to_string())?;
    crate::output::write_text("Save as preset", path, &text).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_type_follows_the_extension() {
        assert_eq!(mime("a.PNG"), "image/png");
        assert_eq!(mime("fig6.svg"), "image/svg+xml");
        assert_eq!(mime("x"), "application/octet-stream");
    }

    #[test]
    fn a_missing_directory_is_refused_before_the_work_in_one_line() {
        let d = Destination {
            dir: "/no/such/dir".into(),
        };
        let e = d.check("a.csv").unwrap_err();
        assert!(e.contains("does not exist") && !e.contains('\n'), "{e}");
        let tmp = tempfile::tempdir().unwrap();
        let d = Destination {
            dir: tmp.path().display().to_string(),
        };
        assert!(d.check("a.csv").is_ok());
        let note = d.save("a.csv", b"x\n").unwrap();
        assert!(note.starts_with("wrote "), "{note}");
        assert_eq!(std::fs::read(tmp.path().join("a.csv")).unwrap(), b"x\n");
    }
}
