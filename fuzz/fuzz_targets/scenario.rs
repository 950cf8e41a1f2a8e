//! Any text as a TOML or JSON scenario or as `--set` overrides (the first byte picks):
//! no panic, errors that say where, accepted scenarios that round-trip and build.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| diarc_sim::properties::fuzz_scenario_bytes(data));
