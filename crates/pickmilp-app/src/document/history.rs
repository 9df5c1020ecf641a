//! Undo and redo of the scene.
//!
//! Whole scenes are kept (they are small), and an edit is committed only when it has settled,
//! so that a drag, which changes the scene every frame, is one undo step.

use pickmilp::Scene;

/// Most undo steps kept: the history is bounded, whatever the user does.
pub const MAX_UNDO_STEPS: usize = 200;

/// Undo and redo, as snapshots of whole scenes (they are small).
///
/// Edits are committed when they settle (no drag in progress), so one drag is one undo step.
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<Scene>,
    redo: Vec<Scene>,
    committed: Option<Scene>,
}

impl History {
    /// Records `scene` if it differs from the last committed one and the edit has settled.
    pub fn observe(&mut self, scene: &Scene, settled: bool) {
        if !settled {
            return;
        }
        match &self.committed {
            Some(c) if c == scene => {}
            Some(c) => {
                self.undo.push(c.clone());
                if self.undo.len() > MAX_UNDO_STEPS {
                    self.undo.remove(0);
                }
                self.redo.clear();
                self.committed = Some(scene.clone());
            }
            None => self.committed = Some(scene.clone()),
        }
    }

    /// Whether there is something to undo.
    pub fn can_undo(&self, scene: &Scene) -> bool {
        !self.undo.is_empty() || self.committed.as_ref().is_some_and(|c| c != scene)
    }

    /// Whether there is something to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Steps back one edit.
    pub fn undo(&mut self, scene: &mut Scene) {
        self.observe(scene, true);
        if let Some(previous) = self.undo.pop() {
            self.redo.push(std::mem::replace(scene, previous.clone()));
            self.committed = Some(previous);
        }
    }

    /// Steps forward one undone edit.
    pub fn redo(&mut self, scene: &mut Scene) {
        if let Some(next) = self.redo.pop() {
            self.undo.push(std::mem::replace(scene, next.clone()));
            self.committed = Some(next);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        pickmilp::scene::presets::default_scene()
    }

    #[test]
    fn undo_and_redo_walk_the_edits() {
        let mut s = scene();
        let original = s.clone();
        let mut history = History::default();
        history.observe(&s, true);
        s.deliveries[0].start.x += 0.01;
        history.observe(&s, false); // mid-drag: not committed
        s.deliveries[0].start.x += 0.01;
        history.observe(&s, true);
        let moved = s.clone();
        history.undo(&mut s);
        assert_eq!(s, original, "one drag is one undo step");
        history.redo(&mut s);
        assert_eq!(s, moved);
        assert!(!history.can_redo());
    }
}
