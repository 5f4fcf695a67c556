//! Frames in order: each frame's start is the last converged frame's
//! unknowns (of the same kind), the polish makes its result the cold fit's;
//! a frame that fails is a row with its reason and never stops the batch.
//! For a pendant drop growing toward detachment, the last frame before the
//! fold is marked: the drop's volume grows frame by frame until the pinned
//! family's largest stable volume (its fold, [`crate::fold`]) and the drop
//! detaches; the frame of largest volume before a volume drop beyond its
//! errors (or, at the end of the series, within 2% of the fold volume) is
//! the last before the fold. Frames spread over threads in chunks of
//! consecutive frames, each chunk warm within itself ([`fit_sources_with`]).

use std::path::Path;
use std::time::Instant;

use elastocap_image::{find_outline, read_frame, Frame, Outline, OutlineSettings, ReadLimits};

use crate::error::PhotoError;
use crate::membrane::{fit_membrane, MembraneFit, MembraneSetup};
use crate::result::FrameResult;
use crate::settings::PhotoSettings;
use crate::{fit_outline, DropFit};

/// What a batch needs.
#[derive(Clone, Debug, Default)]
pub struct BatchSettings {
    /// The edge finder's settings (ROI, scale).
    pub outline: OutlineSettings,
    /// The fit's settings (densities, gravity, limits).
    pub photo: PhotoSettings,
    /// Decoder limits.
    pub limits: ReadLimits,
    /// Seconds between frames (the timeline's time), if known.
    pub interval_s: Option<f64>,
    /// The membrane form: every frame is a drop on this membrane scene
    /// (the outline settings should expect a membrane). Default none.
    pub membrane: Option<MembraneSetup>,
    /// Threads fitting frames at once; 0 or 1 (the default): in order on
    /// the calling thread. The rows are the same bits for any count.
    pub threads: usize,
}

/// Fit one decoded frame.
pub fn fit_frame(
    frame: &Frame,
    settings: &BatchSettings,
    guess: Option<&[f64]>,
) -> Result<DropFit, PhotoError> {
    let outline = find_outline(frame, &settings.outline)?;
    fit_outline(&outline, &settings.photo, guess)
}

/// A failed frame's row.
pub fn failed_row(image: &str, frame: usize, e: &PhotoError) -> FrameResult {
    FrameResult {
        image: image.to_string(),
        frame,
        status: if e.is_refusal() { "refused" } else { "failed" }.into(),
        message: Some(e.to_string()),
        ..Default::default()
    }
}

/// Fit the files in order (frame numbers from `first`), calling `on_row`
/// as each is done; returns the rows with the fold marked.
pub fn fit_paths<P: AsRef<Path>>(
    paths: &[P],
    first: usize,
    settings: &BatchSettings,
    mut on_row: impl FnMut(&FrameResult),
) -> Vec<FrameResult> {
    fit_paths_with(paths, first, settings, |r, _| on_row(r))
}

/// What a frame showed, for a figure of it: the decoded frame, its
/// outline when one was found, and the fit when it converged.
pub struct FrameView<'a> {
    /// The decoded frame.
    pub frame: &'a Frame,
    /// Its outline.
    pub outline: Option<&'a Outline>,
    /// The fit.
    pub fit: Option<&'a DropFit>,
    /// The membrane form's fit.
    pub membrane: Option<&'a MembraneFit>,
}

/// A frame's fit of either form.
#[allow(clippy::large_enum_variant)]
enum Fitted {
    Drop(DropFit),
    Membrane(MembraneFit),
}

impl Fitted {
    fn x(&self) -> &[f64] {
        match self {
            Fitted::Drop(f) => &f.x,
            Fitted::Membrane(f) => &f.x,
        }
    }
    fn result(&self) -> &FrameResult {
        match self {
            Fitted::Drop(f) => &f.result,
            Fitted::Membrane(f) => &f.result,
        }
    }
}

/// [`fit_paths`], also handing `on_frame` each decoded frame, its outline
/// and fit (None for a frame that could not be decoded).
pub fn fit_paths_with<P: AsRef<Path>>(
    paths: &[P],
    first: usize,
    settings: &BatchSettings,
    on_frame: impl FnMut(&FrameResult, Option<FrameView<'_>>),
) -> Vec<FrameResult> {
    let limits = &settings.limits;
    let sources = paths.iter().map(|p| {
        let path = p.as_ref();
        let read = move || read_frame(path, limits).map_err(PhotoError::from);
        (path.display().to_string(), read)
    });
    fit_sources_with(sources, first, settings, on_frame)
}

/// Frames in order, each named and decoded (or the reason it could not
/// be): the batch of [`fit_paths_with`] for frames from anywhere (arrays).
pub fn fit_frames_with(
    frames: impl IntoIterator<Item = (String, Result<Frame, PhotoError>)>,
    first: usize,
    settings: &BatchSettings,
    on_frame: impl FnMut(&FrameResult, Option<FrameView<'_>>),
) -> Vec<FrameResult> {
    let sources = frames
        .into_iter()
        .map(|(name, frame)| (name, move || frame));
    fit_sources_with(sources, first, settings, on_frame)
}

/// Frames in order, each named with the way to decode it (run on the
/// thread that fits it): the batch behind [`fit_paths_with`] and
/// [`fit_frames_with`]. With `settings.threads` > 1 the frames go to the
/// threads in chunks of [`CHUNK`] consecutive frames, a window of chunks
/// at a time (at most `threads * CHUNK` decoded frames alive); each chunk
/// starts cold and is warm within itself. A warm start gives the cold
/// fit's bits, so the rows are the same for any thread count; `on_frame`
/// sees them in frame order on the calling thread.
pub fn fit_sources_with<F>(
    sources: impl IntoIterator<Item = (String, F)>,
    first: usize,
    settings: &BatchSettings,
    mut on_frame: impl FnMut(&FrameResult, Option<FrameView<'_>>),
) -> Vec<FrameResult>
where
    F: FnOnce() -> Result<Frame, PhotoError> + Send,
{
    let mut rows = Vec::new();
    let mut emit = |done: Done| {
        on_frame(&done.row, done.view());
        rows.push(done.row);
    };
    let threads = settings.threads.max(1);
    let mut sources = sources.into_iter().enumerate();
    if threads == 1 {
        let mut chain = Chain::new(settings);
        for (k, (name, load)) in sources {
            emit(chain.fit(name, first + k, load));
        }
    } else {
        loop {
            let window: Vec<_> = sources.by_ref().take(threads * CHUNK).collect();
            if window.is_empty() {
                break;
            }
            for done in fit_window(window, first, settings) {
                emit(done);
            }
        }
    }
    mark_fold(&mut rows);
    rows
}

/// Consecutive frames one thread fits with warm starts; a chunk's first
/// frame is fitted cold (see [`fit_sources_with`]).
pub const CHUNK: usize = 4;

/// One window of frames (`(k, (name, load))`, k from 0 in the batch; at
/// most `threads` chunks of [`CHUNK`]) fitted one chunk a scoped thread;
/// the results in frame order.
fn fit_window<F>(
    window: Vec<(usize, (String, F))>,
    first: usize,
    settings: &BatchSettings,
) -> Vec<Done>
where
    F: FnOnce() -> Result<Frame, PhotoError> + Send,
{
    let mut chunks: Vec<Chunk<F>> = Vec::new();
    for item in window {
        match chunks.last_mut() {
            Some(c) if c.len() < CHUNK => c.push(item),
            _ => chunks.push(vec![item]),
        }
    }
    std::thread::scope(|scope| {
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                scope.spawn(move || {
                    let mut chain = Chain::new(settings);
                    chunk
                        .into_iter()
                        .map(|(k, (name, load))| chain.fit(name, first + k, load))
                        .collect::<Vec<Done>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
            .collect()
    })
}

/// Consecutive frames for one thread: `(k, (name, load))`.
type Chunk<F> = Vec<(usize, (String, F))>;

/// A frame fitted: its row, and what a figure of it needs.
struct Done {
    row: FrameResult,
    frame: Option<Frame>,
    outline: Option<Outline>,
    fit: Option<Fitted>,
}

impl Done {
    fn view(&self) -> Option<FrameView<'_>> {
        self.frame.as_ref().map(|frame| FrameView {
            frame,
            outline: self.outline.as_ref(),
            fit: match &self.fit {
                Some(Fitted::Drop(f)) => Some(f),
                _ => None,
            },
            membrane: match &self.fit {
                Some(Fitted::Membrane(f)) => Some(f),
                _ => None,
            },
        })
    }
}

/// Frames fitted in order, each started from the last converged fit of
/// the same kind of outline.
struct Chain<'s> {
    settings: &'s BatchSettings,
    guess: Option<(String, Vec<f64>)>,
}

impl<'s> Chain<'s> {
    fn new(settings: &'s BatchSettings) -> Self {
        Chain {
            settings,
            guess: None,
        }
    }

    /// Decode (`load`), find the outline and fit frame `index`.
    fn fit(
        &mut self,
        name: String,
        index: usize,
        load: impl FnOnce() -> Result<Frame, PhotoError>,
    ) -> Done {
        let t0 = Instant::now();
        let settings = self.settings;
        let frame = load();
        let outline = frame
            .as_ref()
            .map_err(Clone::clone)
            .and_then(|f| find_outline(f, &settings.outline).map_err(PhotoError::from));
        let outcome = outline.as_ref().map_err(Clone::clone).and_then(|outline| {
            let kind = format!("{:?}", outline.kind);
            let g = self
                .guess
                .as_ref()
                .filter(|(k, _)| *k == kind)
                .map(|(_, x)| x.as_slice());
            let t1 = Instant::now();
            let fitted = match &settings.membrane {
                Some(ms) => fit_membrane(outline, ms, g).map(Fitted::Membrane),
                None => fit_outline(outline, &settings.photo, g).map(Fitted::Drop),
            };
            fitted.map(|f| (f, kind, t1.elapsed().as_secs_f64() * 1e3))
        });
        let (mut row, fit) = match outcome {
            Ok((f, kind, fit_ms)) => {
                self.guess = Some((kind, f.x().to_vec()));
                let mut r = f.result().clone();
                r.fit_ms = fit_ms;
                (r, Some(f))
            }
            Err(e) => (failed_row(&name, index, &e), None),
        };
        row.image = name;
        row.frame = index;
        row.time_s = settings.interval_s.map(|dt| dt * index as f64);
        // decoding, edges and fit
        row.frame_ms = t0.elapsed().as_secs_f64() * 1e3;
        Done {
            row,
            frame: frame.ok(),
            outline: outline.ok(),
            fit,
        }
    }
}

/// Mark the last pendant frame before the fold (see the module's doc):
/// `last_before_fold` is set on every converged pendant row, true on the
/// frames after which the volume drops by more than 3 standard errors and
/// 2% (a detachment), and on the last frame when it is within 2% of its
/// fold volume.
pub fn mark_fold(rows: &mut [FrameResult]) {
    let idx: Vec<usize> = (0..rows.len())
        .filter(|&i| {
            rows[i].status == "converged"
                && rows[i].kind.as_deref() == Some("pendant")
                && rows[i].volume_ul.is_some()
        })
        .collect();
    for (n, &i) in idx.iter().enumerate() {
        let v = rows[i].volume_ul.expect("filtered");
        let last = match idx.get(n + 1) {
            Some(&j) => {
                let w = rows[j].volume_ul.expect("filtered");
                v.value - w.value > (3.0 * v.std_error.hypot(w.std_error)).max(0.02 * v.value)
            }
            None => rows[i]
                .fold_volume_ul
                .is_some_and(|vf| v.value >= 0.98 * vf),
        };
        rows[i].last_before_fold = Some(last);
    }
}
