//! Helpers of the CLI tests: run the built `diarc` binary and capture what it says.

#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

/// What a run of the binary produced.
pub struct Output {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `diarc args...` in `dir`.
pub fn diarc_in(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_diarc"))
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("the diarc binary runs");
    Output {
        code: out.status.code().expect("exited, not killed"),
        stdout: String::from_utf8(out.stdout).unwrap(),
        stderr: String::from_utf8(out.stderr).unwrap(),
    }
}

/// Run `diarc args...` in a fresh temporary folder (kept alive by the returned guard).
pub fn diarc(args: &[&str]) -> (tempfile::TempDir, Output) {
    let dir = tempfile::tempdir().unwrap();
    let out = diarc_in(dir.path(), args);
    (dir, out)
}

/// A run that diverges within about 0.1 s of simulated time: a PID with an absurd gain
/// drives a chamber pressure to its floor.
pub const DIVERGING: [&str; 6] = [
    "--set",
    "controller.kind=pid",
    "--set",
    "controller.pid.kp=[1e4,1e4,1e4]",
    "--set",
    "duration=1.0",
];
