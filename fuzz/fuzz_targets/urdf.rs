//! Any text as a URDF: no panic, typed errors that name the element (see
//! `diarc_sim::properties::check_urdf`).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        diarc_sim::properties::check_urdf(text);
    }
});
