"""Scenes and transfer functions as Python objects: the JSON form both ways, the checks
and messages of scene files, attribute access."""

import copy
import json

import pytest

import volvis


def test_default_scene_round_trips():
    scene = volvis.Scene()
    j = scene.to_json()
    assert j["mode"] == "composite" and j["iso"]["value"] is None
    assert volvis.Scene.from_json(j) == scene
    assert volvis.Scene(json.dumps(j)) == scene
    assert json.loads(json.dumps(j)) == j  # plain JSON types only


def test_partial_json_keeps_the_defaults_and_comments_are_allowed():
    scene = volvis.Scene.from_json('{"mode": "mip", // a comment\n "view": {"azimuth": 30}}')
    assert scene.mode == "mip"
    assert scene.view.azimuth == 30
    assert scene.view.elevation == 0
    base = volvis.Scene({"sampling": {"step": 0.5}})
    derived = volvis.Scene.from_json({"mode": "iso"}, defaults=base)
    assert derived.sampling.step == 0.5 and derived.mode == "iso"


def test_a_scene_file_written_and_read_back(tmp_path):
    scene = volvis.Scene({"mode": "tf2d", "shading": {"model": "gooch"}})
    path = tmp_path / "scene.json"
    scene.write(path)
    assert volvis.Scene.read(path) == scene
    assert json.loads(path.read_text()) == scene.to_json()


def test_attributes_read_and_write_through_the_checks():
    scene = volvis.Scene()
    scene.mode = "iso"
    scene.view.azimuth = 45
    scene.shading.phong.ks = 0.5
    scene.iso.value = 3.5
    scene.image.background = (1, 1, 1, 1)
    j = scene.to_json()
    assert (j["mode"], j["view"]["azimuth"], j["shading"]["phong"]["ks"]) == ("iso", 45, 0.5)
    assert j["iso"]["value"] == 3.5 and j["image"]["background"] == [1, 1, 1, 1]
    with pytest.raises(volvis.Error) as error:
        scene.shading.phong.ks = 2
    assert str(error.value) == "shading.phong.ks: must be within [0, 1]"
    assert scene.shading.phong.ks == 0.5  # unchanged
    with pytest.raises(volvis.Error, match="unknown"):
        scene.view.azimuthh = 3
    with pytest.raises(AttributeError):
        scene.no_such_section
    assert "view" in dir(scene) and "azimuth" in dir(scene.view)


def test_update_is_all_or_nothing():
    scene = volvis.Scene()
    with pytest.raises(volvis.Error):
        scene.update({"mode": "mip", "sampling": {"step": -1}})
    assert scene.mode == "composite"
    scene.update({"mode": "mip"})
    assert scene.mode == "mip"


@pytest.mark.parametrize("patch, message", [
    ({"mode": "xray"}, "mode: unknown render mode 'xray' (known: slicer, mip, composite, iso, tf2d, pathtrace)"),
    ({"view": {"elevation": 91}}, "view.elevation: must be within [-90, 90]"),
    ({"transfer_function": [{"value": 1, "color": [1, 1, 1]}, {"value": 2, "color": [0, 0, 0, 0]}]},
     "transfer_function[0].color: expected 4 numbers"),
    ({"shading": {"phong": {"ks": 7}}}, "shading.phong.ks: must be within [0, 1]"),
    ({"sampling": {"stepp": 1}}, "sampling.stepp"),
])
def test_the_messages_of_scene_files(tmp_path, patch, message):
    with pytest.raises(volvis.Error) as error:
        volvis.Scene.from_json(patch)
    assert str(error.value).startswith(message)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(patch))
    with pytest.raises(volvis.Error) as from_file:
        volvis.Scene.read(path)
    assert str(from_file.value) == f"{path}: {error.value}"
    cli = __import__("conftest").run_volvis("render", "builtin:sphere:8", "--scene", path,
                                            "-o", tmp_path / "x.png", check=False)
    assert cli.stderr.strip() == f"volvis: {from_file.value}"


def test_json_text_errors_are_one_line():
    with pytest.raises(volvis.Error) as error:
        volvis.Scene('{"mode": ')
    assert str(error.value).startswith("scene: parse error at line 1, column 10: syntax error")
    assert "\n" not in str(error.value)


def test_transfer_functions_round_trip():
    points = [(0, (0, 0, 0, 0)), (100, (1, 0.5, 0, 0.25)), (200, (1, 1, 1, 1))]
    tf = volvis.TransferFunction(points)
    assert len(tf) == 3 and tf
    assert tf.points == [(0.0, (0.0, 0.0, 0.0, 0.0)), (100.0, (1.0, 0.5, 0.0, 0.25)),
                         (200.0, (1.0, 1.0, 1.0, 1.0))]
    j = tf.to_json()
    assert j[1] == {"value": 100.0, "color": [1.0, 0.5, 0.0, 0.25]}
    assert volvis.TransferFunction.from_json(j) == tf
    assert volvis.TransferFunction(j) == tf
    assert volvis.TransferFunction.from_json({"points": j}) == tf
    assert tf.evaluate(50) == (0.5, 0.25, 0.0, 0.125)
    table = tf.lookup_table(0, 200, 5)
    assert table.shape == (5, 4) and table.dtype.name == "float32"
    assert tuple(table[2]) == (1.0, 0.5, 0.0, 0.25)
    assert not volvis.TransferFunction()
    assert copy.deepcopy(tf) == tf


def test_transfer_function_files_and_errors(tmp_path):
    tf = volvis.TransferFunction.preset("ct-bone", (0, 3272))
    path = tmp_path / "tf.json"
    tf.write(path)
    assert volvis.TransferFunction.read(path) == tf
    with pytest.raises(volvis.Error) as error:
        volvis.TransferFunction([(1, (0, 0, 0, 0)), (1, (1, 1, 1, 1))])
    assert "transfer_function" in str(error.value) and "\n" not in str(error.value)
    with pytest.raises(volvis.Error, match="unknown"):
        volvis.TransferFunction.preset("rainbow", (0, 1))
    assert "ct-bone" in volvis.TransferFunction.presets()


def test_scene_transfer_functions_are_objects():
    scene = volvis.Scene()
    assert not scene.transfer_function
    tf = volvis.TransferFunction.preset("grey", (0, 1))
    scene.transfer_function = tf
    assert scene.transfer_function == tf
    assert scene.to_json()["transfer_function"] == tf.to_json()
    scene.transfer_function = [{"value": 0, "color": [0, 0, 0, 0]}, {"value": 1, "color": [1, 1, 1, 1]}]
    assert len(scene.transfer_function) == 2
    scene.transfer_function_2d = [{"base": 0.5, "radius": 0.1}]
    assert len(scene.transfer_function_2d) == 1
    assert volvis.TransferFunction2D.from_json(scene.transfer_function_2d.to_json()) == \
        scene.transfer_function_2d


def test_resolve_fills_in_what_the_volume_decides():
    volume = volvis.builtin("sphere", 16)
    resolved = volvis.Scene().resolve(volume)
    assert resolved.image.width > 0 and resolved.iso.value is not None
    assert resolved.transfer_function
