"""Whole runs of arms of any joint count from Python: `diarc.run` of the excavator's built-in
scenarios (4 joints) and of a 2-joint arm given as a URDF file and a TOML scenario, each
`Result` sized from its model (`(T, N)`, `(T, N + 1)`) and named by the signal table and the
URDF's joints; `Result.write_mcap` and `diarc.read_mcap` bit for bit for N = 4 (a finished
log, a truncated one read with `partial=True`, a log of `diarc run`), the schemas the `mcap`
package reads sized to 4; and the arguments that do not fit the arm, refused naming the
joint count."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import diarc

EXCAVATOR_JOINTS = ("swing", "boom", "stick", "bucket")
#: Simulated time of the short excavator runs (s).
SHORT = 0.05
#: Summary entries that measure the wall clock (a log writes them as 0).
WALL_CLOCK = ("wall_time", "real_time_factor")


@pytest.fixture(scope="module")
def excavator_run() -> diarc.Result:
    return diarc.run("excavator-constant", duration=SHORT, logging__decimation=1)


def sized(shape: tuple[str, ...], samples: int, joints: int) -> tuple[int, ...]:
    """The array shape of a signal of per-sample `shape` (size symbols) for `joints` joints."""
    return (samples, *({"N": joints, "P": joints + 1}[s] for s in shape))


def assert_same_bits(a: diarc.Result, b: diarc.Result) -> None:
    """Every array of `a` and `b` has the same dtype, shape and bytes (NaN payloads too)."""
    for name, *_ in diarc.SIGNALS:
        x, y = getattr(a, name), getattr(b, name)
        assert (x.dtype, x.shape) == (y.dtype, y.shape), name
        assert x.tobytes() == y.tobytes(), name


def without_wall_clock(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in WALL_CLOCK}


def test_an_excavator_run_has_arrays_sized_and_named_by_its_model(excavator_run):
    r = excavator_run
    steps = round(SHORT / r.scenario["controller"]["sample_time"])
    assert len(r) == steps + 1
    for name, shape, _unit, dtype, *_ in diarc.SIGNALS:
        a = getattr(r, name)
        assert a.shape == sized(shape, steps + 1, 4), name
        assert a.dtype == np.dtype(dtype), name
    assert r.joint_names == diarc.Model.excavator().joint_names == EXCAVATOR_JOINTS
    assert r.param_names == ("mL", "Tn1", "Tn2", "Tn3", "Tn4")
    np.testing.assert_array_equal(r.z1, r.q - r.qd)
    assert r.completed, r.message
    assert r.scenario["name"] == "excavator-constant"
    assert r.scenario["duration"] == SHORT


def test_an_excavator_summary_has_per_joint_lists_named_by_the_urdf(excavator_run):
    s = excavator_run.summary
    assert s["joint_names"] == list(EXCAVATOR_JOINTS)
    for key in ("max_abs_z1", "rms_z1", "max_abs_u", "saturated_fraction"):
        assert len(s[key]) == 4, key
    np.testing.assert_array_equal(s["max_abs_z1"], np.abs(excavator_run.z1).max(axis=0))
    np.testing.assert_array_equal(s["theta_hat_final"], excavator_run.theta_hat[-1])
    np.testing.assert_array_equal(s["theta_true_final"], excavator_run.theta_true[-1])
    json.dumps(s)


def test_an_excavator_result_converts_and_plots_per_joint(excavator_run):
    pd = pytest.importorskip("pandas")
    df = excavator_run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    np.testing.assert_array_equal(df["z1[bucket]"], excavator_run.z1[:, 3])
    np.testing.assert_array_equal(df["theta_hat[Tn4]"], excavator_run.theta_hat[:, 4])
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    fig = excavator_run.plot()
    titles = [ax.get_title() for ax in fig.axes]
    assert "tracking error z1 [bucket]" in titles and "Tn4" in titles
    assert len(fig.axes) == 2 * 4 + 5
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_scenarios_lists_every_built_in_the_default_first():
    names = diarc.scenarios()
    assert names[0] == "paper-constant"
    assert {"excavator-constant", "excavator-gaussian", "paper-gaussian"} <= set(names)
    joints = {name: len(diarc.load_scenario(name)["controller"]["gains"]["k1"]) for name in names}
    assert joints["excavator-gaussian"] == 4 and joints["paper-gaussian"] == 3


def test_excavator_dicts_and_overrides_are_read_over_the_excavator_defaults(excavator_run):
    d = diarc.load_scenario("excavator-constant")
    assert d["arm"]["urdf"] == "excavator"
    # A partial dict naming the excavator is completed with its scenario, not the paper's.
    partial = {"arm": {"urdf": "excavator"}, "duration": SHORT, "logging": {"decimation": 1}}
    assert_same_bits(diarc.run(partial), excavator_run)
    bigger = diarc.load_scenario("excavator-constant", truth__payload_mass=400.0)
    assert bigger["truth"]["payload_mass"] == 400.0
    assert bigger["controller"] == d["controller"]


# --- an arm given as a URDF file ---------------------------------------------------------------


def first_joints(value, n: int):
    """`value` (a table of the paper's scenario) cut to the first `n` joints: every list of
    3 (one per joint) to its first `n` entries, every list of 4 (`mL`, then one per joint) to
    its first `n + 1`, nested lists (matrices) alike."""
    if isinstance(value, dict):
        return {k: first_joints(v, n) for k, v in value.items()}
    if isinstance(value, list):
        keep = {3: n, 4: n + 1}[len(value)]
        return [first_joints(v, n) for v in value[:keep]]
    return value


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return json.dumps(v) if isinstance(v, str) else repr(v)


def toml_tables(name: str, table: dict) -> list[str]:
    """`table` as the TOML lines of `[name]` and its sub-tables."""
    lines = [f"[{name}]"] + [f"{k} = {toml_value(v)}" for k, v in table.items() if not isinstance(v, dict)]
    for k, v in table.items():
        if isinstance(v, dict):
            lines += toml_tables(f"{name}.{k}", v)
    return lines


def two_joint_files(tmp_path: Path) -> Path:
    """The paper's arm with its stick joint fixed (a 2-joint chain: swing, boom) as a URDF
    file, and a TOML scenario of it beside it: the per-joint sections an arm without
    built-in defaults must give (trajectory, disturbance, controller, one cylinder per
    joint: the paper's, cut to its first two joints), a short run."""
    urdf = diarc.Model.default_urdf()
    stick = '<joint name="stick" type="revolute">'
    assert urdf.count(stick) == 1
    (tmp_path / "two.urdf").write_text(urdf.replace(stick, '<joint name="stick" type="fixed">'))
    paper = diarc.default_scenario()
    lines = [
        'name = "two-joint"', "duration = 0.2",
        "[arm]", 'urdf = "two.urdf"', 'payload_frame = "stick_tip"',
    ]  # fmt: skip
    lines += toml_tables("trajectory", first_joints(paper["trajectory"], 2))
    lines += toml_tables("disturbance", first_joints(paper["disturbance"], 2))
    lines += toml_tables("controller", first_joints(paper["controller"], 2))
    for joint in ("swing", "boom"):
        lines += toml_tables(f"hydraulics.cylinder.{joint}", paper["hydraulics"]["cylinder"][joint])
    path = tmp_path / "two.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_a_two_joint_arm_from_a_urdf_file_and_toml_runs_with_its_sizes(tmp_path):
    path = two_joint_files(tmp_path)
    r = diarc.run(path)
    assert r.completed, r.message
    assert r.joint_names == ("swing", "boom")
    assert r.joint_names == diarc.Model.from_urdf_file(tmp_path / "two.urdf").joint_names
    for name, shape, *_ in diarc.SIGNALS:
        assert getattr(r, name).shape == sized(shape, len(r), 2), name
    assert len(r.summary["max_abs_z1"]) == 2 and len(r.summary["theta_hat_final"]) == 3
    # The same file as a str path.
    assert_same_bits(diarc.run(str(path)), r)
    with_overrides = diarc.run(path, overrides={"controller.kind": "pid"})
    assert with_overrides.scenario["controller"]["kind"] == "pid"
    assert with_overrides.z1.shape == r.z1.shape


def test_a_two_joint_scenario_without_a_per_joint_section_names_what_to_give(tmp_path):
    path = two_joint_files(tmp_path)
    text = path.read_text()
    path.write_text(text[: text.index("[hydraulics.cylinder.boom]")])
    assert "[hydraulics.cylinder.swing]" in path.read_text()
    with pytest.raises(diarc.ScenarioError, match=r"cylinder\.boom"):
        diarc.run(path)
    start, end = text.index("[controller]"), text.index("[hydraulics.cylinder.swing]")
    path.write_text(text[:start] + text[end:])
    with pytest.raises(diarc.ScenarioError, match="give `trajectory`, `disturbance`, `controller`"):
        diarc.run(path)


# --- logs of 4 joints -------------------------------------------------------------------------


def test_an_excavator_result_round_trips_through_mcap_bit_for_bit(excavator_run, tmp_path):
    path = tmp_path / "excavator.mcap"
    excavator_run.write_mcap(path)
    back = diarc.read_mcap(path)
    assert_same_bits(back, excavator_run)
    assert without_wall_clock(back.summary) == without_wall_clock(excavator_run.summary)
    assert back.scenario == excavator_run.scenario
    assert back.outcome_details == excavator_run.outcome_details
    assert back.joint_names == EXCAVATOR_JOINTS
    # Written again from the read result: the same bytes.
    back.write_mcap(tmp_path / "again.mcap")
    assert (tmp_path / "again.mcap").read_bytes() == path.read_bytes()


def test_the_mcap_package_reads_an_excavator_log_with_schemas_sized_to_four(excavator_run, tmp_path):
    reader_module = pytest.importorskip("mcap.reader")
    path = tmp_path / "excavator.mcap"
    excavator_run.write_mcap(path)
    first: dict[str, tuple[dict, dict]] = {}
    with open(path, "rb") as f:
        reader = reader_module.make_reader(f, validate_crcs=True)
        for schema, channel, message in reader.iter_messages():
            if channel.topic not in first:
                first[channel.topic] = (json.loads(schema.data), json.loads(message.data))
    sizes = {"N": 4, "P": 5}
    topics = {topic for _, _, _, _, topic, _ in diarc.SIGNALS}
    for name, shape, _unit, _dtype, topic, _ in diarc.SIGNALS:
        if shape:
            schema, message = first[topic]
            n = sizes[shape[0]]
            field = schema["properties"][name]
            assert (field["minItems"], field["maxItems"]) == (n, n), name
            assert len(message[name]) == n, name
    assert len(topics) == 3
    joints = [j["name"] for j in first["/joint_states"][1]["joints"]]
    assert joints == list(EXCAVATOR_JOINTS)


def test_a_truncated_excavator_log_reads_with_partial_as_a_prefix_of_the_run(tmp_path):
    # Longer than one flush (a chunk closes every 0.5 s of simulated time).
    full = diarc.run("excavator-constant", duration=1.2, logging__decimation=1)
    path = tmp_path / "excavator.mcap"
    full.write_mcap(path)
    data = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: int(len(data) * 0.75)])
    with pytest.raises(diarc.DiarcError, match="partial=True"):
        diarc.read_mcap(cut)
    r = diarc.read_mcap(cut, partial=True)
    assert 0 < len(r) < len(full)
    assert r.outcome == "aborted" and r.summary["truncated"] is True
    assert r.summary["joint_names"] == list(EXCAVATOR_JOINTS)
    for name, shape, *_ in diarc.SIGNALS:
        a = getattr(r, name)
        assert a.shape == sized(shape, len(r), 4), name
        assert a.tobytes() == getattr(full, name)[: len(r)].tobytes(), name


def test_a_cli_excavator_log_reads_as_the_python_run(diarc_bin, tmp_path, excavator_run):
    log = tmp_path / "cli.mcap"
    proc = subprocess.run(
        [str(diarc_bin), "run", "-q", "-s", "excavator-constant", "--out", str(log),
         "--set", f"duration={SHORT}", "--set", "logging.decimation=1"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    r = diarc.read_mcap(log)
    assert_same_bits(r, excavator_run)
    assert without_wall_clock(r.summary) == without_wall_clock(excavator_run.summary)


# --- what does not fit the arm ----------------------------------------------------------------


def test_per_joint_values_of_the_wrong_length_name_the_field_and_the_joint_count():
    with pytest.raises(diarc.ScenarioError, match=r"controller\.gains\.k1") as e:
        diarc.run("excavator-constant", duration=SHORT, overrides={"controller.gains.k1": [1.0] * 3})
    assert "4" in str(e.value)


def test_a_three_joint_call_refuses_a_four_joint_scenario_naming_its_joint_count():
    with pytest.raises(diarc.ScenarioError, match="4-joint arm"):
        diarc.Plant("excavator-constant")
    with pytest.raises(diarc.ScenarioError, match="4-joint arm"):
        diarc.Controller("excavator-constant")


def test_a_sweep_of_the_excavator_is_refused_naming_its_joint_count(tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        'base = "excavator-constant"\n[[vary]]\nkey = "truth.payload_mass"\nvalues = [300.0, 400.0]\n'
    )
    with pytest.raises(diarc.ScenarioError, match="4 movable joints"):
        diarc.sweep(spec)
