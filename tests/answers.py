"""The numbers that matter of a summary JSON, and their comparison with an
answer file (results/answers/*.json) to stated tolerances.

    python3 tests/answers.py extract KIND PROBLEM SUMMARY.json > ANSWER.json
    python3 tests/answers.py compare ANSWER.json SUMMARY.json

KIND is solve or simulate. Solve: status, intervals, objective_value,
final{...} (tf, final state, downrange, cross-range), peak{...} and
recheck.passed. Simulate, per case: stop_reason, steps, final{...}, peak{...}.

Tolerances, |got - want| <= rtol max(|got|, |want|) + atol:
  solve objective_value  rtol 1e-6: Ipopt stops at tol 1e-8 on the scaled
      NLP and the objective is stationary at the optimum, so it is the
      best-determined number; 1e-6 allows for other BLAS / MUMPS rounding.
  solve final state, tf, peaks  rtol 1e-5: first order in the iterate's
      error, which is the KKT residual (1e-8) times the conditioning of the
      reduced KKT system; 1e-5 leaves three orders above the tolerance.
  simulate (every number)  rtol 1e-9: a fixed-step RK4 is deterministic,
      and the JSON prints 12 significant digits; 1e-9 leaves room for libm
      differences between platforms only, far below the RK4 error.
  atol (values that are exactly 0, e.g. a cross-range): 1e-6 of the
      number's unit (m, s, deg, m/s, W/m2, Pa, g) for a simulate, 1e-4 for a
      solve (Ipopt's 1e-8 on quantities scaled by 1e3 .. 1e7).
  strings, integers and booleans (status, stop_reason, steps, intervals,
      recheck.passed) exactly.
  per problem (TOL_PROBLEM): the final heading of hgv-a1-keep-out.ini, a
      maximum downrange whose last stretch banks at low dynamic pressure, so
      the heading barely moves the objective: with the objective equal to
      1e-9 it came out -0.5508, -0.5571 and -0.5576 deg under three
      orderings of the same KKT systems (dense and structural patterns,
      fence constraints): rtol 1e-2, atol 1e-2 deg.
"""
import json
import sys

TOL = {
    "solve.objective_value": (1e-6, 1e-4),
    "solve": (1e-5, 1e-4),
    "simulate": (1e-9, 1e-6),
}


def extract(kind, problem, doc):
    if kind == "solve":
        values = {
            "status": doc["status"],
            "intervals": doc["intervals"],
            "objective_value": doc["objective_value"],
            "final": doc["final"],
            "peak": doc["peak"],
            "recheck.passed": doc["recheck"]["passed"] if doc.get("recheck") else None,
        }
    else:
        values = {c["name"]: {"stop_reason": c["stop_reason"], "steps": c["steps"], "final": c["final"],
                              "peak": c["peak"]} for c in doc["cases"]}
    return {"problem": problem, "kind": kind, "values": values}


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, prefix + k + "."))
        else:
            out[prefix + k] = v
    return out


TOL_PROBLEM = {
    ("problems/hgv-a1-keep-out.ini", "final.heading_deg"): (1e-2, 1e-2),
}


def tolerance(kind, key, problem=None):
    if (problem, key) in TOL_PROBLEM:
        return TOL_PROBLEM[(problem, key)]
    return TOL.get(kind + "." + key, TOL[kind])


def compare(answer, doc):
    """Lines of every mismatch (empty: all within tolerance), and the count checked."""
    kind = answer["kind"]
    want = flatten(answer["values"])
    got = flatten(extract(kind, answer["problem"], doc)["values"])
    bad = []
    for key in sorted(set(want) | set(got)):
        w, g = want.get(key, "<missing>"), got.get(key, "<missing>")
        number = all(isinstance(v, float) or (isinstance(v, int) and not isinstance(v, bool)) for v in (w, g))
        if number and not (isinstance(w, int) and isinstance(g, int)):
            rtol, atol = tolerance(kind, key, answer["problem"])
            if abs(g - w) > rtol * max(abs(g), abs(w)) + atol:
                bad.append(f"{key}: {g!r}, answer {w!r} (rtol {rtol:g}, atol {atol:g}, "
                           f"off by {abs(g - w) / max(abs(w), 1e-300):.2e} relative)")
        elif w != g:
            bad.append(f"{key}: {g!r}, answer {w!r} (exact)")
    return bad, len(want)


def main(argv):
    if len(argv) == 5 and argv[1] == "extract":
        with open(argv[4]) as f:
            doc = json.load(f)
        json.dump(extract(argv[2], argv[3], doc), sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    if len(argv) == 4 and argv[1] == "compare":
        with open(argv[2]) as f:
            answer = json.load(f)
        with open(argv[3]) as f:
            doc = json.load(f)
        bad, n = compare(answer, doc)
        for line in bad:
            print(f"{answer['problem']}: {line}")
        if not bad:
            print(f"{answer['problem']}: {n} values within tolerance")
        return 1 if bad else 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
