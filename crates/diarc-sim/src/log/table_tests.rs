//! The log against the signal table: every message validates against its channel's schema, and
//! every signal of every sample reads back bit for bit.

use std::collections::BTreeMap;
use std::path::Path;

use super::read_record::LoggedRun;
use super::schema_check::validate;
use super::schemas::data_channel;
use super::*;
use crate::Simulation;
use crate::observer::RunObserver;
use crate::record::{Record, Sample};
use crate::signals::{DataChannel, SIGNALS, Sizes, Value};

/// A short paper-gaussian run (measurement noise and a random disturbance, so the controller's
/// signals are not round numbers), its last sample given a NaN and infinities (as a diverging
/// run's last sample has), logged to `path`. Returns what was logged.
fn log_run_with_a_non_finite_end(path: &Path) -> Record {
    let mut s = Scenario::<3>::builtin("paper-gaussian").unwrap();
    s.apply_overrides([("duration", "0.2"), ("logging.decimation", "1")])
        .unwrap();
    let r = Simulation::new(s.clone())
        .unwrap()
        .run_scenario(&mut ())
        .unwrap();
    let mut samples = r.record.samples().to_vec();
    let last = samples.last_mut().unwrap();
    last.q[1] = f64::NAN;
    last.diagnostics.pld[0] = f64::NEG_INFINITY;
    last.diagnostics.gamma_min_eigenvalue = f64::INFINITY;
    last.theta_true[2] = f64::NAN;
    let mut log = McapLogger::create(path, &s).unwrap();
    let mut record = Record::with_capacity(samples.len());
    for sample in samples {
        log.on_sample(&sample).unwrap();
        record.push(sample);
    }
    log.on_finish(&r.outcome, &r.metrics);
    log.close().unwrap();
    record
}

/// Every message of the log at `path` by topic, with its channel's schema.
fn messages_by_topic(path: &Path) -> BTreeMap<String, (serde_json::Value, Vec<serde_json::Value>)> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, (serde_json::Value, Vec<serde_json::Value>)> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let schema = m
            .channel
            .schema
            .as_ref()
            .expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        let entry = out
            .entry(m.channel.topic.clone())
            .or_insert_with(|| (serde_json::from_slice(&schema.data).unwrap(), Vec::new()));
        entry.1.push(serde_json::from_slice(&m.data).unwrap());
    }
    out
}

/// Every message of `by_topic` (from [`messages_by_topic`]) is valid against its schema.
fn assert_every_message_valid(
    by_topic: &BTreeMap<String, (serde_json::Value, Vec<serde_json::Value>)>,
) {
    for (topic, (schema, messages)) in by_topic {
        for (k, m) in messages.iter().enumerate() {
            if let Err(e) = validate(schema, m) {
                panic!("{topic} message {k}: {e}");
            }
        }
    }
}

#[test]
fn every_channel_schema_validates_every_message_of_a_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let record = log_run_with_a_non_finite_end(&path);
    let by_topic = messages_by_topic(&path);
    assert_eq!(by_topic.len(), CHANNELS.len());
    assert_every_message_valid(&by_topic);
    // The data channels: one message per sample, the last one with its `non_finite` list.
    for channel in DataChannel::ALL {
        let messages = &by_topic[channel.topic()].1;
        assert_eq!(messages.len(), record.len(), "{}", channel.topic());
        assert!(messages.last().unwrap().get("non_finite").is_some());
    }
}

#[test]
fn a_message_off_its_schema_fails_the_check() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    log_run_with_a_non_finite_end(&path);
    let by_topic = messages_by_topic(&path);
    let (schema, messages) = &by_topic["/arm/state"];
    let mut short_q = messages[0].clone();
    short_q["q"].as_array_mut().unwrap().pop();
    assert!(validate(schema, &short_q).unwrap_err().contains("$.q"));
    let mut renamed = messages[0].clone();
    renamed["u_unsaturated"] = renamed["u"].clone();
    assert!(
        validate(schema, &renamed)
            .unwrap_err()
            .contains("u_unsaturated")
    );
}

/// Whether two values of a signal are the same bits (a NaN's payload and sign included).
fn same_bits(a: Value<'_>, b: Value<'_>) -> bool {
    match (a, b) {
        (Value::Numbers(a), Value::Numbers(b)) => {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
        }
        (a, b) => a == b,
    }
}

#[test]
fn every_signal_round_trips_bit_for_bit_through_a_log() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let logged = log_run_with_a_non_finite_end(&path);
    let read = LoggedRun::<3>::from_bytes(&std::fs::read(&path).unwrap(), false).unwrap();
    assert_eq!(read.ignored_bytes, None);
    assert_eq!(read.record.len(), logged.len());
    for (k, (a, b)) in logged
        .samples()
        .iter()
        .zip(read.record.samples())
        .enumerate()
    {
        for signal in &SIGNALS {
            let (x, y) = (signal.value(a), signal.value(b));
            assert!(
                same_bits(x, y),
                "sample {k}, {}: {x:?} != {y:?}",
                signal.name
            );
        }
    }
    // The one field that is not a signal: the reader fills in the true error.
    let last: &Sample = read.record.last().unwrap();
    assert_eq!(last.diagnostics.z1, last.z1);
}

#[test]
fn a_sample_with_a_wrong_array_length_is_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    log_run_with_a_non_finite_end(&path);
    let by_topic = messages_by_topic(&path);
    let mut messages = DataChannel::ALL.map(|c| by_topic[c.topic()].1[0].clone());
    messages[0]["p_rod"]
        .as_array_mut()
        .unwrap()
        .push(1.0.into());
    let [a, c, e] = &messages;
    let error = super::read_record::sample::<3, 4>([a, c, e]).unwrap_err();
    let joints = Sample::<3>::default().sizes().joints;
    assert_eq!(
        error.to_string(),
        format!(
            "sample 0: `p_rod` on /arm/state has {} values, but the log's scenario is of a \
             {joints}-joint arm, which gives it {joints}",
            joints + 1
        )
    );
}

#[test]
fn the_data_schemas_are_sized_by_the_model() {
    for joints in 1..=6 {
        let sizes = Sizes::for_joints(joints);
        for channel in DataChannel::ALL {
            let schema = data_channel(channel, sizes);
            for signal in channel.signals() {
                let field = &schema["properties"][signal.name];
                if field["type"] == "array" {
                    let n = signal.len(sizes) as u64;
                    assert_eq!(field["minItems"], n, "{} for N = {joints}", signal.name);
                    assert_eq!(field["maxItems"], n, "{} for N = {joints}", signal.name);
                }
            }
        }
        let torques = data_channel(DataChannel::Estimator, sizes)["description"].to_string();
        assert!(torques.contains(&format!("Tn{joints} (N m)")), "{torques}");
        assert!(!torques.contains(&format!("Tn{}", joints + 1)), "{torques}");
    }
}

#[test]
fn a_four_joint_log_has_schemas_and_messages_sized_to_its_arm() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("excavator.mcap");
    let mut s = Scenario::<4, 5>::builtin("excavator-constant").unwrap();
    s.apply_overrides([("duration", "0.1")]).unwrap();
    let sim = Simulation::new(s).unwrap();
    let mut log = McapLogger::create(&path, sim.scenario()).unwrap();
    let r = sim.run_scenario(&mut log).unwrap();
    log.close().unwrap();
    let by_topic = messages_by_topic(&path);
    assert_eq!(by_topic.len(), CHANNELS.len());
    assert_every_message_valid(&by_topic);
    let arm = &by_topic["/arm/state"];
    assert_eq!(arm.1.len(), r.record.len());
    assert_eq!(arm.0["properties"]["q"]["minItems"], 4);
    assert_eq!(arm.1[0]["q"].as_array().unwrap().len(), 4);
    let estimator = &by_topic["/estimator"].1[0];
    assert_eq!(estimator["theta_hat"].as_array().unwrap().len(), 5);
    // A 3-joint schema would refuse these messages: the check sees the size.
    let paper = data_channel(DataChannel::ArmState, Sizes::for_joints(3));
    assert!(validate(&paper, &arm.1[0]).is_err());
    let joints: Vec<&str> = by_topic["/joint_states"].1[0]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j["name"].as_str().unwrap())
        .collect();
    assert_eq!(joints, ["swing", "boom", "stick", "bucket"]);
}
