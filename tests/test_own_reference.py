"""A trajectory of one's own through the public hook (``Reference.evaluate``) or a plain
function (``references.custom``), and reference parameters checked with the valid ones
listed."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from wmrcore import references, simulate


def _circle(t, radius=1.5, speed=0.2, cx=1.0, cy=2.0, phi0=-math.pi / 2):
    """The circle of references.circle(1.5) written out (centre (1, 2), start (1, 0.5))."""
    w = speed / radius
    ph = phi0 + w * t
    c, s = np.cos(ph), np.sin(ph)
    return (cx + radius * c, cy + radius * s, -radius * w * s, radius * w * c,
            -radius * w * w * c, -radius * w * w * s)


def test_custom_equals_the_builtin_it_writes_out():
    own = references.custom(_circle, name="my_circle", duration=2 * math.pi * 1.5 / 0.2)
    ref = references.circle(1.5)
    t = np.linspace(0.0, 40.0, 401)
    a, b = own.sample(t), ref.sample(t)
    for f in ("x", "y", "dx", "dy", "ddx", "ddy", "psi", "dpsi", "speed"):
        np.testing.assert_allclose(getattr(a, f), getattr(b, f), rtol=0, atol=1e-12)
    assert own.duration == pytest.approx(ref.duration, rel=1e-15)
    # the derived quantities follow the closed forms: speed 0.2 m/s, turn rate 0.2/1.5
    np.testing.assert_allclose(a.speed, 0.2, atol=1e-15)
    np.testing.assert_allclose(a.dpsi, 0.2 / 1.5, atol=1e-12)
    # simulated, the two are the same run; tf=None takes the natural duration
    r1 = simulate("C3", (1.0, 1.0, 2.0), own, plant="mobilesim", tf=None)
    r2 = simulate("C3", (1.0, 1.0, 2.0), ref, plant="mobilesim", tf=None)
    np.testing.assert_allclose(r1.cost, r2.cost, rtol=1e-9)
    assert r1.params["reference"]["name"] == "my_circle"
    assert r1.params["reference"]["function"].endswith("_circle")


def test_the_public_hook_of_a_subclass():
    @dataclass(frozen=True)
    class Drift(references.Reference):
        speed_x: float = 0.1
        name: str = field(init=False, default="drift")

        def evaluate(self, t):
            z = np.zeros_like(t)
            return 1.0 + self.speed_x * t, z + 1.0, z + self.speed_x, z, z, z

    s = Drift(0.3).sample(np.array([0.0, 10.0]))
    assert s.x.tolist() == [1.0, 4.0] and s.speed.tolist() == [0.3, 0.3]
    assert s.psi.tolist() == [0.0, 0.0] and s.dpsi.tolist() == [0.0, 0.0]


def test_the_base_class_says_what_to_implement():
    class Empty(references.Reference):
        pass

    with pytest.raises(NotImplementedError, match=r"must implement evaluate\(t\)"):
        Empty().sample(0.0)


@pytest.mark.parametrize("fn, needle", [
    (lambda t: (t, t), "must return a tuple"),
    (lambda t: (t, t, t, t, t, t * np.nan), "finite"),
])
def test_custom_checks_the_function_at_once(fn, needle):
    with pytest.raises(ValueError, match=needle):
        references.custom(fn)


def test_reference_parameters_list_the_valid_keys():
    with pytest.raises(ValueError) as info:
        references.get("sinusoid", amplitud=0.8)
    assert str(info.value) == ("unknown parameter(s) amplitud of reference sinusoid; valid: "
                               "x0, y0, vx, amplitude, period")
    with pytest.raises(ValueError, match="reference circle needs radius"):
        references.get("circle")
    assert references.get("sinusoid", amplitude=0.8).amplitude == 0.8
