//! `diarc inspect FILE`: what a log holds, read with chunk CRC validation.

use std::path::Path;

use super::CliError;
use crate::log::read::LogInfo;

/// Print the channels, counts, duration, embedded scenario, outcome and attachments.
pub fn inspect(path: &Path) -> Result<u8, CliError> {
    let info = LogInfo::read(path)?;
    println!("{}: MCAP written by {}", path.display(), info.library);
    if let Some(name) = info.scenario_name() {
        println!("scenario: {name}");
    }
    if let Some(sw) = info.metadata.get("software") {
        let get = |k: &str| sw.get(k).map(String::as_str).unwrap_or("?");
        println!("software: {} {}", get("name"), get("version"));
    }
    match info.time_range() {
        Some((a, b)) => println!(
            "duration: {:.6} s ({:.6} s to {:.6} s)",
            (b - a) as f64 * 1e-9,
            a as f64 * 1e-9,
            b as f64 * 1e-9
        ),
        None => println!("duration: no messages"),
    }
    let total: u64 = info.channels.values().map(|c| c.messages).sum();
    println!(
        "channels: {} ({} messages, {} chunks)",
        info.channels.len(),
        total,
        info.chunks.unwrap_or(0)
    );
    for c in info.channels.values() {
        println!(
            "  {:<24} {:>8} messages  {} ({})",
            c.topic, c.messages, c.schema, c.encoding
        );
    }
    match info.metadata.get("outcome") {
        Some(o) => println!(
            "outcome: {}",
            o.get("message").map(String::as_str).unwrap_or("?")
        ),
        None => println!("outcome: not recorded (the run did not finish)"),
    }
    let metadata: Vec<&str> = info.metadata.keys().map(String::as_str).collect();
    println!("metadata: {}", metadata.join(", "));
    for (name, media, size) in &info.attachments {
        println!("attachment: {name} ({media}, {size} bytes)");
    }
    Ok(0)
}
