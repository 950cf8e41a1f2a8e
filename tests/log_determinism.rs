//! Determinism of the log: the same scenario and seed give the same MCAP file byte for byte
//! (the log holds no wall-clock figure), and another seed gives another file.

mod cli_support;

use cli_support::diarc_in;

/// Run `diarc run` on 1 s of `paper-gaussian` with disturbance `seed` and return the log.
fn log_of(dir: &std::path::Path, seed: u64, name: &str) -> Vec<u8> {
    let out = diarc_in(
        dir,
        &[
            "run",
            "-q",
            "--scenario",
            "paper-gaussian",
            "--set",
            "duration=1.0",
            "--set",
            &format!("disturbance.seed={seed}"),
            "--out",
            name,
        ],
    );
    assert_eq!(out.code, 0, "{}", out.stderr);
    std::fs::read(dir.join(name)).unwrap()
}

#[test]
fn same_scenario_and_seed_write_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let a = log_of(dir.path(), 3, "a.mcap");
    let b = log_of(dir.path(), 3, "b.mcap");
    assert!(a.len() > 100_000, "{} bytes", a.len());
    assert!(
        a == b,
        "two runs of one seed differ ({} vs {} bytes)",
        a.len(),
        b.len()
    );
    let c = log_of(dir.path(), 4, "c.mcap");
    assert!(a != c, "another seed wrote the same log");
}
