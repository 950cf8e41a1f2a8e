"""`diarc.Model`: construction from URDF, its properties, and the exception tree."""

from __future__ import annotations

import pathlib
import re
import threading

import numpy as np
import pytest

import diarc


def without_limit(urdf: str, joint: str) -> str:
    broken, n = re.subn(
        rf'(<joint name="{joint}".*?)<limit[^>]*/>', r"\1", urdf, count=1, flags=re.S
    )
    assert n == 1
    return broken


def test_package_exports_and_version():
    assert re.fullmatch(r"\d+\.\d+\.\d+.*", diarc.__version__)
    for name in diarc.__all__:
        assert hasattr(diarc, name), name
    assert (pathlib.Path(diarc.__file__).parent / "py.typed").exists()


def test_default_model_properties(model):
    assert model.name == "diarc_backhoe"
    assert model.joint_names == ("swing", "boom", "stick")
    assert model.payload_frame == "stick_tip"
    np.testing.assert_array_equal(model.lower_limits, [-0.785, -0.345, -2.614])
    np.testing.assert_array_equal(model.upper_limits, [0.785, 1.043, -0.702])
    np.testing.assert_array_equal(model.gravity, [0.0, 0.0, -9.81])
    assert model.link_mass == pytest.approx(22.98 + 24.94 + 19.68)
    assert "diarc_backhoe" in repr(model) and "stick_tip" in repr(model)


def test_property_arrays_are_copies(model):
    lower = model.lower_limits
    lower[:] = 0.0
    assert model.lower_limits[0] == -0.785


def test_model_is_frozen(model):
    with pytest.raises(AttributeError):
        model.gravity = np.zeros(3)


def test_from_urdf_equals_default(model):
    assert diarc.Model.from_urdf(diarc.Model.default_urdf()) == model
    assert diarc.Model.from_urdf(diarc.Model.default_urdf(), payload_frame="stick_tip") == model
    assert model != "a model"


def test_from_urdf_file_accepts_str_and_pathlike(tmp_path, model):
    path = tmp_path / "arm.urdf"
    path.write_text(diarc.Model.default_urdf())
    assert diarc.Model.from_urdf_file(path) == model
    assert diarc.Model.from_urdf_file(str(path)) == model


def test_missing_file_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        diarc.Model.from_urdf_file(tmp_path / "missing.urdf")


def test_exception_tree():
    assert issubclass(diarc.ModelError, diarc.DiarcError)
    assert issubclass(diarc.ModelError, ValueError)
    assert issubclass(diarc.DiarcError, Exception)
    assert not issubclass(diarc.DiarcError, ValueError)
    assert diarc.ModelError.__module__ == "diarc"
    assert diarc.DiarcError.__module__ == "diarc"


def test_missing_limit_raises_model_error_naming_the_joint():
    broken = without_limit(diarc.Model.default_urdf(), "boom")
    with pytest.raises(diarc.ModelError, match=r"joint\[boom\]\.limit") as info:
        diarc.Model.from_urdf(broken)
    assert info.value.field == "joint[boom].limit"
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, diarc.DiarcError)


def test_broken_urdf_file_raises_model_error(tmp_path):
    path = tmp_path / "broken.urdf"
    path.write_text(without_limit(diarc.Model.default_urdf(), "stick"))
    with pytest.raises(diarc.ModelError, match=r"joint\[stick\]\.limit"):
        diarc.Model.from_urdf_file(path)


def test_malformed_xml_raises_model_error_without_field():
    with pytest.raises(diarc.ModelError, match="malformed XML") as info:
        diarc.Model.from_urdf("<robot name='x'>")
    assert info.value.field is None


def test_unknown_payload_frame_raises_model_error():
    with pytest.raises(diarc.ModelError, match="nowhere") as info:
        diarc.Model.from_urdf(diarc.Model.default_urdf(), payload_frame="nowhere")
    assert "stick_tip" in str(info.value)  # lists the links that exist


def test_model_is_shareable_between_threads(model):
    q = np.array([0.2, 0.4, -1.2])
    expected = diarc.mass_matrix(model, q, 20.0)
    results = []

    def work():
        for _ in range(200):
            results.append(np.array_equal(diarc.mass_matrix(model, q, 20.0), expected))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 800 and all(results)
