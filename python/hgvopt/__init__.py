"""hgvopt from Python: solve and simulate problem files with libhgvopt.

    import hgvopt
    sol = hgvopt.solve("problems/shuttle-max-crossrange.ini")
    sol.summary["final"]["latitude_deg"]          # the summary JSON, as a dict
    sol.trajectory["altitude_m"]                  # numpy arrays named like the CSV columns
    sim = hgvopt.simulate("problems/hgv-a1-heuristics.ini")
    sim.trajectories["glide"]["downrange_m"]

Overrides set problem keys as `hgvopt sweep --vary` does, with units:
``hgvopt.solve(path, **{"limits.heat_flux": "5 MW/m2"})`` or, as keyword
names, ``limits__heat_flux="5 MW/m2"`` (``__`` stands for the dot). Text
follows the problem file's rule (a dimensional key needs its unit); a Python
number (int or float) is the SI value. Library errors raise hgvopt.Error.

The shared library is found at $HGVOPT_LIBRARY, else next to an installed
package (lib/python3/dist-packages/hgvopt -> lib/libhgvopt.so.0), else by
the dynamic loader's search (LD_LIBRARY_PATH).
"""
import ctypes
import json
import os

import numpy as np

__all__ = ["Error", "Result", "Trajectory", "solve", "simulate", "status_name"]


class Error(Exception):
    """A library call failed: .status (hgv_status number), .name
    ("HGV_ERR_INPUT", ...), .message (file:line: key: sentence),
    .summary (the summary JSON of a diagnosed failed solve, else None) and
    .trajectory (the solution of a solve that converged but failed a later
    check, the recheck or the mesh tolerance: summary["has_solution"]; else
    None)."""

    def __init__(self, status, message, summary=None, trajectory=None):
        self.status = status
        self.name = status_name(status)
        self.message = message
        self.summary = summary
        self.trajectory = trajectory
        super().__init__(f"{self.name}: {message}")


class Trajectory(dict):
    """Column name (unit-suffixed, as in the CSV: "time_s", "altitude_m",
    "latitude_deg", ...) -> numpy array; .name is the problem or case."""

    def __init__(self, name, columns):
        super().__init__(columns)
        self.name = name


class Result:
    """.summary: the summary JSON as a dict; .trajectories: name ->
    Trajectory (one for a solve, one per case for a simulate);
    .trajectory: the first (a solve's only) trajectory."""

    def __init__(self, summary, trajectories):
        self.summary = summary
        self.trajectories = trajectories

    @property
    def trajectory(self):
        return next(iter(self.trajectories.values()))


def _load_library():
    path = os.environ.get("HGVOPT_LIBRARY")
    if not path:
        try:
            from . import _paths  # written by CMake on install
            here = os.path.dirname(os.path.abspath(__file__))
            cand = os.path.normpath(os.path.join(here, _paths.LIBDIR_FROM_PACKAGE, "libhgvopt.so.0"))
            path = cand if os.path.exists(cand) else None
        except ImportError:
            path = None
    lib = ctypes.CDLL(path or "libhgvopt.so.0")
    P, S, I, D = ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.POINTER(ctypes.c_double)
    for name, res, args in [
        ("hgv_api_new", P, []),
        ("hgv_api_free", None, [P]),
        ("hgv_api_load", I, [P, S]),
        ("hgv_api_set", I, [P, S, S]),
        ("hgv_api_set_number", I, [P, S, ctypes.c_double]),
        ("hgv_api_solve", I, [P]),
        ("hgv_api_simulate", I, [P]),
        ("hgv_api_message", S, [P]),
        ("hgv_api_status_name", S, [I]),
        ("hgv_api_summary_json", S, [P]),
        ("hgv_api_trajectory_count", I, [P]),
        ("hgv_api_trajectory_name", S, [P, I]),
        ("hgv_api_trajectory_rows", I, [P, I]),
        ("hgv_api_trajectory_columns", I, [P, I]),
        ("hgv_api_column_name", S, [P, I, I]),
        ("hgv_api_column", D, [P, I, I]),
    ]:
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib


_lib = _load_library()


def status_name(status):
    """The hgv_status enum name of a status number."""
    return _lib.hgv_api_status_name(status).decode()


def _number(value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError("problem keys take a number (SI) or text with a unit, not %s" % type(value).__name__)
    return float(value)


class _Session:
    def __init__(self):
        self.h = _lib.hgv_api_new()
        if not self.h:
            raise MemoryError("hgv_api_new")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        _lib.hgv_api_free(self.h)

    def check(self, status, with_summary=False):
        if status != 0:
            summary = self.summary() if with_summary else None
            kept = list(self.trajectories().values()) if with_summary else []
            raise Error(status, _lib.hgv_api_message(self.h).decode(), summary, kept[0] if kept else None)

    def summary(self):
        text = _lib.hgv_api_summary_json(self.h)
        return json.loads(text.decode()) if text else None

    def trajectories(self):
        out = {}
        for i in range(_lib.hgv_api_trajectory_count(self.h)):
            rows = _lib.hgv_api_trajectory_rows(self.h, i)
            cols = {}
            for j in range(_lib.hgv_api_trajectory_columns(self.h, i)):
                name = _lib.hgv_api_column_name(self.h, i, j).decode()
                cols[name] = np.ctypeslib.as_array(_lib.hgv_api_column(self.h, i, j), (rows,)).copy()
            name = _lib.hgv_api_trajectory_name(self.h, i).decode()
            out[name] = Trajectory(name, cols)
        return out


def _run(action, path, overrides):
    with _Session() as s:
        s.check(_lib.hgv_api_load(s.h, os.fsencode(path)))
        for key, value in overrides.items():
            k = key.replace("__", ".").encode()
            if isinstance(value, str):  # as a problem file writes it: "5 MW/m2"
                s.check(_lib.hgv_api_set(s.h, k, value.encode()))
            else:  # a Python number is the SI value
                s.check(_lib.hgv_api_set_number(s.h, k, _number(value)))
        s.check(action(s.h), with_summary=True)
        return Result(s.summary(), s.trajectories())


def solve(path, **overrides):
    """Solve the [solve] section of problem file path (as `hgvopt solve`),
    after setting the overrides. A Result; hgvopt.Error when the solve
    fails (its .summary holds the diagnosis JSON when there is one)."""
    return _run(_lib.hgv_api_solve, path, overrides)


def simulate(path, **overrides):
    """Fly every [case] of problem file path (as `hgvopt simulate`), after
    setting the overrides. A Result with one trajectory per case."""
    return _run(_lib.hgv_api_simulate, path, overrides)
