//! Opening and saving scene files: natively a small file dialog of our own (it works under any
//! desktop, Xvfb included, and needs no extra system library), in the browser an upload and a
//! download.
//!
//! Whatever is read is only offered to the app as text: the app validates it and never
//! replaces the current scene with a broken one.

/// Largest scene file read (bytes): a file cannot make the app allocate without bound.
pub const MAX_SCENE_FILE_BYTES: u64 = 4 * 1024 * 1024;

/// What a file operation produced this frame.
#[derive(Clone, Debug, PartialEq)]
pub enum FileEvent {
    /// A file's text, to import.
    Opened {
        /// File name, for messages.
        name: String,
        /// Its contents.
        text: String,
    },
    /// A file was written.
    Saved(String),
    /// It failed; why.
    Failed(String),
}

pub use imp::Files;

/// A file name for a scene called `name`: its letters and digits, lower case, dashes between.
pub fn file_stem(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    let stem = stem.trim_matches('-').to_owned();
    if stem.is_empty() {
        "scene".into()
    } else {
        stem
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::path::{Path, PathBuf};

    use eframe::egui;

    use super::{FileEvent, MAX_SCENE_FILE_BYTES};

    /// Whether the dialog opens or saves.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    enum Mode {
        Open,
        /// Saving, with the dialog's title.
        Save(&'static str),
    }

    /// The native file dialog.
    #[derive(Default)]
    pub struct Files {
        dialog: Option<(Mode, PathBuf, String)>,
        pending_save: Option<String>,
        events: Vec<FileEvent>,
    }

    impl Files {
        /// Shows the open dialog.
        pub fn open(&mut self) {
            self.dialog = Some((Mode::Open, start_dir(), String::new()));
        }

        /// Shows the save dialog titled `title` for `text`, proposing `file_name`.
        pub fn save(&mut self, title: &'static str, file_name: &str, text: String) {
            self.pending_save = Some(text);
            self.dialog = Some((Mode::Save(title), start_dir(), file_name.to_owned()));
        }

        /// Draws the dialog if open; returns what happened.
        pub fn ui(&mut self, ctx: &egui::Context) -> Vec<FileEvent> {
            let choice = self
                .dialog
                .as_mut()
                .map(|(mode, dir, name)| (*mode, dialog_ui(ctx, *mode, dir, name)));
            match choice {
                Some((mode, Choice::File(path))) => {
                    let event = self.finish(mode, &path);
                    self.events.push(event);
                    self.dialog = None;
                }
                Some((_, Choice::Cancel)) => self.dialog = None,
                Some((_, Choice::Nothing)) | None => {}
            }
            std::mem::take(&mut self.events)
        }

        /// Reads or writes the file the user chose.
        fn finish(&mut self, mode: Mode, path: &Path) -> FileEvent {
            match mode {
                Mode::Open => read(path),
                Mode::Save(_) => {
                    let text = self.pending_save.take().unwrap_or_default();
                    match std::fs::write(path, text) {
                        Ok(()) => FileEvent::Saved(path.display().to_string()),
                        Err(e) => {
                            FileEvent::Failed(format!("cannot write {}: {e}", path.display()))
                        }
                    }
                }
            }
        }
    }

    /// What the user did in the dialog this frame.
    enum Choice {
        /// Nothing that closes it.
        Nothing,
        /// Cancel.
        Cancel,
        /// Open or Save, on this file.
        File(PathBuf),
    }

    /// The dialog's window: the folder, its entries, the file name and the buttons.
    fn dialog_ui(ctx: &egui::Context, mode: Mode, dir: &mut PathBuf, name: &mut String) -> Choice {
        let title = match mode {
            Mode::Open => "Open scene",
            Mode::Save(title) => title,
        };
        let mut choice = Choice::Nothing;
        egui::Window::new(title)
            .collapsible(false)
            .default_width(460.0)
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("Up").clicked() {
                        if let Some(parent) = dir.parent() {
                            *dir = parent.to_path_buf();
                        }
                    }
                    ui.monospace(dir.display().to_string());
                });
                egui::ScrollArea::vertical()
                    .max_height(260.0)
                    .show(ui, |ui| entries_ui(ui, mode, dir, name));
                ui.horizontal(|ui| {
                    let label = ui.label("File name");
                    ui.text_edit_singleline(name).labelled_by(label.id);
                });
                choice = buttons_ui(ui, mode, dir, name);
            });
        choice
    }

    /// The folder's entries: a click on a folder opens it, on a file picks its name.
    fn entries_ui(ui: &mut egui::Ui, mode: Mode, dir: &mut PathBuf, name: &mut String) {
        // Scenes to open; to save, files of the kind being saved.
        let ext = match mode {
            Mode::Open => "json".to_owned(),
            Mode::Save(_) => Path::new(name.as_str())
                .extension()
                .map_or("json".to_owned(), |e| e.to_string_lossy().into_owned()),
        };
        match list(dir, &ext) {
            Ok(entries) => {
                for (path, is_dir) in entries {
                    let label = path
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default();
                    let text = if is_dir {
                        format!("{label}/")
                    } else {
                        label.clone()
                    };
                    if ui.selectable_label(false, text).clicked() {
                        if is_dir {
                            *dir = path;
                        } else {
                            *name = label;
                        }
                    }
                }
            }
            Err(e) => {
                ui.colored_label(egui::Color32::RED, e);
            }
        }
    }

    /// Open (or Save) and Cancel.
    fn buttons_ui(ui: &mut egui::Ui, mode: Mode, dir: &Path, name: &str) -> Choice {
        ui.horizontal(|ui| {
            let action = match mode {
                Mode::Open => "Open",
                Mode::Save(_) => "Save",
            };
            let chosen = ui
                .add_enabled(!name.is_empty(), egui::Button::new(action))
                .clicked();
            let cancel = ui.button("Cancel").clicked();
            if chosen {
                Choice::File(dir.join(name))
            } else if cancel {
                Choice::Cancel
            } else {
                Choice::Nothing
            }
        })
        .inner
    }

    fn start_dir() -> PathBuf {
        std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"))
    }

    /// Directories first, then the files ending in `.ext`, each sorted by name.
    fn list(dir: &Path, ext: &str) -> Result<Vec<(PathBuf, bool)>, String> {
        let mut entries: Vec<(PathBuf, bool)> = std::fs::read_dir(dir)
            .map_err(|e| format!("cannot list {}: {e}", dir.display()))?
            .filter_map(Result::ok)
            .map(|e| {
                let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
                (e.path(), is_dir)
            })
            .filter(|(p, is_dir)| *is_dir || p.extension().is_some_and(|x| x == ext))
            .filter(|(p, _)| {
                !p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'))
            })
            .collect();
        entries.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        Ok(entries)
    }

    /// Reads a scene file, refusing what is too large to be one.
    pub fn read(path: &Path) -> FileEvent {
        let name = path.display().to_string();
        match std::fs::metadata(path) {
            Ok(m) if m.len() > MAX_SCENE_FILE_BYTES => {
                return FileEvent::Failed(format!(
                    "{name} is {} bytes; scene files are at most {MAX_SCENE_FILE_BYTES}",
                    m.len()
                ))
            }
            Err(e) => return FileEvent::Failed(format!("cannot read {name}: {e}")),
            Ok(_) => {}
        }
        match std::fs::read_to_string(path) {
            Ok(text) => FileEvent::Opened { name, text },
            Err(e) => FileEvent::Failed(format!("cannot read {name}: {e}")),
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::cell::RefCell;
    use std::rc::Rc;

    use eframe::egui;
    use wasm_bindgen::prelude::*;

    use super::{FileEvent, MAX_SCENE_FILE_BYTES};

    /// Upload and download in the browser.
    #[derive(Default)]
    pub struct Files {
        inbox: Rc<RefCell<Vec<FileEvent>>>,
    }

    impl Files {
        /// Asks the browser for a file to upload.
        pub fn open(&mut self) {
            if let Err(e) = self.try_open() {
                self.inbox.borrow_mut().push(FileEvent::Failed(e));
            }
        }

        fn try_open(&mut self) -> Result<(), String> {
            let document = web_sys::window()
                .and_then(|w| w.document())
                .ok_or("no document")?;
            let input: web_sys::HtmlInputElement = document
                .create_element("input")
                .map_err(|e| format!("{e:?}"))?
                .dyn_into()
                .map_err(|_| "not an input element")?;
            input.set_type("file");
            input.set_accept(".json,application/json");
            let inbox = self.inbox.clone();
            let input_c = input.clone();
            let on_change = Closure::once(move || {
                let Some(file) = input_c.files().and_then(|f| f.get(0)) else {
                    return;
                };
                let name = file.name();
                if file.size() > MAX_SCENE_FILE_BYTES as f64 {
                    inbox.borrow_mut().push(FileEvent::Failed(format!(
                        "{name} is {} bytes; scene files are at most {MAX_SCENE_FILE_BYTES}",
                        file.size()
                    )));
                    return;
                }
                let inbox = inbox.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let event = match wasm_bindgen_futures::JsFuture::from(file.text()).await {
                        Ok(text) => FileEvent::Opened {
                            name,
                            text: text.as_string().unwrap_or_default(),
                        },
                        Err(e) => FileEvent::Failed(format!("cannot read {name}: {e:?}")),
                    };
                    inbox.borrow_mut().push(event);
                });
            });
            input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
            on_change.forget();
            input.click();
            Ok(())
        }

        /// Downloads `text` as `file_name` (the browser has its own dialog, so `title` is
        /// not shown).
        pub fn save(&mut self, _title: &'static str, file_name: &str, text: String) {
            let event = match download(file_name, &text) {
                Ok(()) => FileEvent::Saved(file_name.to_owned()),
                Err(e) => FileEvent::Failed(e),
            };
            self.inbox.borrow_mut().push(event);
        }

        /// What happened since the last frame.
        pub fn ui(&mut self, ctx: &egui::Context) -> Vec<FileEvent> {
            let events = std::mem::take(&mut *self.inbox.borrow_mut());
            if !events.is_empty() {
                ctx.request_repaint();
            }
            events
        }
    }

    fn download(file_name: &str, text: &str) -> Result<(), String> {
        let err = |e: JsValue| format!("download failed: {e:?}");
        let document = web_sys::window()
            .and_then(|w| w.document())
            .ok_or("no document")?;
        let parts = js_sys::Array::of1(&JsValue::from_str(text));
        let options = web_sys::BlobPropertyBag::new();
        options.set_type(if file_name.ends_with(".csv") {
            "text/csv"
        } else {
            "application/json"
        });
        let blob =
            web_sys::Blob::new_with_str_sequence_and_options(&parts, &options).map_err(err)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(err)?;
        let anchor: web_sys::HtmlAnchorElement = document
            .create_element("a")
            .map_err(err)?
            .dyn_into()
            .map_err(|_| "not an anchor")?;
        anchor.set_href(&url);
        anchor.set_download(file_name);
        anchor.click();
        web_sys::Url::revoke_object_url(&url).map_err(err)?;
        Ok(())
    }
}
