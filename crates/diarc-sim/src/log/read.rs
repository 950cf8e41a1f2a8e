//! Reading a log back (for `diarc inspect` and tests): one pass over every record with chunk
//! CRCs validated (attachment CRCs are always checked), collecting channels, message counts,
//! times, metadata and attachment names. An unfinished log (a killed run) can be read in
//! `partial` mode: its complete records ([`complete_prefix`]), nothing after them.

use std::collections::BTreeMap;
use std::path::Path;

use mcap::read::{ChunkFlattener, Options};
use mcap::records::Record;

use super::prefix::complete_prefix;
use crate::error::SimError;

/// One channel of a log.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Schema name (empty if none).
    pub schema: String,
    /// Message encoding.
    pub encoding: String,
    /// Messages on it.
    pub messages: u64,
    /// First and last log time (ns), if any message.
    pub time_range: Option<(u64, u64)>,
}

/// What a log holds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LogInfo {
    /// The `library` field of the header.
    pub library: String,
    /// Channels by id.
    pub channels: BTreeMap<u16, ChannelInfo>,
    /// Metadata records by name (a later record of the same name replaces an earlier one).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Attachments: name, media type and size (bytes).
    pub attachments: Vec<(String, String, usize)>,
    /// The text of the first XML attachment: the URDF of the run's arm.
    pub urdf: Option<String>,
    /// Chunks, from the summary's statistics (`None` for a finished file without one); for an
    /// unfinished file read with `partial`, the complete chunks.
    pub chunks: Option<u32>,
    /// Whether the file is unfinished (no footer and end magic; only read with `partial`).
    pub truncated: bool,
    /// Bytes after the last complete record, left unread (0 for a finished file).
    pub ignored_bytes: usize,
}

impl LogInfo {
    /// Read and check `path` (it must be a complete MCAP file: magic at both ends, valid CRCs).
    pub fn read(path: &Path) -> Result<Self, SimError> {
        Self::read_with(path, false)
    }

    /// Read `path`, finished or not (see [`Self::from_bytes`] with `partial`).
    pub fn read_partial(path: &Path) -> Result<Self, SimError> {
        Self::read_with(path, true)
    }

    fn read_with(path: &Path, partial: bool) -> Result<Self, SimError> {
        let bytes = std::fs::read(path).map_err(|e| SimError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_bytes(&bytes, partial).map_err(|message| SimError::Io {
            path: path.display().to_string(),
            message: format!("not a valid MCAP file: {message}"),
        })
    }

    /// Read an MCAP file held in memory; `partial` also accepts a file without its end (as left
    /// by a killed process): every complete record up to the first incomplete one is read (and
    /// must be valid: a damaged chunk is still an error), [`Self::truncated`] is set and
    /// [`Self::ignored_bytes`] counts the bytes left after it. A finished file reads the same
    /// either way.
    pub fn from_bytes(bytes: &[u8], partial: bool) -> Result<Self, String> {
        let mut info = Self::default();
        let mut options = Options::ValidateChunkCrcs.into();
        let mut readable = bytes;
        if partial {
            let prefix = complete_prefix(bytes)?;
            if !prefix.finished {
                options |= Options::IgnoreEndMagic;
                readable = &bytes[..prefix.end];
                info.truncated = true;
                info.ignored_bytes = prefix.ignored(bytes.len());
                info.chunks = Some(prefix.chunks);
            }
        }
        let mut schemas = BTreeMap::new();
        let records =
            ChunkFlattener::new_with_options(readable, options).map_err(|e| e.to_string())?;
        for record in records {
            match record.map_err(|e| e.to_string())? {
                Record::Header(h) => info.library = h.library,
                Record::Channel(c) => {
                    // A schema precedes the channels that use it (MCAP spec).
                    let schema = schemas.get(&c.schema_id).cloned().unwrap_or_default();
                    info.channels.entry(c.id).or_insert(ChannelInfo {
                        topic: c.topic,
                        schema,
                        encoding: c.message_encoding,
                        messages: 0,
                        time_range: None,
                    });
                }
                Record::Schema { header, .. } => {
                    schemas.insert(header.id, header.name);
                }
                Record::Message { header, .. } => {
                    let ch = info.channels.get_mut(&header.channel_id).ok_or_else(|| {
                        format!("message on unknown channel {}", header.channel_id)
                    })?;
                    ch.messages += 1;
                    let t = header.log_time;
                    ch.time_range = Some(match ch.time_range {
                        None => (t, t),
                        Some((a, b)) => (a.min(t), b.max(t)),
                    });
                }
                Record::Metadata(m) => {
                    info.metadata.insert(m.name, m.metadata);
                }
                Record::Attachment { header, data, .. } => {
                    if info.urdf.is_none() && header.media_type == "application/xml" {
                        info.urdf = Some(String::from_utf8_lossy(&data).into_owned());
                    }
                    info.attachments
                        .push((header.name, header.media_type, data.len()));
                }
                _ => {}
            }
        }
        if !info.truncated {
            let summary = mcap::Summary::read(bytes).map_err(|e| e.to_string())?;
            info.chunks = summary.and_then(|s| s.stats).map(|s| s.chunk_count);
        }
        Ok(info)
    }

    /// Messages on `topic` (0 if there is no such channel).
    pub fn count(&self, topic: &str) -> u64 {
        self.channels
            .values()
            .filter(|c| c.topic == topic)
            .map(|c| c.messages)
            .sum()
    }

    /// First and last log time over all channels (ns).
    pub fn time_range(&self) -> Option<(u64, u64)> {
        self.channels
            .values()
            .filter_map(|c| c.time_range)
            .reduce(|(a, b), (c, d)| (a.min(c), b.max(d)))
    }

    /// The embedded scenario's name, if the log has the `scenario` metadata.
    pub fn scenario_name(&self) -> Option<&str> {
        self.metadata
            .get("scenario")?
            .get("name")
            .map(String::as_str)
    }
}
