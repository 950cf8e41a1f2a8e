//! Bad input to `diarc`: one clear line on stderr naming the problem, exit code 2, no panic.

mod cli_support;

use cli_support::{diarc, diarc_in};

/// Assert exit code 2 and a single stderr line containing every `needle`.
fn assert_bad_input(out: &cli_support::Output, needles: &[&str]) {
    assert_eq!(out.code, 2, "stderr: {}", out.stderr);
    let lines: Vec<&str> = out.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line expected, got: {:?}", out.stderr);
    assert!(lines[0].starts_with("diarc: error: "), "{}", lines[0]);
    for n in needles {
        assert!(lines[0].contains(n), "`{n}` not in: {}", lines[0]);
    }
    assert!(!out.stderr.contains("panicked") && !out.stderr.contains("backtrace"));
}

#[test]
fn an_unknown_scenario_names_itself_and_the_built_ins() {
    let (_d, out) = diarc(&["run", "--no-log", "--scenario", "paper-nope"]);
    assert_bad_input(&out, &["paper-nope", "paper-constant", "paper-gaussian"]);
    let (_d, out) = diarc(&["scenario", "print", "paper-nope"]);
    assert_bad_input(&out, &["paper-nope"]);
}

#[test]
fn a_missing_scenario_file_names_the_file() {
    let (_d, out) = diarc(&["run", "--no-log", "--scenario", "missing.toml"]);
    assert_bad_input(&out, &["missing.toml"]);
}

#[test]
fn malformed_toml_is_located() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.toml"),
        "duration = 1.0\n[controller\nkind = 1\n",
    )
    .unwrap();
    let out = diarc_in(dir.path(), &["validate", "bad.toml"]);
    assert_bad_input(&out, &["TOML", "line 2"]);
    let out = diarc_in(dir.path(), &["run", "--no-log", "--scenario", "bad.toml"]);
    assert_bad_input(&out, &["TOML"]);
}

#[test]
fn an_unknown_key_is_named_with_its_path() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("typo.toml"),
        "[controller.gains]\nkk1 = [1.0, 2.0, 3.0]\n",
    )
    .unwrap();
    let out = diarc_in(dir.path(), &["validate", "typo.toml"]);
    assert_bad_input(&out, &["kk1"]);
    let (_d, out) = diarc(&["run", "--no-log", "--set", "controller.gains.kk1=1"]);
    assert_bad_input(&out, &["kk1"]);
}

#[test]
fn an_out_of_range_value_names_the_field_and_value() {
    let (_d, out) = diarc(&["run", "--no-log", "--set", "duration=-1"]);
    assert_bad_input(&out, &["duration", "-1"]);
    let (_d, out) = diarc(&["run", "--no-log", "--set", "logging.decimation=0"]);
    assert_bad_input(&out, &["logging.decimation"]);
}

#[test]
fn a_set_without_a_value_is_rejected() {
    let (_d, out) = diarc(&["run", "--no-log", "--set", "duration"]);
    assert_bad_input(&out, &["--set duration", "KEY.PATH=VALUE"]);
}

#[test]
fn unwritable_outputs_fail_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plain"), "a file, not a folder").unwrap();
    for flag in ["--out", "--summary", "--plot"] {
        let mut args = vec!["run", "--set", "duration=1.0", flag, "plain/x"];
        if flag != "--out" {
            args.push("--no-log");
        }
        let out = diarc_in(dir.path(), &args);
        assert_bad_input(&out, &["plain/x"]);
        assert!(
            out.stdout.is_empty(),
            "{flag}: the run should not have started"
        );
    }
}

#[test]
fn inspecting_a_file_that_is_not_mcap_fails_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("x.mcap"), "not an mcap file").unwrap();
    let out = diarc_in(dir.path(), &["inspect", "x.mcap"]);
    assert_bad_input(&out, &["x.mcap", "not a valid MCAP file"]);
    let out = diarc_in(dir.path(), &["inspect", "none.mcap"]);
    assert_bad_input(&out, &["none.mcap"]);
}

#[test]
fn a_valid_file_validates() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("ok.toml"),
        "name = \"short\"\nduration = 0.5\n",
    )
    .unwrap();
    let out = diarc_in(dir.path(), &["validate", "ok.toml"]);
    assert_eq!(out.code, 0, "{}", out.stderr);
    assert!(
        out.stdout.contains("ok.toml: ok") && out.stdout.contains("`short`"),
        "{}",
        out.stdout
    );
}

/// A command-line mistake caught by clap: one line, no usage dump, nothing on stdout.
fn assert_clap_error(args: &[&str], needles: &[&str]) {
    let (_d, out) = diarc(args);
    assert_bad_input(&out, needles);
    assert!(out.stdout.is_empty(), "{args:?}: stdout {:?}", out.stdout);
    assert!(
        !out.stderr.contains('\u{1b}'),
        "{args:?}: ANSI colours in {:?}",
        out.stderr
    );
    assert!(!out.stderr.contains("Usage:") || needles.contains(&"Usage:"));
}

#[test]
fn an_unknown_subcommand_is_one_line() {
    assert_clap_error(&["frobnicate"], &["frobnicate", "subcommand"]);
    assert_clap_error(&["scenario", "frob"], &["frob"]);
}

#[test]
fn an_unknown_flag_is_one_line() {
    assert_clap_error(&["run", "--frobnicate"], &["--frobnicate"]);
    assert_clap_error(&["inspect", "--frob", "x.mcap"], &["--frob"]);
}

#[test]
fn a_flag_without_its_value_is_one_line() {
    assert_clap_error(&["run", "--scenario"], &["--scenario", "value"]);
    assert_clap_error(&["run", "--set"], &["--set"]);
    assert_clap_error(&["inspect"], &["<FILE>", "required"]);
}

#[test]
fn conflicting_flags_are_one_line() {
    assert_clap_error(
        &["run", "--out", "x.mcap", "--no-log"],
        &["--out", "--no-log"],
    );
}

#[test]
fn a_missing_subcommand_names_the_usage() {
    assert_clap_error(&["scenario"], &["subcommand", "Usage:", "diarc scenario"]);
}

#[test]
fn help_and_version_still_print_on_stdout_and_exit_0() {
    for args in [&["--help"][..], &["run", "--help"], &["--version"]] {
        let (_d, out) = diarc(args);
        assert_eq!(out.code, 0, "{args:?}: {}", out.stderr);
        assert!(out.stderr.is_empty(), "{args:?}: {}", out.stderr);
        assert!(out.stdout.lines().count() >= 1, "{args:?}");
    }
    let (_d, out) = diarc(&["run", "--help"]);
    assert!(out.stdout.contains("--no-log") && out.stdout.contains("Usage:"));
    let (_d, out) = diarc(&["--version"]);
    assert_eq!(
        out.stdout.trim(),
        format!("diarc {}", env!("CARGO_PKG_VERSION"))
    );
}
