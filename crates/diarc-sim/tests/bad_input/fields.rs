//! The field table: every numeric field of a scenario as a `--set` path, found by walking the
//! serialised trees of scenarios that together hold every section and every `kind`. Shared by
//! the bad-input table and the first-period property.

use std::collections::BTreeSet;

use diarc_core::hydraulics::HydraulicParams;
use diarc_sim::Scenario;
use toml::{Table, Value};

/// Scenarios whose trees together hold every field: the default (every always-present
/// section) and one per optional section and per `kind` of the tagged sections.
pub fn bases() -> Vec<(&'static str, Scenario)> {
    let text = |t: &str| Scenario::<3>::from_toml_str(t).unwrap_or_else(|e| panic!("{t}: {e}"));
    let mut optional = text(
        "[initial]\nq0 = [0.0, 0.35, -1.4]\n[numerics]\nplant_step = 1e-4\n[truth]\n\
         payload_changes = [{ time = 2.0, mass = 40.0 }, { time = 6.0, mass = 20.0 }]\n",
    );
    optional.controller_model.hydraulics = Some(HydraulicParams::default_arm());
    vec![
        ("default", Scenario::default()),
        ("optional sections", optional),
        (
            "change detection",
            text("[controller.estimator.change_detection]\nenabled = true\n"),
        ),
        (
            "gaussian disturbance",
            text(
                "[disturbance]\nkind = \"gaussian\"\nmean = [30.0, 30.0, 30.0]\nsigma = [5.0, 5.0, 5.0]\nclip_sigmas = 3.0\nseed = 1\n",
            ),
        ),
        (
            "step disturbance",
            text(
                "[disturbance]\nkind = \"step\"\nbefore = [0.0, 0.0, 0.0]\nafter = [30.0, 30.0, 30.0]\ntime = 1.0\n",
            ),
        ),
        (
            "sinusoid disturbance",
            text(
                "[disturbance]\nkind = \"sinusoid\"\noffset = [30.0, 30.0, 30.0]\namplitude = [5.0, 5.0, 5.0]\nfrequency = 0.5\nphase = [0.0, 0.0, 0.0]\n",
            ),
        ),
        (
            "quintic trajectory",
            text(
                "[trajectory]\nkind = \"quintic\"\nstart = [0.0, 0.35, -1.4]\nend = [0.2, 0.5, -1.2]\nstart_time = 1.0\nduration = 3.0\n",
            ),
        ),
        (
            "sinusoid trajectory",
            text(
                "[trajectory]\nkind = \"sinusoid\"\noffset = [0.0, 0.35, -1.4]\namplitude = [0.1, 0.1, 0.1]\nfrequency = [0.5, 0.5, 0.5]\nphase = [0.0, 0.0, 0.0]\n",
            ),
        ),
        (
            "sampled trajectory",
            text(
                "[trajectory]\nkind = \"sampled\"\ntimes = [0.0, 5.0, 10.0]\npositions = [[0.0, 0.35, -1.4], [0.1, 0.4, -1.3], [0.0, 0.35, -1.4]]\n",
            ),
        ),
    ]
}

/// Every numeric leaf of a tree as a `--set` path (array entries by index).
pub fn numeric_paths(prefix: &str, v: &Value, out: &mut Vec<String>) {
    match v {
        Value::Float(_) | Value::Integer(_) => out.push(prefix.to_string()),
        Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                numeric_paths(&p, v, out);
            }
        }
        Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                numeric_paths(&format!("{prefix}.{i}"), v, out);
            }
        }
        _ => {}
    }
}

/// Every (base, path), each path once, from the first base that has it.
pub fn fields() -> Vec<(Scenario, String)> {
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    for (_, s) in bases() {
        let mut paths = Vec::new();
        numeric_paths("", &Value::Table(Table::try_from(&s).unwrap()), &mut paths);
        for p in paths {
            if seen.insert(p.clone()) {
                out.push((s.clone(), p));
            }
        }
    }
    out
}
