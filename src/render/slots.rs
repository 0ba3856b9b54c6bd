//! Which slot of a renderer each canvas callback of a frame draws into (shared by the
//! 2-D canvas and the 3-D canvas).

/// Which slot each canvas callback of a frame draws into: the first `prepare` of a frame
/// starts again at slot 0 (the previous frame's `finish_prepare` asked for it), each
/// canvas of the frame takes the next one.
#[derive(Debug, Default)]
pub(crate) struct CanvasSlots {
    next: usize,
    reset_pending: bool,
}

impl CanvasSlots {
    /// The slot of the canvas being prepared.
    pub(crate) fn take(&mut self) -> usize {
        if self.reset_pending {
            self.next = 0;
            self.reset_pending = false;
        }
        self.next += 1;
        self.next - 1
    }

    /// The frame's canvases are all prepared: the next `take` starts a new frame.
    pub(crate) fn end_frame(&mut self) {
        self.reset_pending = true;
    }
}
