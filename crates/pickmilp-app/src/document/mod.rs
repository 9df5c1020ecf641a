//! The user's work: the scene being edited, which box is which, moving them, adding and
//! removing them, the undo history, and the ways a scene comes in and goes out (files and
//! links).
//!
//! The app edits a working copy of the scene that may be invalid for a while (a size typed
//! negative, two boxes dragged into each other); the core's validator says so on every change
//! and the app keeps solving and drawing regions from the last valid scene. Nothing here
//! draws or solves: this layer stands on the core crate alone, so that every panel, the 3D
//! view and the web wrapper share one meaning of "the selected box" and "one undo step".

mod edit;
pub mod files;
mod history;
mod item;
pub mod share;

pub use edit::{add, delete, duplicate, NewItem};
pub use history::{History, MAX_UNDO_STEPS};
pub use item::Item;
