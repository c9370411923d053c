"""TOPP-RA (the `toppra` package) timed on `popup bench`'s 7-DOF path.

`popup bench --toppra PYTHON` runs this file with PYTHON (an interpreter
that has toppra: `python3 -m venv V && V/bin/pip install toppra==0.6.10`)
and alternates its own runs with this one's, so that both see the machine
in the same state.

Protocol, one JSON object per line: first this script writes
{"toppra": version, "numpy": ..., "scipy": ..., "python": ...} (or
{"error": why} and exits); then, for each request
{"waypoints": [[rad; 7]; m], "vmax": [rad/s; 7], "amax": [rad/s²; 7],
"intervals": N}, it answers {"ms": wall time, "duration": s} (or
{"error": why}).

The same problem as popup's: a not-a-knot spline through the waypoints at
uniform s on [0, 1] (built once per waypoint set, outside the timing, as
popup's path is an input), symmetric joint velocity limits, joint
acceleration limits with the "interpolation" discretisation, N uniform
intervals, rest to rest. Timed, as popup's `ra` prep + solve: the
constraints' construction, TOPPRA's set-up (it evaluates the path and the
constraints at the grid points) and compute_parameterization(0, 0), with
the seidel solver wrapper (toppra's own LP solver, compiled).
"""
import json
import sys
import time


def reply(obj):
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def main():
    try:
        from importlib.metadata import version

        import numpy as np
        import toppra as ta
        import toppra.algorithm as algo
        import toppra.constraint as constraint
    except Exception as e:  # noqa: BLE001 - reported to popup, which names the interpreter
        reply({"error": f"cannot import toppra ({type(e).__name__}: {e})"})
        return
    ta.setup_logging("WARNING")
    reply(
        {
            "toppra": version("toppra"),
            "numpy": version("numpy"),
            "scipy": version("scipy"),
            "python": sys.version.split()[0],
        }
    )
    paths = {}
    for line in sys.stdin:
        if not line.strip():
            continue
        try:
            req = json.loads(line)
            key = json.dumps(req["waypoints"])
            if key not in paths:
                wp = np.array(req["waypoints"], dtype=float)
                ss = np.linspace(0.0, 1.0, wp.shape[0])
                paths[key] = ta.SplineInterpolator(ss, wp, bc_type="not-a-knot")
            path = paths[key]
            vmax = np.array(req["vmax"], dtype=float)
            amax = np.array(req["amax"], dtype=float)
            grid = np.linspace(0.0, 1.0, int(req["intervals"]) + 1)
            t0 = time.perf_counter()
            vel = constraint.JointVelocityConstraint(vmax)
            acc = constraint.JointAccelerationConstraint(
                np.vstack((-amax, amax)).T,
                discretization_scheme=constraint.DiscretizationType.Interpolation,
            )
            inst = algo.TOPPRA([vel, acc], path, gridpoints=grid, solver_wrapper="seidel")
            _, sd, _ = inst.compute_parameterization(0, 0)
            t1 = time.perf_counter()
            if sd is None or np.isnan(sd).any():
                reply({"error": "toppra found no parameterization"})
                continue
            duration = float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))
            reply({"ms": (t1 - t0) * 1e3, "duration": duration})
        except Exception as e:  # noqa: BLE001
            reply({"error": f"{type(e).__name__}: {e}"})


if __name__ == "__main__":
    main()
