//! A curve file opened by the visitor: the text of a dropped file once read, and (in the
//! browser) the file chooser.

/// The text of a dropped file once read.
pub type DroppedText = std::sync::Arc<std::sync::Mutex<Option<Result<(String, String), String>>>>;

/// The browser's file chooser (a hidden `<input type="file" id="curve-file">`, removed
/// once a file is chosen): the chosen file's text arrives in `slot` in a later frame, as a
/// dropped file's does.
#[cfg(target_arch = "wasm32")]
pub fn choose_file(slot: DroppedText, ctx: egui::Context) -> Result<(), String> {
    use wasm_bindgen::JsCast;
    use wasm_bindgen::closure::Closure;
    let fail = |what: &str| format!("cannot open the file chooser: {what}");
    let doc = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| fail("no document"))?;
    let body = doc.body().ok_or_else(|| fail("no body"))?;
    if let Some(old) = doc.get_element_by_id("curve-file") {
        old.remove();
    }
    let input: web_sys::HtmlInputElement = doc
        .create_element("input")
        .ok()
        .and_then(|e| e.dyn_into().ok())
        .ok_or_else(|| fail("no input element"))?;
    input.set_type("file");
    input.set_accept(".svg,.json,.toml");
    input.set_id("curve-file");
    let _ = input.set_attribute("style", "display:none");
    body.append_child(&input)
        .map_err(|_| fail("the page refused it"))?;
    let chosen = input.clone();
    let on_change = Closure::once(move || {
        let file = chosen.files().and_then(|f| f.get(0));
        chosen.remove();
        let Some(file) = file else { return };
        let name = file.name();
        wasm_bindgen_futures::spawn_local(async move {
            let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
            if let Ok(mut s) = slot.lock() {
                *s = Some(match text {
                    Ok(t) => Ok((name, t.as_string().unwrap_or_default())),
                    Err(e) => Err(format!("cannot read the file {name}: {e:?}")),
                });
            }
            ctx.request_repaint();
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    // The input lives until a file is chosen (or the next chooser replaces it).
    on_change.forget();
    input.click();
    Ok(())
}
