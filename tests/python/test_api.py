"""The Python package over libhgvopt (python/hgvopt), against the command.
usage: python3 tests/python/test_api.py  with HGVOPT_LIBRARY (or an
installed package), HGV_CLI (the hgvopt binary) and HGV_SOURCE_DIR set.
Checks: Betts' Shuttle optimum; the summary dict is the command's summary
JSON key for key and value for value (timing aside) and the trajectory
arrays are its CSV columns; overrides with units; errors raise
hgvopt.Error with the status and the library's message."""
import csv
import json
import os
import subprocess
import tempfile
import unittest

import hgvopt

SRC = os.environ.get("HGV_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("HGV_CLI")
SHUTTLE = os.path.join(SRC, "problems", "shuttle-max-crossrange.ini")
HGV_RANGE = os.path.join(SRC, "problems", "hgv-a1-max-range.ini")
HEURISTICS = os.path.join(SRC, "problems", "hgv-a1-heuristics.ini")
WALL_CLOCK = {"timing", "time_s"}  # wall-clock fields of a solve's summary


def strip_timing(d, inside_mesh=False):
    if isinstance(d, dict):
        return {k: strip_timing(v, inside_mesh or k in ("mesh", "coarse_start")) for k, v in d.items()
                if not (k == "timing" or (inside_mesh and k == "time_s"))}
    if isinstance(d, list):
        return [strip_timing(v, inside_mesh) for v in d]
    return d


def cli(*args):
    with tempfile.TemporaryDirectory() as tmp:
        json_path = os.path.join(tmp, "s.json")
        cmd, rest = args[0], args[1:]
        extra = ["--csv", os.path.join(tmp, "t.csv" if cmd == "solve" else "csv")]
        subprocess.run([CLI, cmd, *rest, "--json", json_path, *extra, "--quiet"], check=True)
        with open(json_path) as f:
            doc = json.load(f)
        if cmd == "solve":
            tables = {doc["problem"]: read_csv(os.path.join(tmp, "t.csv"))}
            doc["csv"] = None  # names the CLI's own file; the API names none
        else:
            tables = {c["name"]: read_csv(os.path.join(tmp, "csv", c["name"] + ".csv")) for c in doc["cases"]}
            for c in doc["cases"]:
                del c["csv"]  # names the CLI's own file; the API writes none
        return doc, tables


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: [float(r[j]) for r in rows[1:]] for j, name in enumerate(rows[0])}


class Shuttle(unittest.TestCase):
    def test_betts_optimum(self):
        s = hgvopt.solve(SHUTTLE)
        # Betts (2010), Table 6.3: 34.1412 deg at tf = 2008.59 s; half a unit of his last digit.
        self.assertLessEqual(abs(s.summary["final"]["latitude_deg"] - 34.1412), 0.5e-4)
        self.assertLessEqual(abs(s.summary["final"]["time_s"] - 2008.59), 0.5e-2)
        self.assertEqual(s.summary["status"], "ok")
        tr = s.trajectory
        self.assertEqual(len(tr["time_s"]), 2 * s.summary["intervals"] + 1)  # Hermite-Simpson points
        # the same double, printed to 12 significant digits in both
        self.assertAlmostEqual(tr["latitude_deg"][-1], s.summary["final"]["latitude_deg"], delta=1e-10)

    def test_betts_optimum_radau(self):
        # Radau of degree 4 on 20 intervals: the optimum (the final latitude) to 7 digits
        # (results/bench/radau.md), so Betts' digits to half a unit (tf, not optimised, only to
        # 0.01 s there); 4 points an interval and the end
        s = hgvopt.solve(SHUTTLE, solve__method="radau-4", solve__intervals=20)
        self.assertEqual((s.summary["status"], s.summary["method"]), ("ok", "radau-4"))
        self.assertLessEqual(abs(s.summary["final"]["latitude_deg"] - 34.1412), 0.5e-4)
        self.assertEqual(len(s.trajectory["time_s"]), 4 * 20 + 1)

    @unittest.skipUnless(CLI, "HGV_CLI not set")
    def test_same_as_command(self):
        doc, tables = cli("solve", SHUTTLE)
        s = hgvopt.solve(SHUTTLE)
        # the same writer on the same NLP solution (deterministic): equal outside wall-clock times
        self.assertEqual(strip_timing(s.summary), strip_timing(doc))
        self.assertEqual(list(s.trajectory), list(tables["shuttle-max-crossrange"]))
        for name, col in tables["shuttle-max-crossrange"].items():
            self.assertEqual(s.trajectory[name].tolist(), col, name)


class Simulate(unittest.TestCase):
    @unittest.skipUnless(CLI, "HGV_CLI not set")
    def test_same_as_command(self):
        doc, tables = cli("simulate", HEURISTICS)
        m = hgvopt.simulate(HEURISTICS)
        self.assertEqual(m.summary, doc)  # deterministic RK4, no timing fields
        self.assertEqual(list(m.trajectories), [c["name"] for c in doc["cases"]])
        for case, table in tables.items():
            self.assertEqual(list(m.trajectories[case]), list(table))
            for name, col in table.items():
                self.assertEqual(m.trajectories[case][name].tolist(), col, f"{case} {name}")


class Overrides(unittest.TestCase):
    def test_units_and_si(self):
        a = hgvopt.solve(HGV_RANGE, **{"limits.heat_flux": "1.8 MW/m2"})
        b = hgvopt.solve(HGV_RANGE, limits__heat_flux=1.8e6)  # a Python number is SI
        self.assertEqual(strip_timing(a.summary), strip_timing(b.summary))
        self.assertEqual(a.summary["limits"]["heat_flux_W_m2"], 1.8e6)
        # the limit binds (unlimited peak ~2 MW/m2); Ipopt's constraint tolerance 1e-8 of the scaled limit
        self.assertLessEqual(a.summary["peak"]["heat_flux_W_m2"], 1.8e6 * (1 + 1e-8))
        self.assertGreater(a.summary["peak"]["heat_flux_W_m2"], 1.8e6 * (1 - 1e-6))


class Errors(unittest.TestCase):
    def assertError(self, name, pattern, fn, *args, **kw):
        with self.assertRaises(hgvopt.Error) as cm:
            fn(*args, **kw)
        self.assertEqual(cm.exception.name, name)
        self.assertEqual(hgvopt.status_name(cm.exception.status), name)
        self.assertRegex(cm.exception.message, pattern)
        return cm.exception

    def test_bad_unit(self):
        self.assertError("HGV_ERR_INPUT", r"limits\.heat_flux: .*'km', which is a length",
                         hgvopt.solve, SHUTTLE, limits__heat_flux="5 km")

    def test_unknown_key(self):
        self.assertError("HGV_ERR_INPUT", r"limits\.nonsense", hgvopt.solve, SHUTTLE, limits__nonsense=1)

    def test_bad_method(self):
        self.assertError("HGV_ERR_INPUT", r"solve\.method", hgvopt.solve, SHUTTLE, solve__method="euler")

    def test_missing_file(self):
        self.assertError("HGV_ERR_IO", r"no-such-file\.ini", hgvopt.simulate, "no-such-file.ini")

    def test_no_solve_section(self):
        self.assertError("HGV_ERR_INPUT", r"no \[solve\] section", hgvopt.solve, HEURISTICS)

    def test_recheck_failure_keeps_diagnosis(self):
        # HGV-A1 on N = 25 converges but misses the 1e-3 recheck tolerance (e2e_solve.sh)
        e = self.assertError("HGV_ERR_RECHECK", r"differs from the optimiser", hgvopt.solve, HGV_RANGE,
                             solve__intervals=25)
        self.assertEqual(e.summary["status"], "recheck-failed")
        self.assertEqual(e.summary["diagnosis"]["stage"], "recheck")
        # the converged solution is kept (README "Outputs"): 2N + 1 Hermite-Simpson points,
        # its last row the JSON's final state (one double, 12 digits in both)
        self.assertIs(e.summary["has_solution"], True)
        self.assertEqual(len(e.trajectory["time_s"]), 2 * 25 + 1)
        self.assertAlmostEqual(e.trajectory["time_s"][-1], e.summary["final"]["time_s"], delta=1e-8)


if __name__ == "__main__":
    unittest.main(verbosity=2)
