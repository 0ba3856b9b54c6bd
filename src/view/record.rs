//! A recording of the learning as an animated GIF, frame by frame: the arm writing trial
//! 1, 2, … N, each trial's path drawn as the pen moves and the earlier trials' paths
//! accumulating. [`Recording`] hands out the next frame's [`Scene`]; whoever renders it
//! (an offscreen device on a thread, or the app's device one frame at a time in a
//! browser) gives the pixels back with [`Recording::add_frame`]. The same settings give
//! the same bytes. `bernstein record` and the app's "Record GIF" both use it.

use std::sync::Arc;

use glam::UVec2;
use image::RgbaImage;

use super::{CanvasInput, TrialPath, ViewOptions, canvas_scene, fit_camera};
use crate::render::{Camera2d, Scene};
use crate::sim::{PAPER_DOF, Session4, Settings, Setup, SimError, TrialRecord};

/// Most frames of a recording (memory and time stay bounded: frames are encoded as they
/// are rendered, only the paths are kept).
pub const MAX_FRAMES: u64 = 20_000;

/// What to record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordSpec {
    /// Trials learnt and shown (1 ..= 200).
    pub trials: usize,
    /// Frames per second (1 ..= 60).
    pub fps: u32,
    /// How much faster than real time each trial plays.
    pub speed: f64,
    /// The size of the GIF [px] (16 ..= 4096 each way).
    pub size: UVec2,
}

impl Default for RecordSpec {
    /// `bernstein record`'s defaults: 10 trials, 30 fps, twice real time, 640 × 400.
    fn default() -> Self {
        Self {
            trials: 10,
            fps: 30,
            speed: 2.0,
            size: UVec2::new(640, 400),
        }
    }
}

/// Why a recording cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("--trials must be 1 ..= 200 for a recording, got {0}")]
    Trials(usize),
    #[error("--fps must be 1 ..= 60, got {0}")]
    Fps(u32),
    #[error("--speed must be 0.05 ..= 100, got {0}")]
    Speed(f64),
    #[error("--width/--height must be 16 ..= 4096, got {0}×{1}")]
    Size(u32, u32),
    #[error(
        "the recording would have {0} frames (at most {MAX_FRAMES}); lower --trials or --fps, or raise --speed"
    )]
    TooLong(u64),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("encoding the GIF failed: {0}")]
    Gif(#[from] gif::EncodingError),
}

impl RecordSpec {
    /// Refuses values outside the documented ranges.
    pub fn check(&self) -> Result<(), RecordError> {
        if !(1..=200).contains(&self.trials) {
            return Err(RecordError::Trials(self.trials));
        }
        if !(1..=60).contains(&self.fps) {
            return Err(RecordError::Fps(self.fps));
        }
        if !(self.speed.is_finite() && (0.05..=100.0).contains(&self.speed)) {
            return Err(RecordError::Speed(self.speed));
        }
        let (w, h) = (self.size.x, self.size.y);
        if !(16..=4096).contains(&w) || !(16..=4096).contains(&h) {
            return Err(RecordError::Size(w, h));
        }
        Ok(())
    }
}

/// The trial being written: its record and full path.
struct Current {
    record: Arc<TrialRecord<PAPER_DOF>>,
    path: TrialPath,
}

/// A recording in progress (see the module doc).
pub struct Recording {
    session: Session4,
    /// The path the true arm writes with the model's ideal signal (outside its world).
    model_path: Option<Vec<[f64; 2]>>,
    setup: Arc<Setup<PAPER_DOF>>,
    spec: RecordSpec,
    per_trial: u64,
    /// Frames handed out so far.
    next: u64,
    /// Frames encoded so far.
    encoded: u64,
    done: Vec<TrialPath>,
    current: Option<Current>,
    camera: Camera2d,
    options: ViewOptions,
    encoder: gif::Encoder<Vec<u8>>,
}

impl Recording {
    /// A recording of `settings` (checked, and refused above [`MAX_FRAMES`] frames).
    pub fn new(settings: &Settings, spec: RecordSpec) -> Result<Self, RecordError> {
        spec.check()?;
        let session = Session4::new(settings)?.with_record_limit(2);
        let setup = Arc::clone(session.setup());
        let duration = setup.duration();
        let per_trial = ((duration / spec.speed) * f64::from(spec.fps))
            .ceil()
            .max(1.0) as u64;
        let frames = per_trial * spec.trials as u64;
        if frames > MAX_FRAMES {
            return Err(RecordError::TooLong(frames));
        }
        let (w, h) = gif_size(spec.size);
        let mut encoder = gif::Encoder::new(Vec::new(), w, h, &[])?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        let model_path = session.model_signal_path().and_then(Result::ok);
        Ok(Self {
            model_path,
            camera: fit_camera(&setup, spec.size),
            session,
            setup,
            spec,
            per_trial,
            next: 0,
            encoded: 0,
            done: Vec::new(),
            current: None,
            options: ViewOptions::default(),
            encoder,
        })
    }

    /// Frames of the whole recording.
    pub fn frames(&self) -> u64 {
        self.per_trial * self.spec.trials as u64
    }

    /// Frames encoded so far.
    pub fn encoded(&self) -> u64 {
        self.encoded
    }

    /// The fraction done, in [0, 1].
    pub fn progress(&self) -> f64 {
        self.encoded as f64 / self.frames().max(1) as f64
    }

    /// The scene of the next frame (learning the next trial when one begins), `None`
    /// when every frame has been handed out.
    pub fn next_scene(&mut self) -> Result<Option<Scene>, RecordError> {
        if self.next >= self.frames() {
            return Ok(None);
        }
        let f = self.next % self.per_trial;
        if f == 0 {
            if let Some(c) = self.current.take() {
                self.done.push(c.path);
            }
            let record = self.session.step()?;
            let path = TrialPath::of(&record);
            self.current = Some(Current { record, path });
        }
        let Some(current) = &self.current else {
            unreachable!("a trial is learnt at the first frame of each")
        };
        let exp = &self.setup;
        let duration = exp.duration();
        let t = (duration * (f + 1) as f64 / self.per_trial as f64).min(duration);
        // The path so far of the trial being written.
        let samples = current.path.points.len();
        let upto = ((t / exp.dt).round() as usize + 1).min(samples);
        let mut paths = self.done.clone();
        paths.push(TrialPath {
            trial: current.path.trial,
            points: Arc::new(current.path.points[..upto].to_vec()),
        });
        let input = CanvasInput {
            setup: exp,
            ideal: self.session.ideal().ok().map(|a| a.as_ref()),
            model_path: self.model_path.as_deref(),
            paths: &paths,
            animated: Some(current.record.as_ref()),
            time: t,
        };
        self.next += 1;
        Ok(Some(canvas_scene(&input, self.camera, &self.options)))
    }

    /// Encodes the pixels of the frame handed out last.
    pub fn add_frame(&mut self, image: RgbaImage) -> Result<(), RecordError> {
        let (w, h) = gif_size(UVec2::new(image.width(), image.height()));
        let mut rgba = image.into_raw();
        let mut frame = gif::Frame::from_rgba_speed(w, h, &mut rgba, 10);
        frame.delay = (100.0 / f64::from(self.spec.fps)).round() as u16;
        self.encoder.write_frame(&frame)?;
        self.encoded += 1;
        Ok(())
    }

    /// The GIF file.
    pub fn finish(self) -> Result<Vec<u8>, RecordError> {
        self.encoder.into_inner().map_err(RecordError::from)
    }
}

fn gif_size(size: UVec2) -> (u16, u16) {
    (
        u16::try_from(size.x).unwrap_or(u16::MAX),
        u16::try_from(size.y).unwrap_or(u16::MAX),
    )
}
