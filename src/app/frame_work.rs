//! The work a frame does itself, where there is no thread for it (the browser) or the
//! runs must be the same every time (the tests).

/// How long a frame in the browser works before it paints [ms].
pub const FRAME_WORK_MS: f64 = 30.0;

/// An engine run inside the frames: in the browser as many slices a frame as fit in
/// [`FRAME_WORK_MS`] (a gain map's cells, trials), elsewhere (the tests) one slice a
/// frame, so that every run is the same.
pub fn inline_runner<E: crate::experiments::runner::Engine>(
    engine: E,
) -> crate::experiments::runner::Runner<E> {
    #[cfg(target_arch = "wasm32")]
    {
        crate::experiments::runner::Runner::inline_timed(
            engine,
            FRAME_WORK_MS,
            crate::app::page::now_ms,
        )
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        crate::experiments::runner::Runner::inline(engine, 1)
    }
}
