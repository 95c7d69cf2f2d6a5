"""Code of one's own named in text (``module:Class``, ``path/to/file.py:Class``): loaded to
the same object a Python user would pass, refused in one line when it does not load."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from wmrcore import mce, references, simulate, usercode
from wmrcore.controllers import NAMES, Controller
from wmrcore.controllers.examples import PurePursuit, Samson

MODULE = textwrap.dedent('''
    import numpy as np
    from wmrcore import Controller, Gain
    from wmrcore.controllers import robot_frame_errors
    from wmrcore.controllers.examples import PurePursuit


    class PPose(Controller):
        name = "PPose"
        gains = (Gain("kp", 0.0, 5.0), Gain("kh", 0.0, 5.0))

        def command(self, t, pose, ref):
            xe, ye, pe = robot_frame_errors(pose, ref)
            u = ref.speed * np.cos(pe) + self.gain("kp") * xe
            r = ref.dpsi + self.gain("kh") * (pe + 2.0 * ye)
            return u, r


    def slow_pursuit(smoothing=0.5):
        return PurePursuit(smoothing)


    instance = PPose()
    not_a_controller = 42


    def spiral_ref(growth=0.02):
        from wmrcore import references
        return references.custom(lambda t, g: (t * 0 + 1.0 + g * t, t * 0, g + t * 0,
                                               t * 0, t * 0, t * 0), name="drift", g=growth)
''')


@pytest.fixture
def user_module(tmp_path, monkeypatch):
    """``mymod_i32.py`` in a folder on sys.path (as the working directory is)."""
    (tmp_path / "mymod_i32.py").write_text(MODULE)
    (tmp_path / "raises_i32.py").write_text("raise RuntimeError('broken on import')\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    return tmp_path


def test_spec_forms():
    assert usercode.is_spec("mymod:PPose") and usercode.is_spec("a/b.py:C")
    assert usercode.is_spec(r"C:\dir\mine.py:PPose")          # a drive letter is no split
    assert not usercode.is_spec("C3") and not usercode.is_spec(":X")
    assert not usercode.is_spec("mod:") and not usercode.is_spec(3)


def test_module_and_file_specs_load_the_same_class(user_module):
    a = usercode.controller("mymod_i32:PPose")
    b = usercode.controller(f"{user_module / 'mymod_i32.py'}:PPose")
    assert type(a).__name__ == type(b).__name__ == "PPose" and a.gain_names == ("kp", "kh")
    # the same file loaded twice is one module (its classes are one class)
    c = usercode.controller(f"{user_module / 'mymod_i32.py'}:PPose")
    assert type(b) is type(c)


def test_simulating_a_spec_equals_simulating_the_instance(user_module):
    ctrl = usercode.controller("mymod_i32:PPose")
    by_spec = simulate("mymod_i32:PPose", {"kp": 1.0, "kh": 2.0}, plant="mobilesim", tf=8.0)
    by_obj = simulate(ctrl, (1.0, 2.0), plant="mobilesim", tf=8.0)
    assert np.array_equal(by_spec.cost, by_obj.cost)
    assert np.array_equal(by_spec.pose, by_obj.pose)


def test_labels_options_instances_and_factories(user_module):
    lab = usercode.controller("mymod_i32:PPose", label="C7")
    assert lab.name == "C7" and type(lab).name == "PPose"     # the class keeps its name
    fac = usercode.controller("mymod_i32:slow_pursuit", smoothing=0.7)
    assert isinstance(fac, PurePursuit) and fac.options() == {"smoothing": 0.7}
    inst = usercode.controller("mymod_i32:instance")
    assert inst.name == "PPose" and inst is not usercode.load_object("mymod_i32:instance")
    cls = usercode.controller("wmrcore.controllers.examples:PurePursuit", smoothing=0.4)
    assert cls.options() == {"smoothing": 0.4}
    assert usercode.controller("C3").name == "C3"
    with pytest.raises(ValueError, match="keeps its name"):
        usercode.controller("C3", label="C7")
    with pytest.raises(ValueError, match="takes no options"):
        usercode.controller("mymod_i32:instance", smoothing=1.0)
    with pytest.raises(ValueError, match="invalid option"):
        usercode.controller("mymod_i32:PPose", colour=1)


@pytest.mark.parametrize("spec, needle", [
    ("nomod_i32:PPose", "no module named 'nomod_i32'"),
    ("mymod_i32:Missing", "has no attribute 'Missing'"),
    ("mymod_i32:not_a_controller", "is a int: expected a wmrcore.Controller"),
    ("raises_i32:X", "importing raises_i32 raised RuntimeError: broken on import"),
    ("/nonexistent/dir/mine.py:PPose", "no such file"),
    ("C9", "unknown controller 'C9'"),
])
def test_a_spec_that_does_not_load_is_one_line_naming_it(user_module, spec, needle):
    with pytest.raises(ValueError) as info:
        usercode.controller(spec)
    msg = str(info.value)
    assert needle in msg and "\n" not in msg
    assert spec.split(":")[0] in msg or spec == "C9"


def test_selection_keeps_paper_names_and_adds_labelled_ones(user_module):
    assert usercode.selection(None) == list(NAMES)
    assert usercode.selection(["C3", "C1"]) == ["C3", "C1"]     # names stay names
    mixed = usercode.selection(["C1", "mymod_i32:PPose"])
    assert mixed[0] == "C1" and isinstance(mixed[1], Controller) and mixed[1].name == "PPose"
    added = usercode.selection({"C7": "mymod_i32:PPose", "C3": "C3"}, default=NAMES)
    assert added[:6] == list(NAMES) and added[6].name == "C7" and len(added) == 7
    assert usercode.own_controllers(added) == {
        "C7": {"class": "mymod_i32.PPose", "options": {}}}
    assert usercode.own_controllers(list(NAMES)) == {}
    with pytest.raises(ValueError, match="give your own another label"):
        usercode.selection({"C3": "mymod_i32:PPose"})
    with pytest.raises(ValueError, match="appear twice"):
        usercode.selection(["mymod_i32:PPose", "mymod_i32:PPose"])
    with pytest.raises(ValueError, match="a list or a mapping"):
        usercode.selection("C1")


def test_canonical_makes_a_relative_file_absolute(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert usercode.canonical("mine.py:PPose") == f"{tmp_path / 'mine.py'}:PPose"
    assert usercode.canonical("pkg.mod:PPose") == "pkg.mod:PPose"
    assert usercode.canonical("C3") == "C3"


def test_an_mce_of_a_spec_equals_the_mce_of_the_instance(user_module):
    by_spec = mce.run(["C1", "mymod_i32:PPose"], n_trials=5, seed=3, plant="kinematic",
                      tf=4.0)
    by_obj = mce.run(["C1", usercode.controller("mymod_i32:PPose")], n_trials=5, seed=3,
                     plant="kinematic", tf=4.0)
    assert by_spec.controllers == ("C1", "PPose")
    assert np.array_equal(by_spec.costs["PPose"], by_obj.costs["PPose"])
    assert np.array_equal(by_spec.costs["C1"], by_obj.costs["C1"])


def test_references_by_spec_with_their_parameters_checked(user_module):
    ref = usercode.reference("mymod_i32:spiral_ref", growth=0.05)
    assert ref.name == "drift" and float(ref.sample(2.0).x) == pytest.approx(1.1, abs=1e-15)
    circle = usercode.reference("wmrcore.references:circle", radius=2.0)
    assert circle == references.circle(2.0)
    with pytest.raises(ValueError, match="valid: growth"):
        usercode.reference("mymod_i32:spiral_ref", growht=0.05)
    with pytest.raises(ValueError, match="unknown parameter.*valid: radius, start, speed"):
        usercode.reference("circle", raduis=2.0)
    with pytest.raises(ValueError, match="is a int"):
        usercode.reference("mymod_i32:not_a_controller")


def test_the_examples_module_loads_by_spec():
    s = usercode.controller("wmrcore.controllers.examples:Samson")
    assert isinstance(s, Samson)
