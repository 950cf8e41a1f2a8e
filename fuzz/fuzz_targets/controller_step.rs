//! Every controller kind fed arbitrary finite and non-finite measurements and references:
//! finite command within saturation, non-finite input flagged with u = 0 and no state change.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| diarc_sim::properties::fuzz_controller(data));
