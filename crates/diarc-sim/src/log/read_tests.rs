//! Reading back logs of an arm of any joint count ([`AnyLoggedRun`], [`LoggedRun<N, P>`]):
//! the excavator's 4-joint log bit for bit, an unfinished one up to its last flush, and
//! messages sized for another arm than the scenario's refused naming the channel, field and
//! both sizes.

use std::collections::BTreeMap;
use std::io::Cursor;

use super::messages::{DataMessage, Time};
use super::read_any::AnyLoggedRun;
use super::read_record::{LogReadError, LoggedRun};
use super::*;
use crate::Simulation;
use crate::observer::RunObserver;
use crate::record::Sample;
use crate::signals::{Access, DataChannel, Value};

/// The excavator's constant-disturbance scenario, `duration` s long, every sample logged.
fn excavator(duration: &str) -> Scenario<4, 5> {
    let mut s = Scenario::<4, 5>::builtin("excavator-constant").unwrap();
    s.apply_overrides([("duration", duration), ("logging.decimation", "1")])
        .unwrap();
    s
}

/// Whether two samples hold the same bits in every signal (NaN payloads included).
fn same_bits<const N: usize, const P: usize>(a: &Sample<N, P>, b: &Sample<N, P>) -> bool {
    Sample::<N, P>::SIGNALS
        .iter()
        .all(|signal| match (signal.value(a), signal.value(b)) {
            (Value::Numbers(x), Value::Numbers(y)) => {
                x.iter().zip(y).all(|(x, y)| x.to_bits() == y.to_bits())
            }
            (x, y) => x == y,
        })
}

#[test]
fn a_four_joint_log_reads_back_bit_for_bit_as_its_arm() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("excavator.mcap");
    let sim = Simulation::new(excavator("0.05")).unwrap();
    let mut log = McapLogger::create(&path, sim.scenario()).unwrap();
    let run = sim.run_scenario(&mut log).unwrap();
    log.close().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let any = AnyLoggedRun::from_bytes(&bytes, false).unwrap();
    assert_eq!((any.joint_count(), any.len()), (4, run.record.len()));
    assert_eq!(any.ignored_bytes(), None);
    assert_eq!(any.metadata()["outcome"]["status"], "completed");
    let AnyLoggedRun::J4(read) = any else {
        panic!("a 4-joint log read as {} joints", any.joint_count());
    };
    assert_eq!(&read.scenario, sim.scenario());
    for (k, (a, b)) in run
        .record
        .samples()
        .iter()
        .zip(read.record.samples())
        .enumerate()
    {
        assert!(same_bits(a, b), "sample {k}");
    }
    // The same read for a fixed N; another N is refused, naming both counts.
    assert_eq!(LoggedRun::<4, 5>::from_bytes(&bytes, false).unwrap(), read);
    assert_eq!(
        LoggedRun::<3>::from_bytes(&bytes, false).unwrap_err(),
        LogReadError::JointCount {
            scenario: "excavator-constant".to_string(),
            found: 4,
            expected: 3,
        }
    );
}

/// A 4-joint sample whose every number is distinct (`k` and the position in the sample).
fn numbered_sample(k: usize) -> Sample<4, 5> {
    let mut s = Sample::<4, 5>::default();
    let mut next = (0..).map(|i| k as f64 + f64::from(i) / 64.0);
    for signal in &Sample::<4, 5>::SIGNALS {
        if let Access::Numbers { get_mut, .. } = signal.access {
            get_mut(&mut s)
                .iter_mut()
                .for_each(|x| *x = next.next().unwrap());
        }
    }
    s.t = k as f64 * 1e-3;
    s.diagnostics.z1 = s.z1;
    s
}

#[test]
fn an_unfinished_four_joint_log_reads_up_to_its_last_flush() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("excavator.mcap");
    let s = excavator("2.0");
    let mut log = McapLogger::create(&path, &s).unwrap();
    let samples: Vec<Sample<4, 5>> = (0..1200).map(numbered_sample).collect();
    for sample in &samples {
        log.on_sample(sample).unwrap();
    }
    log.sync().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert!(AnyLoggedRun::from_bytes(&bytes, false).is_err());
    let AnyLoggedRun::J4(read) = AnyLoggedRun::from_bytes(&bytes, true).unwrap() else {
        panic!("not read as 4 joints");
    };
    // A chunk closes every 0.5 s of simulated time: samples 0..=1000 are in closed chunks.
    assert_eq!(read.record.len(), 1001);
    assert!(read.ignored_bytes.unwrap() > 0);
    for (k, (a, b)) in samples.iter().zip(read.record.samples()).enumerate() {
        assert!(same_bits(a, b), "sample {k}");
    }
    log.close().unwrap();
}

/// A finished log in memory: the `scenario` metadata of `scenario_toml` and one message per
/// data channel of `sample` (of `N` joints, whatever the scenario's arm).
fn log_of<const N: usize, const P: usize>(scenario_toml: String, sample: &Sample<N, P>) -> Vec<u8> {
    let mut w = mcap::Writer::new(Cursor::new(Vec::new())).unwrap();
    let metadata = BTreeMap::from([("toml".to_string(), scenario_toml)]);
    w.write_metadata(&mcap::records::Metadata {
        name: "scenario".to_string(),
        metadata,
    })
    .unwrap();
    for channel in DataChannel::ALL {
        let id = w
            .add_channel(0, channel.topic(), "json", &BTreeMap::new())
            .unwrap();
        let mut data = Vec::new();
        let timestamp = Time::from_nanos(0);
        DataMessage {
            channel,
            sample,
            timestamp,
        }
        .write_json(&mut data)
        .unwrap();
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: 0,
            log_time: 0,
            publish_time: 0,
        };
        w.write_to_known_channel(&header, &data).unwrap();
    }
    w.finish().unwrap();
    w.into_inner().into_inner()
}

#[test]
fn messages_of_another_joint_count_than_the_scenario_are_refused_naming_both_sizes() {
    let excavator_toml = excavator("0.1").to_toml_string();
    let paper_toml = Scenario::default().to_toml_string();
    // The bytes written are read back when the sizes match.
    let matching = log_of(excavator_toml.clone(), &numbered_sample(3));
    assert_eq!(AnyLoggedRun::from_bytes(&matching, false).unwrap().len(), 1);
    // The paper arm's samples under the excavator's scenario: the first array is short.
    let three = log_of(excavator_toml, &Sample::<3>::default());
    let error = AnyLoggedRun::from_bytes(&three, false).unwrap_err();
    let expected = LogReadError::WrongSize {
        channel: "/arm/state",
        sample: 0,
        field: "q",
        found: 3,
        expected: 4,
        joints: 4,
    };
    assert_eq!(error, expected);
    assert_eq!(
        error.to_string(),
        "sample 0: `q` on /arm/state has 3 values, but the log's scenario is of a 4-joint \
         arm, which gives it 4"
    );
    // The excavator's samples under the paper's scenario: long.
    let four = log_of(paper_toml, &numbered_sample(0));
    let error = AnyLoggedRun::from_bytes(&four, false).unwrap_err();
    assert!(
        matches!(
            error,
            LogReadError::WrongSize {
                found: 4,
                expected: 3,
                joints: 3,
                ..
            }
        ),
        "{error}"
    );
}
