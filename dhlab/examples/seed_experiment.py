"""The seed's experiment, reproduced: joint angles checked in a physics engine.

The planar 3R arm and the Puma 560 each follow a joint trajectory (quintic) and a Cartesian
straight line (solved sample by sample by closed-form IK) in headless PyBullet. For every
run the report gives

* the kinematic error: PyBullet reset to each sample's q, every link frame compared with
  dhlab's FK (goal <= 1e-6 m);
* the tracking error: PyBullet's POSITION_CONTROL motors drive the arm along the
  trajectory in simulated real time, end effector compared with FK of the commanded q;

and writes the trajectory and the per-sample errors as CSV.

Run it with ``python -m dhlab.examples.seed_experiment [--out DIR]``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from .. import load_robot
from ..sim import validate
from ..trajectory import joint_trajectory, line

KINEMATIC_GOAL = 1e-6  # m
#: Sample period: a whole number (2) of PyBullet's 1/240 s steps, so playback has no sampling sawtooth
#: (notebook 12, section 3; :func:`dhlab.sim.physics_steps`).
DT = 1 / 120

# (robot, joint start, joint goal, line offset) in degrees and metres
RUNS = {
    "planar_3r": ([0.0, 0.0, 0.0], [30.0, 45.0, -60.0], [-0.6, -0.3, 0.0]),
    "puma560": ([0.0, 30.0, -60.0, 0.0, 40.0, 0.0], [40.0, 10.0, -30.0, 30.0, 60.0, -20.0], [0.0, 0.2, -0.1]),
}


def trajectories(name, duration=2.0, dt=DT):
    """The two trajectories of one robot: {"joint": Trajectory, "line": Trajectory}.

    Examples
    --------
    >>> robot, trajs = trajectories("planar_3r", duration=0.25)  # dt = DT = 1/120 s
    >>> robot.name, sorted(trajs), len(trajs["joint"]), len(trajs["line"])
    ('Planar 3R', ['joint', 'line'], 31, 31)
    """
    robot = load_robot(name)
    q_start, q_goal, offset = RUNS[name]
    q0, q1 = np.radians(q_start), np.radians(q_goal)
    joint = joint_trajectory(q0, q1, duration, profile="quintic", dt=dt, robot=robot)
    T0 = robot.fk(q1)
    T1 = T0.copy()
    T1[:3, 3] += offset
    cart = line(robot, T0, T1, duration, profile="quintic", dt=dt, q0=q1)
    return robot, {"joint": joint, "line": cart}


def run(out=None, duration=2.0, dt=DT):
    """Run every experiment; returns a list of result rows (dicts) and writes CSVs to ``out``.

    A short run (0.1 s of each trajectory; the report uses ``duration=2.0``):

    >>> rows = run(duration=0.1)
    >>> len(rows), max(r["kinematic_m"] for r in rows) <= KINEMATIC_GOAL
    (4, True)
    """
    rows = []
    out = Path(out) if out is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    for name in RUNS:
        robot, trajs = trajectories(name, duration, dt)
        for kind, traj in trajs.items():
            df = validate(robot, traj)
            row = {
                "robot": name,
                "trajectory": kind,
                "samples": len(traj),
                "kinematic_m": float(df["kin_pos_all_m"].max()),
                "kinematic_rad": float(df["kin_rot_all_rad"].max()),
                "tracking_m": float(df["track_pos_m"].max()),
                "tracking_rad": float(df["track_rot_rad"].max()),
                "final_tracking_m": float(df["track_pos_m"].iloc[-1]),
                "real_time_factor": float(df.attrs["real_time_factor"]),
            }
            if out is not None:
                row["csv"] = str(traj.to_csv(out / f"{name}_{kind}.csv"))
                df.to_csv(out / f"{name}_{kind}_errors.csv", float_format="%.17g")
            rows.append(row)
    return rows


def report(rows) -> str:
    """The result rows of :func:`run` as a text table, with the verdict on the kinematic goal
    (every frame within ``KINEMATIC_GOAL`` of dhlab's FK).

    Parameters
    ----------
    rows : list of dict

    Returns
    -------
    str

    Examples
    --------
    >>> row = {"robot": "planar_3r", "trajectory": "joint", "samples": 201, "kinematic_m": 1e-9,
    ...        "kinematic_rad": 2e-9, "tracking_m": 0.01, "tracking_rad": 0.02, "final_tracking_m": 0.001,
    ...        "real_time_factor": 50.0}
    >>> print(report([row]).splitlines()[-1].split(". ")[0])
    kinematic goal <= 1e-06 m: met (worst 1.00e-09 m over every frame)
    """
    lines = [
        f"{'robot':10s} {'trajectory':10s} {'samples':>7s} {'kinematic (m)':>14s} "
        f"{'kin. (rad)':>11s} {'tracking (m)':>13s} {'track (rad)':>12s} {'final (m)':>10s} {'RTF':>5s}"
    ]
    for r in rows:
        lines.append(
            f"{r['robot']:10s} {r['trajectory']:10s} {r['samples']:7d} {r['kinematic_m']:14.2e} "
            f"{r['kinematic_rad']:11.2e} {r['tracking_m']:13.2e} {r['tracking_rad']:12.2e} "
            f"{r['final_tracking_m']:10.2e} {r['real_time_factor']:5.0f}"
        )
    worst = max(r["kinematic_m"] for r in rows)
    verdict = "met" if worst <= KINEMATIC_GOAL else "NOT met"
    lines.append(
        f"kinematic goal <= {KINEMATIC_GOAL:g} m: {verdict} (worst {worst:.2e} m over every frame). "
        "Tracking = PyBullet POSITION_CONTROL vs FK of the commanded q, end effector, "
        "worst over the run; final = at the last sample; RTF = real-time factor."
    )
    if any("csv" in r for r in rows):
        lines.append("CSV: " + ", ".join(r["csv"] for r in rows))
    return "\n".join(lines)


def main(argv=None):
    """``python -m dhlab.examples.seed_experiment [--out DIR]``: run every experiment, print the
    report, write the CSV files.

    Returns
    -------
    int
        0 when the kinematic goal is met, 1 otherwise.

    >>> import contextlib, io, tempfile
    >>> with tempfile.TemporaryDirectory() as out, contextlib.redirect_stdout(io.StringIO()) as text:
    ...     status = main(["--out", out, "--duration", "0.1"])
    >>> status, "kinematic goal <= 1e-06 m: met" in text.getvalue()
    (0, True)
    """
    parser = argparse.ArgumentParser(
        prog="python -m dhlab.examples.seed_experiment", description=__doc__.split("\n\n")[0]
    )
    parser.add_argument("--out", default="seed_experiment_out", help="directory for the CSV files")
    parser.add_argument("--duration", type=float, default=2.0, help="seconds of each trajectory (default 2)")
    args = parser.parse_args(argv)
    rows = run(args.out, duration=args.duration)
    print(report(rows))
    return 0 if max(r["kinematic_m"] for r in rows) <= KINEMATIC_GOAL else 1


if __name__ == "__main__":
    sys.exit(main())
