//! A run killed hard (SIGKILL) leaves a log whose complete chunks `diarc inspect --partial`
//! reads: the recovered messages are exactly the first messages of a complete run of the same
//! (deterministic) scenario, and the loss stays within the documented bound (one flush interval
//! of simulated time plus the samples queued for the writer thread).

#![cfg(unix)]

mod cli_support;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use cli_support::diarc_in;
use diarc::sim::Scenario;
use diarc::sim::log::{FLUSH_EVERY_SIM_SECONDS, QUEUE_SAMPLES};

/// Long enough that the run is still going when the log reaches `KILL_AT_BYTES`.
const DURATION: &str = "duration=60";
/// Log size (bytes) at which the run is stopped: several complete chunks.
const KILL_AT_BYTES: u64 = 1_500_000;
/// Simulated time (s) the run may cover between SIGCONT and noticing the pending SIGINT.
const LATENCY_SIM_SECONDS: f64 = 0.5;

/// One message as logged: topic, sequence, log time (ns), JSON payload.
type Logged = (String, u32, u64, Vec<u8>);

/// The messages of `bytes` in file order, read by the `mcap` crate's streaming reader up to
/// its first error (an unfinished file ends in one); and whether it read to the end cleanly.
fn messages(bytes: &[u8]) -> (Vec<Logged>, bool) {
    let stream =
        mcap::MessageStream::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into())
            .unwrap();
    let mut out = Vec::new();
    for m in stream {
        match m {
            Ok(m) => out.push((
                m.channel.topic.clone(),
                m.sequence,
                m.log_time,
                m.data.into_owned(),
            )),
            Err(_) => return (out, false),
        }
    }
    (out, true)
}

/// `diarc run` of the test scenario in `dir`, logging to `log`, as a child process.
fn spawn_run(dir: &Path, log: &str) -> Child {
    Command::new(env!("CARGO_BIN_EXE_diarc"))
        .args(["run", "-q", "--out", log, "--set", DURATION])
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait until `path` holds at least `bytes` bytes; the child must still be running then.
fn wait_for_size(child: &mut Child, path: &Path, bytes: u64) {
    let started = Instant::now();
    while std::fs::metadata(path).map_or(0, |m| m.len()) < bytes {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before its log reached {bytes} bytes"
        );
        assert!(started.elapsed().as_secs() < 120, "the log does not grow");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(child.try_wait().unwrap().is_none(), "the run already ended");
}

fn signal(child: &Child, name: &str) {
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args([name, &pid])
            .status()
            .unwrap()
            .success()
    );
}

/// The complete run's messages and the logged sample period (s).
fn complete_run(dir: &Path) -> (Vec<Logged>, f64) {
    let out = diarc_in(dir, &["run", "-q", "--out", "full.mcap", "--set", DURATION]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let (full, clean) = messages(&std::fs::read(dir.join("full.mcap")).unwrap());
    assert!(clean && !full.is_empty());
    let mut s = Scenario::default();
    s.apply_override("duration", "60").unwrap();
    (full, s.control_period() * f64::from(s.logging.decimation))
}

/// The value of `key: N ...` on a line of `diarc inspect` output.
fn field(inspect: &str, prefix: &str) -> String {
    inspect
        .lines()
        .find(|l| l.trim_start().starts_with(prefix))
        .unwrap_or_else(|| panic!("no `{prefix}` in:\n{inspect}"))
        .to_string()
}

#[test]
fn a_hard_killed_run_leaves_a_readable_prefix_of_the_complete_run() {
    let dir = tempfile::tempdir().unwrap();
    let (full, _) = complete_run(dir.path());
    let log = dir.path().join("killed.mcap");
    let mut child = spawn_run(dir.path(), "killed.mcap");
    wait_for_size(&mut child, &log, KILL_AT_BYTES);
    child.kill().unwrap(); // SIGKILL: no handler, no flush, no footer
    let status = child.wait().unwrap();
    assert_eq!(
        std::os::unix::process::ExitStatusExt::signal(&status),
        Some(9)
    );
    let bytes = std::fs::read(&log).unwrap();

    // The plain reader refuses the file and points at --partial.
    let out = diarc_in(dir.path(), &["inspect", "killed.mcap"]);
    assert_eq!(out.code, 2);
    assert!(out.stderr.contains("--partial"), "{}", out.stderr);

    let out = diarc_in(dir.path(), &["inspect", "--partial", "killed.mcap"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let s = &out.stdout;
    assert!(s.contains("scenario: paper-constant"), "{s}");
    assert!(s.contains("outcome: not recorded"), "{s}");

    // An independent reader (the mcap crate, streaming, stopping at its first error).
    // (It may end cleanly: a kill between chunks leaves the file at a record boundary, the
    // next chunk still in the writer's buffers. What marks it unfinished is the missing footer.)
    let (recovered, _clean) = messages(&bytes);
    assert!(!recovered.is_empty());
    assert_eq!(recovered[..], full[..recovered.len()], "not a prefix");
    let total = recovered.len();
    let line = field(s, "channels:");
    assert!(line.contains(&format!("({total} messages,")), "{line}");
    let arm: Vec<&Logged> = recovered.iter().filter(|m| m.0 == "/arm/state").collect();
    let line = field(s, "/arm/state");
    assert!(line.contains(&format!(" {} messages", arm.len())), "{line}");
    let last_ns = recovered.iter().map(|m| m.2).max().unwrap();
    let line = field(s, "duration:");
    assert!(
        line.contains(&format!("to {:.6} s)", last_ns as f64 * 1e-9)),
        "{line}"
    );
    // Bytes ignored = the file after the last complete record: the chunk being written.
    let line = field(s, "truncated: no footer,");
    let ignored: usize = line.split_whitespace().nth(3).unwrap().parse().unwrap();
    assert!(ignored < bytes.len(), "{line}");
    // Whole samples only: a chunk closes after the last message of a sample.
    let samples = arm.len();
    for topic in ["/controller/internals", "/estimator"] {
        assert_eq!(recovered.iter().filter(|m| m.0 == topic).count(), samples);
    }
    eprintln!(
        "hard kill: {} of {} bytes read, {samples} samples recovered (t <= {:.3} s of 60 s, \
         {:.1} % of the complete run), {ignored} bytes ignored",
        bytes.len() - ignored,
        bytes.len(),
        last_ns as f64 * 1e-9,
        100.0 * total as f64 / full.len() as f64
    );
}

/// The loss of a kill: the log is frozen (SIGSTOP) as SIGKILL would leave it, then the run is
/// interrupted (SIGINT, SIGCONT) and says how far it got, an upper bound on where it was when
/// frozen; what the frozen file lacks is within the documented bound.
#[test]
fn the_loss_of_a_hard_kill_is_within_the_documented_bound() {
    let dir = tempfile::tempdir().unwrap();
    let (full, period) = complete_run(dir.path());
    let log = dir.path().join("frozen.mcap");
    let mut child = spawn_run(dir.path(), "frozen.mcap");
    wait_for_size(&mut child, &log, KILL_AT_BYTES);
    signal(&child, "-STOP");
    let stat = format!("/proc/{}/stat", child.id());
    let started = Instant::now();
    // Wait until the kernel reports it stopped (state T): no write can follow.
    while !std::fs::read_to_string(&stat)
        .map(|s| {
            s.rsplit(')')
                .next()
                .unwrap_or("")
                .trim_start()
                .starts_with('T')
        })
        .unwrap_or(false)
    {
        assert!(started.elapsed().as_secs() < 10, "the run did not stop");
        std::thread::sleep(Duration::from_millis(1));
    }
    let frozen = std::fs::read(&log).unwrap();
    signal(&child, "-INT");
    signal(&child, "-CONT");
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    // "diarc: interrupted at t = X s; ..." (X to 3 decimals).
    let reached: f64 = stderr
        .split("interrupted at t = ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{stderr}"));

    std::fs::write(dir.path().join("frozen-copy.mcap"), &frozen).unwrap();
    let out = diarc_in(dir.path(), &["inspect", "--partial", "frozen-copy.mcap"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    let (recovered, _) = messages(&frozen);
    assert_eq!(recovered[..], full[..recovered.len()], "not a prefix");
    let last = recovered.iter().map(|m| m.2).max().unwrap() as f64 * 1e-9;
    let samples = recovered.iter().filter(|m| m.0 == "/arm/state").count();
    // The structure behind the bound: what a kill leaves ends at a flush, and at this rate
    // (3.2 messages per sample, under FLUSH_EVERY_MESSAGES per 0.5 s) flushes come every
    // FLUSH_EVERY_SIM_SECONDS of simulated time, at the first sample at or past each multiple.
    let off = last - (last / FLUSH_EVERY_SIM_SECONDS).round() * FLUSH_EVERY_SIM_SECONDS;
    assert!(
        (-1e-9..=period + 1e-9).contains(&off),
        "the frozen file does not end at a flush: t = {last} s"
    );
    // Upper bound on the loss (reached >= the time when frozen; +0.0005 s for the rounding).
    // `reached` also holds what the run simulated between SIGCONT and noticing SIGINT: on a
    // loaded 2-core machine the signal thread can wait some milliseconds for a core, tens of
    // samples at this speed, so that latency gets an allowance of LATENCY_SIM_SECONDS.
    let loss = reached + 0.0005 - last;
    let bound = FLUSH_EVERY_SIM_SECONDS + QUEUE_SAMPLES as f64 * period;
    eprintln!(
        "frozen: {samples} samples recovered up to t = {last:.3} s, the run was at most at \
         t = {reached:.3} s: loss <= {loss:.3} s ({:.0} samples, {:.1} % of what was simulated \
         recovered), bound {bound:.3} s",
        loss / period,
        100.0 * last / reached
    );
    assert!(
        loss >= 0.0 && loss <= bound + LATENCY_SIM_SECONDS,
        "loss {loss} s > bound {bound} s + {LATENCY_SIM_SECONDS} s of signal latency"
    );
}
