//! "Record GIF" of Learning: the recording of [`crate::view::record`], natively on a
//! thread of its own (its own offscreen device; the UI reads the progress and may
//! cancel), on the web one frame per app frame on the app's device (the readback awaited
//! across frames).

#[cfg(not(target_arch = "wasm32"))]
use std::sync::Arc;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc;

#[cfg(target_arch = "wasm32")]
use crate::render::{PendingImage, Renderer};
use crate::sim::Settings;
use crate::view::record::{RecordSpec, Recording};

/// A recording in progress.
pub struct GifJob {
    /// The file it will be saved as.
    pub file: String,
    inner: Inner,
}

#[cfg(not(target_arch = "wasm32"))]
struct Inner {
    encoded: Arc<AtomicU64>,
    frames: Arc<AtomicU64>,
    cancel: Arc<AtomicBool>,
    done: mpsc::Receiver<Result<Vec<u8>, String>>,
}

#[cfg(target_arch = "wasm32")]
struct Inner {
    recording: Option<Recording>,
    pending: Option<PendingImage>,
    cancelled: bool,
}

/// What a poll of a [`GifJob`] found.
pub enum GifPoll {
    Running,
    Done(Result<Vec<u8>, String>),
}

impl GifJob {
    /// Starts recording `spec` of `settings`.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn start(settings: &Settings, spec: RecordSpec, file: String) -> Result<Self, String> {
        spec.check().map_err(|e| e.to_string())?;
        let encoded = Arc::new(AtomicU64::new(0));
        let frames = Arc::new(AtomicU64::new(0));
        let cancel = Arc::new(AtomicBool::new(false));
        let (tx, done) = mpsc::channel();
        let settings = settings.clone();
        let (e, f, c) = (
            Arc::clone(&encoded),
            Arc::clone(&frames),
            Arc::clone(&cancel),
        );
        std::thread::Builder::new()
            .name("bernstein-record".into())
            .spawn(move || {
                let result = record(&settings, spec, &e, &f, &c);
                let _ = tx.send(result);
            })
            .map_err(|e| format!("cannot start the recording: {e}"))?;
        Ok(Self {
            file,
            inner: Inner {
                encoded,
                frames,
                cancel,
                done,
            },
        })
    }

    /// Starts recording `spec` of `settings` (the frames are rendered in [`GifJob::poll`]).
    #[cfg(target_arch = "wasm32")]
    pub fn start(settings: &Settings, spec: RecordSpec, file: String) -> Result<Self, String> {
        let recording = Recording::new(settings, spec).map_err(|e| e.to_string())?;
        Ok(Self {
            file,
            inner: Inner {
                recording: Some(recording),
                pending: None,
                cancelled: false,
            },
        })
    }

    /// The fraction done, in [0, 1].
    pub fn progress(&self) -> f64 {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let total = self.inner.frames.load(Ordering::Relaxed);
            self.inner.encoded.load(Ordering::Relaxed) as f64 / total.max(1) as f64
        }
        #[cfg(target_arch = "wasm32")]
        {
            self.inner.recording.as_ref().map_or(1.0, |r| r.progress())
        }
    }

    /// Stops the recording; the next poll answers "cancelled".
    pub fn cancel(&mut self) {
        #[cfg(not(target_arch = "wasm32"))]
        self.inner.cancel.store(true, Ordering::Relaxed);
        #[cfg(target_arch = "wasm32")]
        {
            self.inner.cancelled = true;
        }
    }

    /// Natively: whether the thread has answered.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn poll(&mut self) -> GifPoll {
        match self.inner.done.try_recv() {
            Ok(r) => GifPoll::Done(r),
            Err(mpsc::TryRecvError::Empty) => GifPoll::Running,
            Err(mpsc::TryRecvError::Disconnected) => {
                GifPoll::Done(Err("the recording stopped unexpectedly".into()))
            }
        }
    }

    /// Web: one step — take the frame read back, if it has arrived, and start the next.
    #[cfg(target_arch = "wasm32")]
    pub fn poll(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        renderer: &mut Renderer,
    ) -> GifPoll {
        if self.inner.cancelled {
            return GifPoll::Done(Err("recording cancelled".into()));
        }
        let Some(rec) = self.inner.recording.as_mut() else {
            return GifPoll::Done(Err("the recording has ended".into()));
        };
        if let Some(p) = self.inner.pending.as_mut() {
            match p.poll() {
                None => return GifPoll::Running,
                Some(Err(e)) => return GifPoll::Done(Err(e.to_string())),
                Some(Ok(image)) => {
                    self.inner.pending = None;
                    if let Err(e) = rec.add_frame(image) {
                        return GifPoll::Done(Err(e.to_string()));
                    }
                }
            }
        }
        match rec.next_scene() {
            Err(e) => GifPoll::Done(Err(e.to_string())),
            Ok(Some(scene)) => match PendingImage::start(device, queue, renderer, &scene) {
                Ok(p) => {
                    self.inner.pending = Some(p);
                    GifPoll::Running
                }
                Err(e) => GifPoll::Done(Err(e.to_string())),
            },
            Ok(None) => match self.inner.recording.take() {
                Some(rec) => GifPoll::Done(rec.finish().map_err(|e| e.to_string())),
                None => GifPoll::Done(Err("the recording has ended".into())),
            },
        }
    }
}

/// The whole recording on this thread, with an offscreen device of its own.
#[cfg(not(target_arch = "wasm32"))]
fn record(
    settings: &Settings,
    spec: RecordSpec,
    encoded: &AtomicU64,
    frames: &AtomicU64,
    cancel: &AtomicBool,
) -> Result<Vec<u8>, String> {
    let mut rec = Recording::new(settings, spec).map_err(|e| e.to_string())?;
    frames.store(rec.frames(), Ordering::Relaxed);
    let mut renderer = crate::render::OffscreenRenderer::new().map_err(|e| e.to_string())?;
    while let Some(scene) = rec.next_scene().map_err(|e| e.to_string())? {
        if cancel.load(Ordering::Relaxed) {
            return Err("recording cancelled".into());
        }
        let image = renderer.render(&scene).map_err(|e| e.to_string())?;
        rec.add_frame(image).map_err(|e| e.to_string())?;
        encoded.store(rec.encoded(), Ordering::Relaxed);
    }
    rec.finish().map_err(|e| e.to_string())
}
