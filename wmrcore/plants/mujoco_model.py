"""The Pioneer 3-AT as a MuJoCo model (MJCF), generated from ``wmrcore/data/p3at_mujoco.json``.

The robot (Todorov et al. 2012 for the engine): a rigid chassis on a free joint and four
wheels on hinge joints at the wheel centres of MobileRobots' ROS description
(``pioneer3at.urdf.xacro``): half-wheelbase ``a = 0.1345 m``, half-track
``c = 0.197 m``, wheel radius ``R = 0.111 m``; chassis 22.6 kg, wheels 1.2 kg each.
Each wheel touches a flat floor through a sphere of radius ``R`` (point contact below
the axle) with isotropic Coulomb friction (elliptic cone) of coefficient ``friction``;
the contact softness (MuJoCo's ``solref``/``solimp``) stands in for the tyres.  Each
wheel is driven by a velocity servo (an assumption: no P3-AT motor data is published).

Skid steering: a four-wheel robot cannot turn without its wheels slipping sideways, so
it turns more slowly than a differential-drive robot of the same track would.  For
rigid wheels, Coulomb friction and equal loads the ratio of the effective to the
geometric track is (:func:`chi_closed_form`)

    χ = 1 + (a/c)²   ≈ 1.466 here,

independent of the friction coefficient; the firmware's calibration stands for
``b_eff = χ · 2c``.

The functions::

    load()              the data file (a deep copy)
    geometry()          a, c, R, the geometric track and the closed-form χ
    chi_closed_form()   1 + (a/c)²
    mjcf(...)           the MJCF text for given friction and physics step
    build(...)          a compiled ``mujoco.MjModel``

"""

from __future__ import annotations

import copy
import json
from functools import lru_cache
from importlib import resources
from typing import Any

from ..errors import missing_extra

__all__ = ["DATA_FILE", "load", "geometry", "chi_closed_form", "mjcf", "build",
           "WHEELS", "import_mujoco"]

#: Package-relative location of the data file.
DATA_FILE = "data/p3at_mujoco.json"
#: Wheel names in actuator order: front left, rear left, front right, rear right.
WHEELS: tuple[str, ...] = ("front_left", "rear_left", "front_right", "rear_right")


@lru_cache(maxsize=1)
def _read() -> dict[str, Any]:
    text = resources.files("wmrcore").joinpath(DATA_FILE).read_text(encoding="utf-8")
    return json.loads(text)


def load() -> dict[str, Any]:
    """The data file as a dict (a deep copy: callers may modify it)."""
    return copy.deepcopy(_read())


def import_mujoco() -> Any:
    """Import :mod:`mujoco`, or raise an ``ImportError`` that says how to install it."""
    try:
        import mujoco
    except ImportError as exc:  # mujoco is the extra [physics] (pinned in environment.txt)
        raise missing_extra("mujoco", "physics", "plant='mujoco'") from exc
    return mujoco


def chi_closed_form(a: float | None = None, c: float | None = None) -> float:
    """``χ = 1 + (a/c)²``: effective over geometric track of a four-wheel skid-steer robot.

    Parameters
    ----------
    a, c : float, optional
        Half-wheelbase and half-track [m] (defaults: the P3-AT's, from the data file).
    """
    g = _read()["geometry"]
    a = float(g["half_wheelbase"]) if a is None else float(a)
    c = float(g["half_track"]) if c is None else float(c)
    return 1.0 + (a / c) ** 2


def geometry() -> dict[str, float]:
    """``half_wheelbase``, ``half_track``, ``wheel_radius``, ``track`` (2c) [m], ``chi``."""
    g = _read()["geometry"]
    a, c = float(g["half_wheelbase"]), float(g["half_track"])
    return {"half_wheelbase": a, "half_track": c, "wheel_radius": float(g["wheel_radius"]),
            "track": 2.0 * c, "chi": chi_closed_form(a, c)}


def _vec(v: Any) -> str:
    return " ".join(f"{float(x):.12g}" for x in v)


def mjcf(friction: float | None = None, timestep: float | None = None,
         kv: float | None = None, armature: float | None = None) -> str:
    """The MJCF of the robot on a flat floor.

    Parameters
    ----------
    friction : float, optional
        Sliding friction coefficient of wheel and floor (default: the data file's 1.0).
    timestep : float, optional
        Physics step [s] (default: the data file's).
    kv : float, optional
        Servo damping [N m s/rad] (default: the data file's).
    armature : float, optional
        Drive-train inertia added to each wheel joint [kg m²] (default: the data file's).

    Returns
    -------
    str
        The model's XML.  Actuators in the order of :data:`WHEELS`; the chassis free joint
        first in ``qpos``/``qvel``, then the four wheel hinges in the same order.
    """
    d = _read()
    g, m, ct = d["geometry"], d["mass"], d["contact"]
    mu = float(ct["friction"] if friction is None else friction)
    dt = float(d["physics"]["timestep"] if timestep is None else timestep)
    gain = float(d["actuator"]["kv"] if kv is None else kv)
    arm = float(d["actuator"]["armature"] if armature is None else armature)
    a, c, R = float(g["half_wheelbase"]), float(g["half_track"]), float(g["wheel_radius"])
    h = float(g["wheel_height"])
    box = d["display"]["body_size"]
    pos = {"front_left": (a, c), "rear_left": (-a, c), "front_right": (a, -c),
           "rear_right": (-a, -c)}
    fr = f"{mu:.12g} 0 0"
    solref = _vec(ct["solref"])
    solimp = _vec(ct["solimp"])
    wheels = []
    for name in WHEELS:
        x, y = pos[name]
        wheels.append(
            f'      <body name="{name}" pos="{x:.12g} {y:.12g} {h:.12g}">\n'
            f'        <joint name="{name}" type="hinge" axis="0 1 0" '
            f'armature="{arm:.12g}"/>\n'
            f'        <inertial pos="0 0 0" mass="{float(m["wheel"]):.12g}" '
            f'diaginertia="{_vec(d["urdf"]["values"]["wheel_inertia_xyz"])}"/>\n'
            f'        <geom name="{name}" type="sphere" size="{R:.12g}" contype="1" '
            f'conaffinity="0" condim="{int(ct["condim"])}" friction="{fr}" '
            f'solref="{solref}" solimp="{solimp}"/>\n'
            f'      </body>')
    kp = float(d["actuator"]["kp"])
    actuators = "\n".join(
        f'    <intvelocity name="{n}" joint="{n}" kp="{kp:.12g}" kv="{gain:.12g}" '
        f'actrange="-1e12 1e12"/>' for n in WHEELS)
    return f"""<mujoco model="pioneer3at">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{dt:.12g}" integrator="{d['physics']['integrator']}" \
cone="{ct['cone']}"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 1" contype="1" conaffinity="1" \
condim="{int(ct['condim'])}" friction="{fr}" solref="{solref}" solimp="{solimp}"/>
    <body name="chassis" pos="0 0 0">
      <freejoint name="chassis"/>
      <inertial pos="0 0 {float(m['chassis_com_height']):.12g}" \
mass="{float(m['chassis']):.12g}" diaginertia="{_vec(m['chassis_inertia_xyz'])}"/>
      <geom name="body" type="box" size="{_vec([0.5 * float(s) for s in box])}" \
pos="0 0 {h + 0.5 * float(box[2]) - R:.12g}" contype="0" conaffinity="0" mass="0" \
rgba="0.85 0 0 1"/>
{chr(10).join(wheels)}
    </body>
  </worldbody>
  <actuator>
{actuators}
  </actuator>
</mujoco>
"""


def build(friction: float | None = None, timestep: float | None = None,
          kv: float | None = None, armature: float | None = None) -> Any:
    """A compiled ``mujoco.MjModel`` of :func:`mjcf` (same parameters)."""
    mujoco = import_mujoco()
    return mujoco.MjModel.from_xml_string(mjcf(friction, timestep, kv, armature))
