//! The fuzz properties (`diarc_sim::properties` and `diarc_core::properties`, also the
//! cargo-fuzz targets in `fuzz/`) as a bounded proptest suite that runs in CI: 512 cases per
//! target, inputs derived from the seed corpora (the default URDF and scenario files, mutated)
//! and from raw bytes for the controller step and the excavator's four-bar bucket fields.

use diarc::sim::Scenario;
use diarc::sim::properties::{ScenarioInput, check_scenario, check_urdf, fuzz_controller};
use diarc_core::arm::DEFAULT_ARM_URDF;
use diarc_core::properties::fuzz_bucket_four_bar;
use proptest::prelude::*;

/// Text that looks like URDF, TOML and JSON pieces, so mutations reach past the syntax check.
fn token() -> impl Strategy<Value = String> {
    prop_oneof![
        "[-+]?[0-9]{0,3}(\\.[0-9]{0,3})?(e[-+]?[0-9]{1,3})?",
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("\"".to_string()),
        Just("<".to_string()),
        Just("/>".to_string()),
        Just("[".to_string()),
        Just("]".to_string()),
        Just("{".to_string()),
        Just("=".to_string()),
        Just("\n".to_string()),
        "[a-z_]{1,8}",
    ]
}

/// `text` with `n` byte ranges replaced by tokens (positions moved to char boundaries).
fn mutate(text: &str, edits: &[(usize, usize, String)]) -> String {
    let mut s = text.to_string();
    for (at, len, with) in edits {
        let mut a = at % (s.len() + 1);
        while !s.is_char_boundary(a) {
            a -= 1;
        }
        let mut b = (a + len).min(s.len());
        while !s.is_char_boundary(b) {
            b += 1;
        }
        s.replace_range(a..b, with);
    }
    s
}

fn edits() -> impl Strategy<Value = Vec<(usize, usize, String)>> {
    prop::collection::vec((any::<usize>(), 0usize..12, token()), 1..4)
}

proptest! {
    // A fixed seed keeps CI reproducible (set PROPTEST_RNG_SEED, and PROPTEST_CASES, to explore
    // further: a 20,000-case run found the two bugs fixed on 2026-12-13).
    #![proptest_config(ProptestConfig {
        cases: 512,
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            ProptestConfig::default().rng_seed
        } else {
            proptest::test_runner::RngSeed::Fixed(20_261_213)
        },
        ..ProptestConfig::default()
    })]

    #[test]
    fn urdf_loader_never_panics_and_names_the_field(e in edits()) {
        check_urdf(&mutate(DEFAULT_ARM_URDF, &e));
    }

    #[test]
    fn scenario_files_never_panic_and_say_where(
        name in prop::sample::select(diarc::sim::scenario::builtin_names_for(3)),
        e in edits(),
        json in any::<bool>(),
    ) {
        let toml_text = Scenario::builtin_toml(name).unwrap();
        if json {
            let text = Scenario::<3>::builtin(name).unwrap().to_json_string();
            check_scenario(ScenarioInput::Json, &mutate(&text, &e));
        } else {
            check_scenario(ScenarioInput::Toml, &mutate(toml_text, &e));
        }
    }

    #[test]
    fn overrides_never_panic_and_leave_a_failed_scenario_unchanged(
        lines in prop::collection::vec(
            ("(duration|truth\\.payload_mass|hydraulics\\.[a-z_]{3,20}|numerics\\.plant_step|controller\\.sample_time|disturbance\\.torque\\.[0-3]|truth\\.payload_changes|initial\\.q0)",
             token()),
            1..4),
    ) {
        let text: Vec<String> = lines.iter().map(|(p, v)| format!("{p}={v}")).collect();
        check_scenario(ScenarioInput::Overrides, &text.join("\n"));
    }

    #[test]
    fn every_controller_step_is_finite_saturated_and_flags_non_finite_input(
        bytes in prop::collection::vec(any::<u8>(), 0..1200),
    ) {
        fuzz_controller(&bytes);
    }

    #[test]
    fn four_bar_fields_through_the_hydraulics_parser_never_panic(
        bytes in prop::collection::vec(any::<u8>(), 0..120),
    ) {
        fuzz_bucket_four_bar(&bytes);
    }
}

/// The controller property's first byte turns the DIARC change detector on (bit 2) with each
/// threshold (bit 3) and response (bits 4-5): its settings validate, and with the low
/// threshold the fuzzed steps raise alarms, so the responses run under the property.
#[test]
fn the_controller_cases_cover_the_change_detector() {
    use diarc::core::control::{Controller, ControllerKind};
    use diarc::sim::properties::ControllerCase;
    let mut responses = std::collections::BTreeSet::new();
    for first in (0u8..=255).filter(|b| b & 0b11 == 0) {
        // 24 finite values a step (tag 7: nominal plus a small i16 offset), 64 steps.
        let mut bytes = vec![first];
        for i in 0..24 * 64usize {
            bytes.extend([7, (i * 37 % 251) as u8, 0]);
        }
        let case = ControllerCase::from_bytes(&bytes);
        assert_eq!(case.kind, ControllerKind::Diarc);
        let Some(d) = case.detection else {
            assert_eq!(first & 0b100, 0, "{first}");
            continue;
        };
        d.validate("change_detection").unwrap();
        responses.insert(format!("{:?}", d.response));
        fuzz_controller(&bytes);
        let mut c = case.controller();
        let alarms = case
            .steps
            .iter()
            .enumerate()
            .map(|(k, (m, r))| c.step(m, r, k as f64 * 1e-3).diagnostics.change_detections)
            .max()
            .unwrap_or(0);
        if d.threshold < 1.0 {
            assert!(alarms > 0, "byte {first}: no alarm");
        }
    }
    assert_eq!(responses.len(), 3, "{responses:?}");
}
