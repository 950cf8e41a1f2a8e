//! The MCAP log of a run: a [`McapLogger`] ([`RunObserver`](crate::observer::RunObserver)) streams every logged sample to
//! six JSON channels ([`CHANNELS`]) that Foxglove and the `mcap` readers understand, with the
//! scenario (TOML) and software version as metadata, the URDF as an attachment and on
//! [`ROBOT_DESCRIPTION_TOPIC`] (where Foxglove's URDF layer finds it), and the outcome and
//! metrics as metadata at the end.
//!
//! **Off the simulation thread.** The logger copies each sample into a preallocated batch of
//! [`BATCH_SAMPLES`] and hands full batches to a writer thread ([`BATCHES`] buffers circulate,
//! so at most [`QUEUE_SAMPLES`] samples are in flight and nothing is allocated per sample); the
//! thread serialises, compresses and writes. Batching keeps thread wake-ups to one per
//! [`BATCH_SAMPLES`] samples. The simulation only waits if the writer falls that far behind. The bytes written are the same as a synchronous writer's (same order, same chunks).
//! A write error is reported by the next [`RunObserver::on_sample`](crate::observer::RunObserver::on_sample) after the writer met it
//! (the run then stops, as for any observer error) and by [`McapLogger::close`].
//!
//! **Crash safety.** The current chunk is closed and the file flushed every
//! [`FLUSH_EVERY_MESSAGES`] messages or every [`FLUSH_EVERY_SIM_SECONDS`] of simulated time,
//! whichever comes first, so a killed process loses at most the messages since the last flush
//! (at most 0.5 s of simulated time, at most 2,500 messages) plus the samples still queued for
//! the writer (at most [`QUEUE_SAMPLES`]). Such a file has no summary or end magic;
//! [`read::LogInfo::read_partial`] (`diarc inspect --partial`, Python
//! `diarc.read_mcap(path, partial=True)`) reads its complete records ([`prefix`]), i.e.
//! everything up to the last flush. A run that diverges or is aborted is finished normally, and
//! so is a logger dropped without [`McapLogger::close`] (the drop waits for the writer).

mod file_sink;
mod json_out;
mod logger;
mod messages;
mod non_finite;
pub mod prefix;
pub mod read;
pub mod read_any;
mod read_error;
mod read_fields;
pub mod read_record;
mod schemas;
mod view_messages;

pub use messages::{Time, nanos};

pub use logger::McapLogger;

use crate::scenario::Scenario;
use crate::signals::DataChannel;
use diarc_core::sizes::{Joints, ParamSize};

/// Topics and schema names of the log, in channel order: the three data channels (every logged
/// sample), the two 3D-view channels ([`VIEW_RATE_HZ`]) and the URDF (one message at t = 0).
pub const CHANNELS: [(&str, &str); 6] = [
    data_channel(DataChannel::ArmState),
    data_channel(DataChannel::ControllerInternals),
    data_channel(DataChannel::Estimator),
    ("/joint_states", "foxglove.JointStates"),
    ("/tf", "foxglove.FrameTransforms"),
    (ROBOT_DESCRIPTION_TOPIC, ROBOT_DESCRIPTION_SCHEMA),
];

/// A data channel's `(topic, schema name)`, defined with its signals in [`crate::signals`].
const fn data_channel(c: DataChannel) -> (&'static str, &'static str) {
    (c.topic(), c.schema())
}

/// Index in [`CHANNELS`] of the first 3D-view channel (`/joint_states`); the ones before it are
/// the data channels.
pub const FIRST_VIEW_CHANNEL: usize = DataChannel::ALL.len();
/// Index in [`CHANNELS`] of the URDF channel.
pub const ROBOT_DESCRIPTION_CHANNEL: usize = 5;

/// The URDF's topic: the one Foxglove's URDF layer subscribes to by name.
///
/// What Foxglove reads (checked 2026-12-17): the last open-source Foxglove Studio and its fork
/// Lichtblick (`packages/suite-base/src/panels/ThreeDeeRender/renderables/Urdfs.ts`) subscribe
/// to the topic `/robot_description` whatever its schema and load the string field `data` of
/// its last message as URDF; a custom URDF layer with `sourceType: "topic"` offers the topics
/// whose schema is `std_msgs/String` or `std_msgs/msg/String` (`URDF_TOPIC_SCHEMAS` there).
/// An MCAP attachment is never read by that layer.
pub const ROBOT_DESCRIPTION_TOPIC: &str = "/robot_description";
/// The URDF channel's schema name: ROS 2's `std_msgs/msg/String` (one string field `data`),
/// encoded as JSON with a JSON schema.
pub const ROBOT_DESCRIPTION_SCHEMA: &str = "std_msgs/msg/String";

/// Rate of the 3D-view channels `/joint_states` and `/tf` (Hz): they are written at every
/// `view_every`-th logged sample (see [`view_every`]) and at the final one, which is plenty for
/// Foxglove's 3D panel and halves the log's volume; the data channels get every logged sample.
pub const VIEW_RATE_HZ: f64 = 100.0;
/// Channel metadata key: the channel gets every n-th logged sample (and the last).
pub const EVERY_NTH_LOGGED_SAMPLE: &str = "every_nth_logged_sample";

/// The view channels' stride in logged samples for `scenario` (>= 1).
pub fn view_every<const N: usize, const P: usize>(scenario: &Scenario<N, P>) -> u64
where
    Joints<N>: ParamSize<P>,
{
    let logged_period = scenario.control_period() * f64::from(scenario.logging.decimation);
    ((1.0 / (VIEW_RATE_HZ * logged_period)).round() as u64).max(1)
}

/// Close a chunk after this many messages at most.
pub const FLUSH_EVERY_MESSAGES: u64 = 2_500;
/// Close a chunk after this much simulated time at most (s).
pub const FLUSH_EVERY_SIM_SECONDS: f64 = 0.5;
/// Samples per batch handed to the writer thread.
pub const BATCH_SAMPLES: usize = 64;
/// Batch buffers circulating between the simulation and the writer thread.
pub const BATCHES: usize = 4;
/// Most samples in flight between the simulation and the file (the batches' capacity).
pub const QUEUE_SAMPLES: usize = BATCH_SAMPLES * BATCHES;
/// The `library` string written in the MCAP header.
pub const LIBRARY: &str = concat!("diarc/", env!("CARGO_PKG_VERSION"));

#[cfg(test)]
mod read_tests;
#[cfg(test)]
mod schema_check;
#[cfg(test)]
mod table_tests;
#[cfg(test)]
mod tests;
