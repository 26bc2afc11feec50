"""Update time of ``View.show(q)`` (goal: <= 5 ms per update, to follow a slider drag).

Prints a table per display mode: robot, joints, median and 95th percentile ms per update,
and the ratio to the 5 ms goal.

- ``iframe``: this process talks to the kernel's meshcat server over ZeroMQ (one round trip
  per node).
- ``widget``: measured inside a real Jupyter kernel (started with jupyter_client), where each
  update is encoded and published on the kernel's IOPub channel as one comm message, the way
  it reaches the browser.

Run: ``.venv/bin/python benchmarks/bench_view.py``.
"""

import json
import sys
import time

import numpy as np

GOAL_MS = 5.0
ROBOTS = ["planar_2r", "scara", "stanford_arm", "puma560", "puma560_mdh", "ur5"]


def bench(name, updates=300, seed=0):
    """Median and 95th percentile ms of ``View.show`` for random q within the limits."""
    import dhlab
    from dhlab.viz import View

    robot = dhlab.load_robot(name)
    view = View(robot)
    rng = np.random.default_rng(seed)
    Q = robot.limits[:, 0] + (robot.limits[:, 1] - robot.limits[:, 0]) * rng.random((updates, robot.n))
    times = []
    for q in Q:
        t0 = time.perf_counter()
        view.show(q)
        times.append((time.perf_counter() - t0) * 1e3)
    return robot.joint_types, float(np.median(times)), float(np.percentile(times, 95))


def bench_all():
    return {name: bench(name) for name in ROBOTS}


def in_kernel(timeout=300):
    """Run :func:`bench_all` in a fresh Jupyter kernel, where the default mode is ``"widget"``."""
    from jupyter_client.manager import start_new_kernel

    km, kc = start_new_kernel(kernel_name="python3")
    try:
        code = (
            f"import sys, json; sys.path.insert(0, {str(__import__('pathlib').Path(__file__).parent)!r})\n"
            "import bench_view\nfrom dhlab.viz import _display\n"
            "print(json.dumps({'mode': _display.display_mode(), 'rows': bench_view.bench_all()}))"
        )
        out = []

        def collect(msg):
            if msg["msg_type"] == "stream" and msg["content"]["name"] == "stdout":
                out.append(msg["content"]["text"])
            elif msg["msg_type"] == "error":
                raise RuntimeError("\n".join(msg["content"]["traceback"]))

        reply = kc.execute_interactive(code, timeout=timeout, output_hook=collect)
        if reply["content"]["status"] != "ok":
            raise RuntimeError(f"the benchmark failed in the kernel: {reply['content']}")
        return json.loads("".join(out).strip().splitlines()[-1])
    finally:
        kc.stop_channels()
        km.shutdown_kernel(now=True)


def table(mode, rows):
    print(f"== mode {mode}")
    print(f"{'robot':<14} {'joints':<7} {'median ms':>10} {'p95 ms':>8} {'median / goal':>14}")
    for name, (joints, med, p95) in rows.items():
        print(f"{name:<14} {joints:<7} {med:>10.3f} {p95:>8.3f} {med / GOAL_MS:>14.3f}")


def main():
    from dhlab.viz import configure

    configure("iframe")
    table("iframe (meshcat server on 127.0.0.1, ZeroMQ)", bench_all())
    result = in_kernel()
    table(f"{result['mode']} (comm messages, in a Jupyter kernel)", result["rows"])
    print(f"goal: <= {GOAL_MS} ms per update")


if __name__ == "__main__":
    sys.exit(main())
