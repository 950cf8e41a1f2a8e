//! The whole 10 s `paper-constant` run (10,001 control steps, 100,000 RK4 plant steps), with
//! logging off (no record, no log) and with the MCAP logger on (1 kHz, 5 JSON channels, zstd
//! chunks) writing to a temporary file. Targets (issue 4): <= 50 ms off (200x real time);
//! logging adds <= 30 %. Run: `cargo bench --bench scenario`.

use std::hint::black_box;

use ::diarc::sim::log::McapLogger;
use ::diarc::sim::{Scenario, Simulation};
use criterion::{Criterion, criterion_group, criterion_main};

fn scenario(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper_constant_10s");
    group.sample_size(10);

    let mut quiet = Scenario::default();
    quiet.logging.enabled = false;
    let sim = Simulation::new(quiet).unwrap();
    group.bench_function("logging_off", |b| {
        b.iter(|| black_box(sim.run_scenario(&mut ()).unwrap().metrics.max_abs_z1))
    });

    let sim = Simulation::new(Scenario::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bench.mcap");
    group.bench_function("mcap_logger_1khz", |b| {
        b.iter(|| {
            let mut log = McapLogger::create(&path, sim.scenario()).unwrap();
            let r = sim.run_scenario(&mut log).unwrap();
            black_box(log.close().unwrap());
            black_box(r.metrics.max_abs_z1)
        })
    });
    group.finish();
}

criterion_group!(benches, scenario);
criterion_main!(benches);
