//! Undo and redo: whole-document snapshots (documents are small; images are shared between
//! snapshots), capped in steps and in memory so a long session of long takes cannot exhaust it.

use super::document::Document;

/// The most undo steps kept.
pub const MAX_STEPS: usize = 500;
/// About the most memory the undo stack may hold (bytes); the oldest steps go first.
pub const MAX_BYTES: usize = 64 << 20;

#[derive(Debug, Clone, Default)]
pub struct History {
    undo: Vec<Document>,
    redo: Vec<Document>,
    undo_bytes: usize,
}

impl History {
    /// Records the document as it was before an edit; the redo steps are gone.
    pub fn push(&mut self, before: Document) {
        self.undo_bytes += before.approx_bytes();
        self.undo.push(before);
        self.redo.clear();
        self.trim();
    }

    /// The previous document, given the current one (which becomes redoable).
    pub fn undo(&mut self, current: Document) -> Option<Document> {
        let previous = self.undo.pop()?;
        self.undo_bytes = self.undo_bytes.saturating_sub(previous.approx_bytes());
        self.redo.push(current);
        Some(previous)
    }

    /// The next document, given the current one (which becomes undoable again).
    pub fn redo(&mut self, current: Document) -> Option<Document> {
        let next = self.redo.pop()?;
        self.undo_bytes += current.approx_bytes();
        self.undo.push(current);
        self.trim();
        Some(next)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    pub fn depth(&self) -> usize {
        self.undo.len()
    }

    pub fn clear(&mut self) {
        *self = History::default();
    }

    fn trim(&mut self) {
        while self.undo.len() > MAX_STEPS || (self.undo.len() > 1 && self.undo_bytes > MAX_BYTES) {
            let old = self.undo.remove(0);
            self.undo_bytes = self.undo_bytes.saturating_sub(old.approx_bytes());
        }
    }
}
