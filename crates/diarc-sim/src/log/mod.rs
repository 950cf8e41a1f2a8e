//! The MCAP log of a run: a [`McapLogger`] ([`RunObserver`]) streams every logged sample to
//! five JSON channels ([`CHANNELS`]) that Foxglove and the `mcap` readers understand, with the
//! scenario (TOML) and software version as metadata, the URDF as an attachment, and the outcome
//! and metrics as metadata at the end.
//!
//! **Crash safety.** The current chunk is closed and the file flushed every
//! [`FLUSH_EVERY_MESSAGES`] messages or every [`FLUSH_EVERY_SIM_SECONDS`] of simulated time,
//! whichever comes first, so a killed process loses at most the messages since the last flush
//! (at most 0.5 s of simulated time, at most 2,500 messages). Such a file has no summary or end
//! magic; a streaming reader that tolerates a missing end (Rust `mcap::read::Options::IgnoreEndMagic`)
//! reads everything up to the last flush. A run that diverges or is aborted is finished normally.

mod messages;
pub mod read;
mod schemas;

pub use messages::{Time, nanos};

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use diarc_core::arm::{ArmModel, DEFAULT_ARM_URDF, forward_kinematics};
use mcap::records::{MessageHeader, Metadata};
use mcap::{Attachment, WriteOptions, Writer};
use serde::Serialize;

use crate::error::SimError;
use crate::metrics::Metrics;
use crate::outcome::Outcome;
use crate::record::{RunObserver, Sample};
use crate::scenario::Scenario;
use messages::{ArmState, ControllerInternals, Estimator, FrameTransforms, JointStates};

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
/// The `library` string written in the MCAP header.
pub const LIBRARY: &str = concat!("diarc/", env!("CARGO_PKG_VERSION"));

/// Streams a run to an MCAP file. Create it with [`McapLogger::create`], pass it to
/// [`crate::Simulation::run_scenario`], then call [`McapLogger::close`] for the write result.
pub struct McapLogger {
    sink: Sink,
    arm: ArmModel,
    logged: u64,
    view_every: u64,
    final_time: f64,
    last_flush_t: f64,
    error: Option<SimError>,
}

/// The writer, its channels and the reused serialisation buffer.
struct Sink {
    writer: Option<Writer<BufWriter<File>>>,
    path: PathBuf,
    channels: [u16; 5],
    sequences: [u32; 5],
    buffer: Vec<u8>,
    messages: u64,
    since_flush: u64,
}

fn io_error(path: &Path, e: impl std::fmt::Display) -> SimError {
    SimError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl McapLogger {
    /// Create `path` and write the header, schemas, channels, the `scenario` and `software`
    /// metadata and the URDF attachment. Fails if the file cannot be created or the arm loaded.
    pub fn create(path: &Path, scenario: &Scenario) -> Result<Self, SimError> {
        let urdf = if scenario.arm.urdf == "default" {
            DEFAULT_ARM_URDF.to_string()
        } else {
            std::fs::read_to_string(&scenario.arm.urdf)
                .map_err(|e| io_error(Path::new(&scenario.arm.urdf), e))?
        };
        let arm = scenario.load_arm()?;
        let file = File::create(path).map_err(|e| io_error(path, e))?;
        let mut writer = WriteOptions::new()
            .library(LIBRARY)
            .compression_level(1)
            .create(BufWriter::new(file))
            .map_err(|e| io_error(path, e))?;
        let schemas = [
            schemas::arm_state(),
            schemas::controller_internals(),
            schemas::estimator(),
            schemas::joint_states(),
            schemas::frame_transforms(),
        ];
        let mut channels = [0u16; 5];
        let view_every = view_every(scenario);
        for (i, ((topic, name), schema)) in CHANNELS.iter().zip(&schemas).enumerate() {
            let every = if i < 3 { 1 } else { view_every };
            let rate = 1.0
                / (scenario.control_period() * f64::from(scenario.logging.decimation))
                / every as f64;
            let channel_metadata = BTreeMap::from([
                (EVERY_NTH_LOGGED_SAMPLE.to_string(), every.to_string()),
                ("rate_hz".to_string(), format!("{rate}")),
            ]);
            let data = serde_json::to_vec(schema).expect("schemas serialise");
            let id = writer
                .add_schema(name, "jsonschema", &data)
                .map_err(|e| io_error(path, e))?;
            channels[i] = writer
                .add_channel(id, topic, "json", &channel_metadata)
                .map_err(|e| io_error(path, e))?;
        }
        let metadata = |name: &str, pairs: &[(&str, String)]| Metadata {
            name: name.to_string(),
            metadata: pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect(),
        };
        let records = [
            metadata(
                "scenario",
                &[
                    ("name", scenario.name.clone()),
                    ("toml", scenario.to_toml_string()),
                ],
            ),
            metadata(
                "software",
                &[
                    ("name", "diarc".to_string()),
                    ("version", env!("CARGO_PKG_VERSION").to_string()),
                    ("library", LIBRARY.to_string()),
                ],
            ),
        ];
        for m in &records {
            writer.write_metadata(m).map_err(|e| io_error(path, e))?;
        }
        writer
            .attach(&Attachment {
                log_time: 0,
                create_time: 0,
                name: urdf_name(&scenario.arm.urdf),
                media_type: "application/xml".to_string(),
                data: urdf.as_bytes().into(),
            })
            .map_err(|e| io_error(path, e))?;
        writer.flush().map_err(|e| io_error(path, e))?;
        Ok(Self {
            sink: Sink {
                writer: Some(writer),
                path: path.to_path_buf(),
                channels,
                sequences: [0; 5],
                buffer: Vec::with_capacity(4096),
                messages: 0,
                since_flush: 0,
            },
            arm,
            logged: 0,
            view_every,
            final_time: scenario.control_steps() as f64 * scenario.control_period(),
            last_flush_t: 0.0,
            error: None,
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.sink.path
    }

    /// Messages written so far (all channels).
    pub fn messages(&self) -> u64 {
        self.sink.messages
    }

    fn write_sample(&mut self, s: &Sample) -> Result<(), SimError> {
        let ns = nanos(s.t);
        let ts = Time::from_nanos(ns);
        let sink = &mut self.sink;
        sink.write(0, ns, &ArmState::new(s, ts))?;
        sink.write(1, ns, &ControllerInternals::new(s, ts))?;
        sink.write(2, ns, &Estimator::new(s, ts))?;
        let last = s.t >= self.final_time - 1e-9;
        if self.logged.is_multiple_of(self.view_every) || last {
            sink.write(3, ns, &JointStates::new(s, ts, self.arm.joint_names()))?;
            let k = forward_kinematics(&self.arm, &s.q);
            sink.write(4, ns, &FrameTransforms::new(&self.arm, &k, ts))?;
        }
        self.logged += 1;
        if sink.since_flush >= FLUSH_EVERY_MESSAGES
            || s.t - self.last_flush_t >= FLUSH_EVERY_SIM_SECONDS
        {
            sink.flush()?;
            self.last_flush_t = s.t;
        }
        Ok(())
    }

    /// Write the `outcome` metadata (status, message, metrics as JSON) and finish the file
    /// (summary, indexes, footer). Called by [`RunObserver::on_finish`]; idempotent.
    pub fn finish(&mut self, outcome: Option<(&Outcome, &Metrics)>) -> Result<(), SimError> {
        let path = self.sink.path.clone();
        let Some(mut writer) = self.sink.writer.take() else {
            return Ok(());
        };
        if let Some((outcome, metrics)) = outcome {
            let status = serde_json::to_value(outcome).expect("outcomes serialise");
            let record = Metadata {
                name: "outcome".to_string(),
                metadata: BTreeMap::from([
                    (
                        "status".to_string(),
                        status["status"].as_str().unwrap_or("").to_string(),
                    ),
                    ("message".to_string(), outcome.to_string()),
                    ("outcome".to_string(), status.to_string()),
                    (
                        "metrics".to_string(),
                        serde_json::to_string(metrics).expect("metrics serialise"),
                    ),
                ]),
            };
            writer
                .write_metadata(&record)
                .map_err(|e| io_error(&path, e))?;
        }
        writer.finish().map_err(|e| io_error(&path, e))?;
        Ok(())
    }

    /// Finish the file if the run did not (e.g. it never started) and return the first write
    /// error of the run, if any.
    pub fn close(mut self) -> Result<u64, SimError> {
        let finished = self.finish(None);
        match self.error.take() {
            Some(e) => Err(e),
            None => finished.map(|()| self.sink.messages),
        }
    }
}

impl Sink {
    /// Serialise `msg` into the reused buffer and write it to `channel` at `log_time` (ns), with
    /// the channel's next sequence number.
    fn write<T: Serialize>(
        &mut self,
        channel: usize,
        log_time: u64,
        msg: &T,
    ) -> Result<(), SimError> {
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, msg).map_err(|e| io_error(&self.path, e))?;
        let header = MessageHeader {
            channel_id: self.channels[channel],
            sequence: self.sequences[channel],
            log_time,
            publish_time: log_time,
        };
        let writer = self
            .writer
            .as_mut()
            .ok_or_else(|| SimError::Observer("log already finished".into()))?;
        writer
            .write_to_known_channel(&header, &self.buffer)
            .map_err(|e| io_error(&self.path, e))?;
        self.sequences[channel] = self.sequences[channel].wrapping_add(1);
        self.messages += 1;
        self.since_flush += 1;
        Ok(())
    }

    /// Close the current chunk and flush the file.
    fn flush(&mut self) -> Result<(), SimError> {
        if let Some(w) = self.writer.as_mut() {
            w.flush().map_err(|e| io_error(&self.path, e))?;
        }
        self.since_flush = 0;
        Ok(())
    }
}

/// The attachment name of the arm's URDF: its file name, or `default_arm.urdf`.
fn urdf_name(urdf: &str) -> String {
    if urdf == "default" {
        return "default_arm.urdf".to_string();
    }
    Path::new(urdf)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "arm.urdf".to_string())
}

impl RunObserver for McapLogger {
    fn on_sample(&mut self, sample: &Sample) -> Result<(), SimError> {
        let r = self.write_sample(sample);
        if let Err(e) = &r {
            self.error.get_or_insert_with(|| e.clone());
        }
        r
    }

    fn on_finish(&mut self, outcome: &Outcome, metrics: &Metrics) {
        if let Err(e) = self.finish(Some((outcome, metrics))) {
            self.error.get_or_insert(e);
        }
    }
}

#[cfg(test)]
mod tests;
