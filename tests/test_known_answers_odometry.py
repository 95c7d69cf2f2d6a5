"""Known answers of the physics robot's encoder odometry (plant="mujoco"): in a steady
turn, noise, biases and quantisation off, the odometry's heading rate against the body's
true yaw rate.

The odometry formula (:class:`wmrcore.plants.odometry.Odometry`, heading bias off):
``Δψ_odo = (d_R − d_L) / b_cal`` with the wheels' rim travel ``d_R,L`` and the
firmware's calibrated track ``b_cal`` (option ``effective_track``).  The robot itself
turns by ``Δψ = (d_R − d_L) / b_robot``, its effective track ``b_robot`` (slip included)
measured from the same rim speeds and the body's yaw.  So

    ψ̇_odo / ψ̇ = b_robot / b_cal:

1 when the calibration matches the robot, ``1/1.1 = 0.9091`` (−9.09 %) with a declared
track 10 % too long.  The firmware turns ``(u, r)`` into the wheel-speed difference
``r·b_cal``, so the robot turns at ``r·b_cal/b_robot`` (1.1 r with the long track) while
the odometry believes ``r``, the commanded turn, whatever the calibration.  A heading
increment computed with a track 1 % off would put the matched ratio at 0.990.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("mujoco")

from wmrcore import plants  # noqa: E402

#: Encoder errors all off (exact increments, no quantisation).
EXACT = {"velocity_noise": 0.0, "distance_bias": 0.0, "heading_bias": 0.0,
         "ticks_per_rev": 0}
#: The turn: 0.2 m/s on a 1.5 m radius (Section 5's speed, the circle's radius).
SPEED, RADIUS = 0.2, 1.5
T, DURATION, WINDOW = 0.1, 6.0, 3.0


def _turn(effective_track: float | None = None) -> dict[str, float]:
    """One steady turn: true, odometry and EKF yaw rates over the last WINDOW seconds,
    and the robot's effective track from its mean rim speeds."""
    opts = {} if effective_track is None else {"effective_track": effective_track}
    p = plants.make("mujoco", odometry=EXACT, ekf=True, **opts)
    p.reset(np.zeros((1, 3)), T, np.random.default_rng(0))
    steps = int(round(DURATION / T))
    start = steps - int(round(WINDOW / T))
    rim = np.zeros(2)
    for k in range(steps):
        if k == start:
            psi0, odo0, ekf0 = p.pose[0, 2], p.odometry_pose[0, 2], p.ekf.mean[0, 2]
        p.step(np.array([SPEED]), np.array([SPEED / RADIUS]))
        if k >= start:
            rim += p.wheel_speed[0] / (steps - start)
        assert p.contacts.min() == 4 or k < 5
    true = (p.pose[0, 2] - psi0) / WINDOW
    return {"true": true, "odometry": (p.odometry_pose[0, 2] - odo0) / WINDOW,
            "ekf": (p.ekf.mean[0, 2] - ekf0) / WINDOW,
            "b_robot": (rim[1] - rim[0]) / true, "b_cal": p.effective_track}


@pytest.fixture(scope="module")
def turns() -> dict[str, dict[str, float]]:
    default = _turn()
    b = default["b_robot"]
    return {"default": default, "matched": _turn(b), "long": _turn(1.1 * b)}


def test_matched_calibration_gives_the_true_yaw_rate(turns):
    t = turns["matched"]
    # the firmware's setpoints ω_R,L = (u ± r·b_cal/2)/R with b_cal = b_robot turn the
    # robot at the commanded rate u/ρ
    assert t["true"] == pytest.approx(SPEED / RADIUS, rel=2e-3)
    assert t["odometry"] == pytest.approx(t["true"], rel=2e-3)
    # the EKF without gyro or fixes is dead reckoning: the same heading
    assert t["ekf"] == pytest.approx(t["odometry"], rel=1e-12)
    # the robot's track did not move with the calibration (the premise of "matched")
    assert t["b_robot"] == pytest.approx(t["b_cal"], rel=2e-3)


def test_a_declared_ten_percent_track_mismatch_is_off_by_one_over_1_1(turns):
    t = turns["long"]
    expected = 1.0 / 1.1                       # b_robot / (1.1 b_robot): −9.09 %
    assert t["odometry"] / t["true"] == pytest.approx(expected, rel=2e-3)
    # the wheel-speed difference r·1.1·b_robot turns the robot 10 % faster than commanded,
    # while the odometry, dividing by the same long track, believes the commanded turn
    assert t["true"] == pytest.approx(1.1 * SPEED / RADIUS, rel=2e-3)
    assert t["odometry"] == pytest.approx(SPEED / RADIUS, rel=2e-3)
    # the same ratio from the track this run's robot turned with
    assert t["odometry"] / t["true"] == pytest.approx(t["b_robot"] / t["b_cal"], rel=1e-6)


def test_default_calibration_is_off_by_the_robots_slip(turns):
    # the closed-form calibration chi·2c = 0.5777 m against the robot's measured track:
    # the ratio is their quotient (the robot chapter's chi table: 0.25 to 0.42 %)
    t = turns["default"]
    assert t["b_cal"] == pytest.approx((1.0 + (0.1345 / 0.197) ** 2) * 2 * 0.197, rel=1e-12)
    ratio = t["odometry"] / t["true"]
    assert ratio == pytest.approx(t["b_robot"] / t["b_cal"], rel=1e-6)
    assert 1.0 < ratio < 1.005
    assert t["odometry"] == pytest.approx(SPEED / RADIUS, rel=2e-3)
