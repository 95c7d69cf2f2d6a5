"""Known answers of the constants that the results rest on but that no other unit test
would notice changing: each against the paper's text, the claims registry that declares
it, the book sentence that states it, or the data file's own source note.

* Theorem 1's δ, ε and N (Section 4.2);
* the steady-state window and the transient tube (criteria v2/v3) and the interval
  rule's defaults (criteria v3);
* the experiments' settings (Sections 5.1, 5.2): circle radii, start positions, the
  library's sample time;
* the check's tolerances (chapter Reproducibility);
* the stability classifier's thresholds (chapter maps);
* the encoder, gyro and fix defaults of the Pioneer model (``wmrcore/data/pioneer.json``).
"""

from __future__ import annotations

import inspect
import math
import re
from pathlib import Path

import numpy as np
import pytest

from wmrcore import experiments, outcome, paper, references
from wmrcore.maps import classifier
from wmrcore.mce import theorem1
from wmrcore.pipeline import compare
from wmrcore.plants import make, odometry, parameters
from wmrcore.simulate import DEFAULT_T, simulate

ROOT = Path(__file__).resolve().parents[1]


def _text(path: str) -> str:
    return " ".join((ROOT / path).read_text(encoding="utf-8").split())


# ---------------------------------------------------------------- Theorem 1 (eq. 20)
def test_theorem1_settings_are_the_papers():
    # Section 4.2: "a confidence value (δ) of 0.01, and an accuracy of 0.007 (ε). Then,
    # from Eq. 20, it is necessary to make 1,000 simulations."
    assert (theorem1.DELTA_PAPER, theorem1.EPS_PAPER, theorem1.N_PAPER) == (0.01, 0.007, 1000)
    # eq. 20 by hand: ln(1/0.01) / ln(1/0.993) = 4.60517 / 0.0070246 = 655.58 -> 656
    assert theorem1.sample_size(theorem1.DELTA_PAPER, theorem1.EPS_PAPER) == 656
    # what the paper's 1,000 trials give: 1 − 0.993^1000 = 1 − 8.89e-4
    assert theorem1.confidence(theorem1.N_PAPER, theorem1.EPS_PAPER) == pytest.approx(
        1.0 - 0.993**1000, rel=1e-15)
    assert 0.993**1000 == pytest.approx(8.894e-4, rel=1e-3)


# ---------------------------------------------------------------- the claims' windows
@pytest.mark.parametrize("version", ["criteria_v2", "criteria_v3"])
def test_steady_state_window_and_tube_are_the_registrys(version):
    ss = paper.claims_registry()[version]["steady_state"]
    text = " ".join(ss["text"].split())
    stated_start = float(re.search(r"over t ≥ (\d+(?:\.\d+)?) s", text).group(1))
    stated_tube = float(re.search(r"within a (\d+(?:\.\d+)?) cm tube", text).group(1)) / 100
    assert experiments.STEADY_START == ss["t_start"] == stated_start == 20.0
    assert experiments.TUBE == ss["tube_radius"] == stated_tube == 0.05
    assert tuple(experiments.runner.WINDOWS) == tuple(ss["window_sensitivity"])
    assert experiments.STEADY_START in experiments.runner.WINDOWS


def test_interval_rule_defaults_are_the_registrys():
    # the rule built without arguments (mce/table1's ordering) is criteria v3's
    ir = paper.claims_registry()["criteria_v3"]["interval_rule"]
    rule = outcome.IntervalRule()
    assert (rule.rel_min, rule.floor_rms, rule.level) == (
        ir["rel_min"], ir["floor_rms"], ir["level"]) == (0.01, 0.001, 0.95)
    text = " ".join(ir["text"].split())
    assert "1 % of the second controller's mean" in text and "1 mm of RMS" in text
    assert "The 95 % Student-t interval" in text


def test_interval_rule_margin_by_hand():
    # costs over 60 s with mean_b = 1.2 m²s: RMS_b = sqrt(2·1.2/60) = 0.2 m; 1 mm more
    # RMS is ½·60·(0.201² − 0.2²) = 30·0.000401 = 0.01203 m²s > 1 % of 1.2 (0.012)
    rule = outcome.IntervalRule()
    assert rule.margin(1.2, 60.0) == pytest.approx(0.01203, rel=1e-12)
    assert rule.margin(12.0, 60.0) == pytest.approx(0.12, rel=1e-12)      # 1 % wins
    assert rule.margin(0.5, None) == pytest.approx(0.005, rel=1e-12)      # RMS values
    assert rule.margin(0.05, None) == pytest.approx(0.001, rel=1e-12)     # the 1 mm floor


# ---------------------------------------------------------------- Section 5 settings
def test_experiment_settings_are_the_papers():
    # Section 5.2: "radius of r = 1.5m, the medium one r = 2.5m and the last one
    # r = 3.5m. The initial robot position is the system origin and the reference
    # trajectory begins in the position (1 m, 0.5 m)"; Section 5.1: the sinusoid begins
    # at (1 m, 1 m)
    s = paper.SETTINGS
    assert s.radii == (1.5, 2.5, 3.5) and experiments.RADII == s.radii
    assert (s.robot_start, s.sinusoid_start, s.circle_start) == ((0.0, 0.0), (1.0, 1.0),
                                                                 (1.0, 0.5))
    curv = inspect.signature(experiments.run_curvature).parameters
    assert tuple(curv["radii"].default) == s.radii
    assert tuple(curv["start"].default) == s.circle_start
    assert tuple(curv["x0"].default[:2]) == s.robot_start
    sin = inspect.signature(experiments.run_sinusoid).parameters
    assert tuple(sin["x0"].default[:2]) == s.robot_start
    first = references.sinusoid().sample(np.array([0.0]))
    assert (float(first.x[0]), float(first.y[0])) == s.sinusoid_start
    for r in s.radii:
        c = references.circle(radius=r, start=s.circle_start).sample(np.array([0.0]))
        assert (float(c.x[0]), float(c.y[0])) == pytest.approx(s.circle_start, abs=1e-15)


def test_sample_time_is_arias_control_cycle():
    # the paper states no sample time; the library's is the P3-AT's 100 ms ARIA cycle
    assert paper.SETTINGS.sample_time is None
    assert DEFAULT_T == parameters.load()["p3at"]["control_cycle"] == 0.1
    assert inspect.signature(simulate).parameters["T"].default == DEFAULT_T
    for run in (experiments.run_sinusoid, experiments.run_curvature):
        assert inspect.signature(run).parameters["T"].default == DEFAULT_T


# ---------------------------------------------------------------- the check's tolerances
def _power(s: str) -> float:
    return 10.0 ** int(s)


def test_check_tolerances_are_the_chapters():
    text = _text("book/reproducibility.md")
    m = re.search(r"within a relative tolerance of \$10\^\{(-?\d+)\}\$ "
                  r"\(absolute \$10\^\{(-?\d+)\}\$ near zero\)", text)
    assert m, "the chapter's tolerance row is missing"
    assert (compare.RTOL, compare.ATOL) == (_power(m.group(1)), _power(m.group(2)))
    m = re.search(r"derived from chaotic trials \| within (\d+) % relative, in at most "
                  r"(\d+) % of the file's numbers", text)
    assert m, "the chapter's row of the files derived from chaotic trials is missing"
    assert compare.DERIVED_BOUND == int(m.group(1)) / 100
    assert compare.DERIVED_FRACTION == int(m.group(2)) / 100


# ---------------------------------------------------------------- the stability classifier
def test_classifier_thresholds_are_the_chapters():
    text = _text("book/maps.md")
    assert "late window $t \\ge t_f/2$" in text and classifier.LATE_WINDOW == 0.5
    m = re.search(r"final position error exceeds (\d+(?:\.\d+)?) m", text)
    assert float(m.group(1)) == classifier.DIVERGED_ERROR
    m = re.search(r"grows faster than (\d+(?:\.\d+)?) m/s", text)
    assert float(m.group(1)) == classifier.GROWTH_RATE
    m = re.search(r"at a limit in at least (\d+) % of the late cycles", text)
    assert int(m.group(1)) / 100 == classifier.SATURATION_LIMIT_CYCLE
    m = re.search(r"late-window RMS position error is below (\d+) cm", text)
    assert int(m.group(1)) / 100 == classifier.SETTLED_ERROR
    # the reasons the docstrings give: twice the √2 m start error, a fifth of 0.1 m/s
    assert classifier.DIVERGED_ERROR == pytest.approx(2 * math.sqrt(2), rel=0.07)
    assert classifier.GROWTH_RATE == pytest.approx(0.1 / 5, rel=1e-12)


# ---------------------------------------------------------------- encoder, gyro, fix
def test_odometry_defaults_are_the_stated_ones():
    o = odometry.Odometry()
    src = parameters.load()["odometry"]["source"]
    # the data file's note: "+-1.5 % on distance, +-2.5 % on heading, velocity noise
    # sigma about 0.014 m/s" and "ticks_per_rev 1500 = 2*pi*111 mm / 0.465 mm"
    assert "+-1.5 % on distance, +-2.5 % on heading, velocity noise sigma about 0.014" in src
    assert (o.velocity_noise, o.distance_bias, o.heading_bias, o.bias_mode) == (
        0.014, 0.015, 0.025, "uniform")
    assert o.ticks_per_rev == 1500 == round(2 * math.pi * 111 / 0.465, -1)
    assert (o.wheel_radius, o.track) == (0.111, 0.40)
    # the module docstring states the same numbers
    doc = " ".join(odometry.__doc__.split())
    m = re.search(r"σ_v = (\S+) m/s``, ``±(\S+) %`` distance, ``±(\S+) %`` heading, "
                  r"(\d+) counts", doc)
    assert m, "the odometry module no longer states its defaults"
    assert (float(m.group(1)), float(m.group(2)) / 100, float(m.group(3)) / 100,
            int(m.group(4))) == (o.velocity_noise, o.distance_bias, o.heading_bias,
                                 o.ticks_per_rev)


def test_gyro_and_fix_defaults():
    p = make("pioneer", odometry=True, gyro=True, fix=True)
    prm = p.params()
    assert prm["gyro"] == {"noise": 0.01, "bias": 0.0}
    assert prm["fix"]["rate"] == 1.0
    np.testing.assert_array_equal(prm["fix"]["covariance"], 0.05**2 * np.eye(2))
    src = parameters.load()
    assert "rad/s (standard deviation per 100 ms sample)" in src["gyro"]["units"]["noise"]
    assert (src["fix"]["units"]["rate"], src["fix"]["units"]["sigma"][:2]) == ("Hz", "m ")


def test_quantisation_variance_is_the_modelled_one():
    # each count rounds the accumulated travel: a cycle's increment carries the
    # difference of two independent rounding errors, each uniform on ±tick/2
    # (variance tick²/12), so tick²/6 per wheel — the variance the EKF is given
    o = odometry.Odometry(velocity_noise=0.0, distance_bias=0.0, heading_bias=0.0)
    tick = 2 * math.pi * 0.111 / 1500
    assert o.wheel_sigma(0.1) == pytest.approx(tick / math.sqrt(6), rel=1e-15)
    noisy = odometry.Odometry(velocity_noise=0.014, distance_bias=0.0, heading_bias=0.0)
    assert noisy.wheel_sigma(0.1) == pytest.approx(math.hypot(0.0014, tick / math.sqrt(6)),
                                                   rel=1e-15)
    n = 200_000
    rng = np.random.default_rng(3)
    o.reset(np.zeros((n, 3)), 0.1, rng)
    o.measure(rng.uniform(0.0, 0.05, n), rng.uniform(-0.1, 0.1, n), rng)
    ds, dpsi = rng.uniform(0.0, 0.05, n), rng.uniform(-0.1, 0.1, n)
    ds_m, dpsi_m = o.measure(ds, dpsi, rng)
    Q = odometry.increment_covariance(o.wheel_sigma(0.1), o.track)
    assert np.var(ds_m - ds) == pytest.approx(Q[0, 0], rel=0.02)
    assert np.var(dpsi_m - dpsi) == pytest.approx(Q[1, 1], rel=0.02)
