#!/usr/bin/env python3
"""Cross-check `dyad monitor` against RTAMT, an independent STL monitor.

Writes a seeded random two-signal trace as CSV, evaluates each formula with RTAMT's
discrete-time offline evaluator and with `dyad monitor --trace`, and fails on any
difference. With --bench, also times RTAMT on the 100,000-sample trace of the criterion
benchmark (properties/benches/monitor.rs) for the comparison in the README.

Usage: tools/rtamt_check.py PATH-TO-DYAD [--bench]   (needs `pip install rtamt==0.4.10`)
"""
import math
import random
import subprocess
import sys
import tempfile
import time

import rtamt

# (RTAMT syntax, Dyad syntax); bounds in seconds, period 10 ms.
PAIRS = [
    ("a <= 1", "a <= 1"),
    ("always(a >= -2)", "always (a >= -2)"),
    ("always[0:0.2](a >= 0)", "always[0 s, 0.2 s] (a >= 0)"),
    ("eventually[0.05:0.3](b > 1)", "eventually[0.05 s, 0.3 s] (b > 1)"),
    ("(a >= 0) until[0:0.5] (b >= 1)", "(a >= 0) until[0 s, 0.5 s] (b >= 1)"),
    ("(a >= 0) until (b >= 2)", "(a >= 0) until (b >= 2)"),
    ("(a >= 0) since[0.1:0.4] (b >= 1)", "(a >= 0) since[0.1 s, 0.4 s] (b >= 1)"),
    ("once[0.1:0.2](a >= 1)", "once[0.1 s, 0.2 s] (a >= 1)"),
    ("historically(b <= 2.5)", "historically (b <= 2.5)"),
    ("always((rise(a >= 0.5)) -> (eventually[0:0.3](b >= 0)))", "always (rise (a >= 0.5) -> eventually[0 s, 0.3 s] (b >= 0))"),
    ("(a >= 0) iff (b >= 0)", "(a >= 0) iff (b >= 0)"),
    ("prev(a >= 0) and next(b >= 0)", "prev (a >= 0) and next (b >= 0)"),
    ("fall(abs(a - b) <= 1)", "fall (abs(a - b) <= 1)"),
]


def rtamt_eval(formula, t, a, b):
    spec = rtamt.StlDiscreteTimeSpecification()
    spec.declare_var("a", "float")
    spec.declare_var("b", "float")
    spec.set_sampling_period(10, "ms", 0.1)
    spec.spec = formula
    spec.parse()
    return [v for _, v in spec.evaluate({"time": t, "a": a, "b": b})]


def num(s):
    return {"inf": math.inf, "-inf": -math.inf}.get(s, None) if s in ("inf", "-inf") else float(s)


def main():
    dyad = sys.argv[1]
    rng = random.Random(20261213)
    n = 400
    t = [round(k * 0.01, 10) for k in range(n)]
    a = [round(rng.uniform(-3, 3), 3) for _ in range(n)]
    b = [round(rng.uniform(-3, 3), 3) for _ in range(n)]
    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        f.write("t,a,b\n")
        for row in zip(t, a, b):
            f.write(",".join(repr(x) for x in row) + "\n")
        csv = f.name
    failures = 0
    for rt, dy in PAIRS:
        want = rtamt_eval(rt, t, a, b)
        out = subprocess.run([dyad, "monitor", "--formula", dy, "--csv", csv, "--trace"], capture_output=True, text=True)
        if out.returncode != 0:
            print(f"FAIL {dy}: dyad exited {out.returncode}: {out.stderr}")
            failures += 1
            continue
        got = [num(line.split(",")[1]) for line in out.stdout.splitlines()[:-1]]
        bad = [k for k in range(n) if not (got[k] == want[k] or abs(got[k] - want[k]) <= 1e-9)]
        if bad:
            k = bad[0]
            print(f"FAIL {dy}: {len(bad)} samples differ; first at k={k}: dyad {got[k]} rtamt {want[k]}")
            failures += 1
        else:
            print(f"ok   {dy}")
    print(f"{len(PAIRS) - failures} passed, {failures} failed")
    if "--bench" in sys.argv:
        m = 100_000
        tt = [k * 0.01 for k in range(m)]
        x = [30 * math.sin(k * 0.001) + 5 * math.cos(k * 0.37) for k in range(m)]
        y = [float((k // 700) % 2) for k in range(m)]
        for rt in ["always(a <= 40)", "always[0:5](a <= 40)", "eventually[0:5](a >= 34)", "(a <= 40) until[0:5] (b >= 0.5)"]:
            start = time.perf_counter()
            rtamt_eval(rt, tt, x, y)
            dt = time.perf_counter() - start
            print(f"rtamt {rt}: {dt:.2f} s, {m / dt / 1e6:.3f} M samples/s")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
