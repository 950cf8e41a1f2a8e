//! The record of a run read back from its log: every sample from its three data messages, each
//! signal of `Sample::<N, P>::SIGNALS` from its field (`log::read_fields`), with the log's
//! metadata (the `scenario` TOML, the `outcome`). Chunk CRCs are validated. An unfinished log
//! (a killed run) is read, with `partial`, up to its last complete record
//! ([`complete_prefix`]). [`LoggedRun<N, P>`] reads a log of an arm of `N` joints;
//! [`AnyLoggedRun`](super::read_any::AnyLoggedRun) one of any arm, its scenario deciding `N`.

use std::collections::BTreeMap;

use diarc_core::sizes::{Joints, ParamSize};
use mcap::read::{ChunkFlattener, Options};
use mcap::records::Record as McapRecord;
use serde_json::Value;

use super::prefix::complete_prefix;
pub use super::read_error::LogReadError;
use super::read_fields::read_field;
pub use super::read_fields::{non_finite, number_field};
use crate::AnyScenario;
use crate::record::{Record, Sample};
use crate::scenario::Scenario;
use crate::signals::DataChannel;

/// What a log of an arm of `N` joints holds of its run.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedRun<const N: usize = 3, const P: usize = 4> {
    /// The scenario, from the `scenario` metadata.
    pub scenario: Scenario<N, P>,
    /// The samples, from the data channels.
    pub record: Record<N, P>,
    /// Every metadata record by name (a later record of a name replaces an earlier one).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// For an unfinished log read with `partial`, the bytes after its last complete record;
    /// `None` for a finished log.
    pub ignored_bytes: Option<usize>,
}

/// One data channel's messages, parsed, per channel in channel order.
type ChannelMessages = [Vec<Value>; DataChannel::ALL.len()];

/// A log's records before its samples are sized: the data messages, the metadata.
pub(super) struct RawLog {
    messages: ChannelMessages,
    metadata: BTreeMap<String, BTreeMap<String, String>>,
    ignored_bytes: Option<usize>,
}

impl RawLog {
    /// Read a log held in memory. An unfinished one (no footer) is an error unless `partial`.
    pub(super) fn from_bytes(bytes: &[u8], partial: bool) -> Result<Self, LogReadError> {
        let prefix = complete_prefix(bytes)?;
        if !prefix.finished && !partial {
            return Err("the file is unfinished (no footer; a killed run?)".into());
        }
        let mut options = Options::ValidateChunkCrcs.into();
        if !prefix.finished {
            options |= Options::IgnoreEndMagic;
        }
        let records = ChunkFlattener::new_with_options(&bytes[..prefix.end], options)
            .map_err(|e| e.to_string())?;
        let mut channels: BTreeMap<u16, DataChannel> = BTreeMap::new();
        let mut messages: ChannelMessages = Default::default();
        let mut metadata = BTreeMap::new();
        for record in records {
            match record.map_err(|e| e.to_string())? {
                McapRecord::Channel(c) => {
                    if let Some(d) = DataChannel::ALL.into_iter().find(|d| d.topic() == c.topic) {
                        channels.insert(c.id, d);
                    }
                }
                McapRecord::Message { header, data } => {
                    if let Some(&d) = channels.get(&header.channel_id) {
                        let v = serde_json::from_slice(&data)
                            .map_err(|e| format!("{} message: {e}", d.topic()))?;
                        messages[d.index()].push(v);
                    }
                }
                McapRecord::Metadata(m) => {
                    metadata.insert(m.name, m.metadata);
                }
                _ => {}
            }
        }
        if prefix.finished {
            mcap::Summary::read(bytes).map_err(|e| e.to_string())?;
        }
        Ok(Self {
            messages,
            metadata,
            ignored_bytes: (!prefix.finished).then(|| prefix.ignored(bytes.len())),
        })
    }

    /// The embedded scenario's TOML text.
    fn scenario_toml(&self) -> Result<&str, LogReadError> {
        self.metadata
            .get("scenario")
            .and_then(|m| m.get("toml"))
            .map(String::as_str)
            .ok_or_else(|| "no `toml` in the `scenario` metadata".into())
    }

    /// The embedded scenario, of any arm.
    pub(super) fn any_scenario(&self) -> Result<AnyScenario, LogReadError> {
        AnyScenario::from_toml_str(self.scenario_toml()?)
            .map_err(|e| format!("embedded scenario: {e}").into())
    }
}

impl<const N: usize, const P: usize> LoggedRun<N, P>
where
    Joints<N>: ParamSize<P>,
{
    /// Read a log of an arm of `N` joints held in memory. An unfinished one (no footer) is an
    /// error unless `partial`; so is a log whose scenario is of another joint count
    /// ([`LogReadError::JointCount`]) and a message whose array lengths do not match the
    /// samples' sizes ([`LogReadError::WrongSize`], naming the sample, channel and field).
    pub fn from_bytes(bytes: &[u8], partial: bool) -> Result<Self, LogReadError> {
        let raw = RawLog::from_bytes(bytes, partial)?;
        let any = raw.any_scenario()?;
        if any.joint_count() != N {
            return Err(LogReadError::JointCount {
                scenario: any.name().to_string(),
                found: any.joint_count(),
                expected: N,
            });
        }
        let scenario = Scenario::<N, P>::from_toml_str(raw.scenario_toml()?)
            .map_err(|e| format!("embedded scenario: {e}"))?;
        Self::from_raw(scenario, raw)
    }

    /// The run of `scenario` (the log's, of `N` joints) from the log's records.
    pub(super) fn from_raw(scenario: Scenario<N, P>, raw: RawLog) -> Result<Self, LogReadError> {
        Ok(Self {
            scenario,
            record: samples(&raw.messages)?,
            metadata: raw.metadata,
            ignored_bytes: raw.ignored_bytes,
        })
    }
}

/// The samples from the data channels' messages (one per channel and sample).
fn samples<const N: usize, const P: usize>(
    messages: &ChannelMessages,
) -> Result<Record<N, P>, LogReadError> {
    let count = messages[0].len();
    if messages.iter().any(|m| m.len() != count) {
        let counts: Vec<String> = DataChannel::ALL
            .iter()
            .zip(messages)
            .map(|(d, m)| format!("{} {}", m.len(), d.topic()))
            .collect();
        return Err(format!("unequal message counts: {}", counts.join(", ")).into());
    }
    let mut record = Record::with_capacity(count);
    let [arm, internals, estimator] = messages;
    for (k, ((a, c), e)) in arm.iter().zip(internals).zip(estimator).enumerate() {
        record.push(sample([a, c, e]).map_err(|m| m.at_sample(k))?);
    }
    Ok(record)
}

/// One sample of an arm of `N` joints from its data messages (in channel order).
pub fn sample<const N: usize, const P: usize>(
    messages: [&Value; DataChannel::ALL.len()],
) -> Result<Sample<N, P>, LogReadError> {
    let mut s = Sample::<N, P>::default();
    for signal in &Sample::<N, P>::SIGNALS {
        read_field(signal, messages[signal.channel.index()], &mut s)?;
    }
    // Not logged: the controller's error from the measured angles; the true one stands in.
    s.diagnostics.z1 = s.z1;
    Ok(s)
}
