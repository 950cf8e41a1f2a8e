//! The MCAP log of a run: a [`McapLogger`] ([`RunObserver`]) streams every logged sample to
//! five JSON channels ([`CHANNELS`]) that Foxglove and the `mcap` readers understand, with the
//! scenario (TOML) and software version as metadata, the URDF as an attachment, and the outcome
//! and metrics as metadata at the end.
//!
//! **Off the simulation thread.** The logger hands each sample (a `Copy` struct, no allocation)
//! to a writer thread through a bounded queue of [`QUEUE_SAMPLES`] samples; the thread
//! serialises, compresses and writes. The simulation only waits if the writer falls that far
//! behind. The bytes written are the same as a synchronous writer's (same order, same chunks).
//! A write error is reported by the next [`RunObserver::on_sample`] after the writer met it
//! (the run then stops, as for any observer error) and by [`McapLogger::close`].
//!
//! **Crash safety.** The current chunk is closed and the file flushed every
//! [`FLUSH_EVERY_MESSAGES`] messages or every [`FLUSH_EVERY_SIM_SECONDS`] of simulated time,
//! whichever comes first, so a killed process loses at most the messages since the last flush
//! (at most 0.5 s of simulated time, at most 2,500 messages) plus the samples still queued for
//! the writer (at most [`QUEUE_SAMPLES`]). Such a file has no summary or end magic; a streaming
//! reader that tolerates a missing end (Rust `mcap::read::Options::IgnoreEndMagic`) reads
//! everything up to the last flush. A run that diverges or is aborted is finished normally, and
//! so is a logger dropped without [`McapLogger::close`] (the drop waits for the writer).

mod file_sink;
mod messages;
pub mod read;
mod schemas;

pub use messages::{Time, nanos};

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use crate::error::SimError;
use crate::metrics::Metrics;
use crate::outcome::Outcome;
use crate::record::{RunObserver, Sample};
use crate::scenario::Scenario;
use file_sink::LogFile;

/// Topics and schema names of the log, in channel order.
pub const CHANNELS: [(&str, &str); 5] = [
    ("/arm/state", "diarc.ArmState"),
    ("/controller/internals", "diarc.ControllerInternals"),
    ("/estimator", "diarc.Estimator"),
    ("/joint_states", "foxglove.JointStates"),
    ("/tf", "foxglove.FrameTransforms"),
];

/// Rate of the 3D-view channels `/joint_states` and `/tf` (Hz): they are written at every
/// `view_every`-th logged sample (see [`view_every`]) and at the final one, which is plenty for
/// Foxglove's 3D panel and halves the log's volume; the data channels get every logged sample.
pub const VIEW_RATE_HZ: f64 = 100.0;
/// Channel metadata key: the channel gets every n-th logged sample (and the last).
pub const EVERY_NTH_LOGGED_SAMPLE: &str = "every_nth_logged_sample";

/// The view channels' stride in logged samples for `scenario` (>= 1).
pub fn view_every(scenario: &Scenario) -> u64 {
    let logged_period = scenario.control_period() * f64::from(scenario.logging.decimation);
    ((1.0 / (VIEW_RATE_HZ * logged_period)).round() as u64).max(1)
}

/// Close a chunk after this many messages at most.
pub const FLUSH_EVERY_MESSAGES: u64 = 2_500;
/// Close a chunk after this much simulated time at most (s).
pub const FLUSH_EVERY_SIM_SECONDS: f64 = 0.5;
/// Capacity of the queue between the simulation and the writer thread, in logged samples.
pub const QUEUE_SAMPLES: usize = 256;
/// The `library` string written in the MCAP header.
pub const LIBRARY: &str = concat!("diarc/", env!("CARGO_PKG_VERSION"));

/// Streams a run to an MCAP file from a writer thread. Create it with [`McapLogger::create`],
/// pass it to [`crate::Simulation::run_scenario`], then call [`McapLogger::close`] for the
/// write result.
pub struct McapLogger {
    path: PathBuf,
    queue: Option<SyncSender<Command>>,
    worker: Option<JoinHandle<()>>,
    shared: Arc<Shared>,
    error: Option<SimError>,
}

/// What the simulation sends the writer thread. Samples travel by value (boxing them would
/// allocate per sample); the queue's slots are preallocated.
#[allow(clippy::large_enum_variant)]
enum Command {
    /// Write one logged sample.
    Sample(Sample),
    /// Acknowledge once every command sent before this one has been carried out.
    Sync(SyncSender<()>),
    /// Write the outcome metadata (if any) and finish the file; the thread then ends.
    Finish(Option<Box<(Outcome, Metrics)>>),
}

/// State the writer thread reports back.
#[derive(Default)]
struct Shared {
    messages: AtomicU64,
    failed: AtomicBool,
    error: Mutex<Option<SimError>>,
}

impl Shared {
    fn fail(&self, e: SimError) {
        let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
        slot.get_or_insert(e);
        self.failed.store(true, Ordering::Release);
    }

    fn error(&self) -> Option<SimError> {
        if !self.failed.load(Ordering::Acquire) {
            return None;
        }
        self.error.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }
}

/// The writer thread: write samples until told to finish (or until the logger is gone, which
/// also finishes the file). After a write error it skips samples but still tries to finish.
fn writer_loop(mut file: LogFile, commands: Receiver<Command>, shared: Arc<Shared>) {
    for command in commands.iter() {
        match command {
            Command::Sample(s) => {
                if shared.failed.load(Ordering::Relaxed) {
                    continue;
                }
                if let Err(e) = file.write_sample(&s) {
                    shared.fail(e);
                }
                shared.messages.store(file.messages(), Ordering::Relaxed);
            }
            Command::Sync(done) => {
                let _ = done.send(());
            }
            Command::Finish(outcome) => {
                if let Err(e) = file.finish(outcome.as_deref().map(|(o, m)| (o, m))) {
                    shared.fail(e);
                }
                return;
            }
        }
    }
    if let Err(e) = file.finish(None) {
        shared.fail(e);
    }
}

impl McapLogger {
    /// Create `path` and write the header, schemas, channels, the `scenario` and `software`
    /// metadata and the URDF attachment (on the calling thread, so these errors surface here),
    /// then start the writer thread. Fails if the file cannot be created or the arm loaded.
    pub fn create(path: &Path, scenario: &Scenario) -> Result<Self, SimError> {
        let file = LogFile::create(path, scenario)?;
        let shared = Arc::new(Shared::default());
        let (queue, commands) = sync_channel(QUEUE_SAMPLES);
        let worker_shared = Arc::clone(&shared);
        let worker = std::thread::Builder::new()
            .name("diarc-mcap".to_string())
            .spawn(move || writer_loop(file, commands, worker_shared))
            .map_err(|e| file_sink::io_error(path, format!("cannot start the log writer: {e}")))?;
        Ok(Self {
            path: path.to_path_buf(),
            queue: Some(queue),
            worker: Some(worker),
            shared,
            error: None,
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Messages written so far (all channels; samples still queued are not counted).
    pub fn messages(&self) -> u64 {
        self.shared.messages.load(Ordering::Relaxed)
    }

    /// Wait until the writer thread has handled every sample sent so far (written to the
    /// current chunk; chunks still close on the flush schedule). Returns the writer's first
    /// error, if any.
    pub fn sync(&mut self) -> Result<(), SimError> {
        if let Some(queue) = &self.queue {
            let (done, acknowledged) = sync_channel(1);
            if queue.send(Command::Sync(done)).is_ok() {
                let _ = acknowledged.recv();
            }
        }
        match self.shared.error() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Write the `outcome` metadata (status, message, metrics as JSON) and finish the file
    /// (summary, indexes, footer), waiting for the writer thread. Called by
    /// [`RunObserver::on_finish`]; idempotent. Returns the writer's first error, if any.
    pub fn finish(&mut self, outcome: Option<(&Outcome, &Metrics)>) -> Result<(), SimError> {
        if let Some(queue) = self.queue.take() {
            let payload = outcome.map(|(o, m)| Box::new((o.clone(), m.clone())));
            // A send error means the thread already ended; its error (if any) is in `shared`.
            let _ = queue.send(Command::Finish(payload));
        }
        if let Some(worker) = self.worker.take()
            && worker.join().is_err()
        {
            self.shared.fail(SimError::Observer(format!(
                "the log writer for {} panicked",
                self.path.display()
            )));
        }
        match self.shared.error() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Finish the file if the run did not (e.g. it never started) and return the number of
    /// messages written, or the first write error of the run.
    pub fn close(mut self) -> Result<u64, SimError> {
        let finished = self.finish(None);
        match self.error.take() {
            Some(e) => Err(e),
            None => finished.map(|()| self.messages()),
        }
    }
}

impl Drop for McapLogger {
    fn drop(&mut self) {
        // Finish the file (no outcome) and wait, so the process cannot exit mid-write.
        let _ = self.finish(None);
    }
}

impl RunObserver for McapLogger {
    fn on_sample(&mut self, sample: &Sample) -> Result<(), SimError> {
        if let Some(e) = self.shared.error() {
            self.error.get_or_insert_with(|| e.clone());
            return Err(e);
        }
        let sent = match &self.queue {
            Some(queue) => queue.send(Command::Sample(*sample)).is_ok(),
            None => false,
        };
        if sent {
            return Ok(());
        }
        let e = self
            .shared
            .error()
            .unwrap_or_else(|| SimError::Observer("log already finished".into()));
        self.error.get_or_insert_with(|| e.clone());
        Err(e)
    }

    fn on_finish(&mut self, outcome: &Outcome, metrics: &Metrics) {
        if let Err(e) = self.finish(Some((outcome, metrics))) {
            self.error.get_or_insert(e);
        }
    }
}

#[cfg(test)]
mod tests;
