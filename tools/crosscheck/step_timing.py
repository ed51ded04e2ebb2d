#!/usr/bin/env python3
"""Side-by-side step timing: preshape's rapier world and MuJoCo on the same hand and press.

For the two-finger press (thumb and finger 1) and the three-finger press on the 50 mm cube of
`examples/press.rs`, times world steps with every pressing fingertip in contact:

* rapier: `cargo run --release --example press -- --time-steps N --repeats 1 --json` once per
  repeat, each run pre-shaping, approaching and settling the press for 0.2 s before it times N
  steps (in the two-finger press the parked finger 2 sleeps: `hand.sleep_parked_fingers`);
* MuJoCo: the scene of `press.py` (same URDF, state, gains, dt; implicitfast, Newton, elliptic
  cones) built from the press report, each repeat from the reported state, settled for the same
  0.2 s, then N steps with
  `mujoco.mj_step(model, data, nstep=N)` (one call, no Python in the loop), on one thread
  (MuJoCo steps single-threaded unless a thread pool is installed, and none is here).

Prints µs per world step for both (median and fastest repeat) and the ratios rapier / MuJoCo. The
repeats are interleaved (rapier's first, then MuJoCo's), and the headline ratio is the median over
these pairs: this machine's speed drifts by tens of per cent within a minute, and a pair shares
the host's state where two blocks of repeats do not. The load average is printed too.

Usage:
    python3 tools/crosscheck/step_timing.py [--steps 2000] [--repeats 5] [--fingers 2 3] [--set KEY=VALUE ...]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import press  # noqa: E402  (exits with a message when mujoco is missing)

mujoco = press.mujoco


def time_rapier(fingers: int, steps: int, repeats: int, overrides: list[str]) -> dict:
    """The press example's timing mode."""
    cmd = ["cargo", "run", "--quiet", "--release", "--example", "press", "--", "--json",
           "--fingers", str(fingers), "--time-steps", str(steps), "--repeats", str(repeats)]
    for o in overrides:
        cmd += ["--set", o]
    out = subprocess.run(cmd, cwd=press.ROOT, check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def time_mujoco(report: dict, steps: int, repeats: int, settle_time: float = 0.2) -> dict:
    """µs per mj_step of the press scene built from `report`. Each repeat starts from the reported
    state and settles for `settle_time` seconds first: MuJoCo's soft friction lets the cube creep
    on the table, and over tens of seconds of pressing the thumb of the three-finger press lets go."""
    scene = press.Scene(report, None, press.DEFAULT_SOLIMP, "elliptic", 1.0)
    m, d = scene.model, scene.data
    per_step, iters, nefc = [], [], []
    for _ in range(max(1, repeats)):
        scene.reset()
        mujoco.mj_step(m, d, nstep=max(1, round(settle_time / report["dt"])))
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, nstep=steps)
        per_step.append((time.perf_counter() - t0) * 1e6 / steps)
        iters.append(int(d.solver_niter[0]))
        nefc.append(int(d.nefc))
        if not all(scene.contact(i) is not None for i in report["fingers_pressing"]):
            raise RuntimeError("a fingertip lost contact in MuJoCo while the steps were timed")
    return {"us_per_step": per_step, "us_per_step_median": statistics.median(per_step),
            "solver_iterations_last_step": iters, "constraint_rows": nefc, "nv": m.nv}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--fingers", type=int, nargs="+", default=[2, 3], choices=(2, 3))
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--json", dest="json_out", help="also write the timings to this JSON file")
    args = ap.parse_args()
    rows, results = [], []
    for k in args.fingers:
        report = press.run_preshape(k, args.overrides)
        # Interleaved: each repeat times rapier and then MuJoCo, so that the pair shares the
        # host's state; on a host whose speed drifts by tens of per cent within a minute, the
        # median of the pairs' ratios is the figure to read.
        rapier, mj, pairs = None, None, []
        for _ in range(max(1, args.repeats)):
            r = time_rapier(k, args.steps, 1, args.overrides)
            m = time_mujoco(report, args.steps, 1)
            pairs.append(r["us_per_step"][0] / m["us_per_step"][0])
            if rapier is None:
                rapier, mj = r, m
            else:
                rapier["us_per_step"] += r["us_per_step"]
                for key in ("us_per_step", "solver_iterations_last_step", "constraint_rows"):
                    mj[key] += m[key]
        rapier["repeats"] = len(pairs)
        rapier["us_per_step_median"] = statistics.median(rapier["us_per_step"])
        mj["us_per_step_median"] = statistics.median(mj["us_per_step"])
        ratio = statistics.median(pairs)
        ratio_min = min(rapier["us_per_step"]) / min(mj["us_per_step"])
        rows.append((k, rapier, mj, ratio, ratio_min))
        results.append({"fingers": k, "rapier": rapier, "mujoco": mj, "ratio_pairs": pairs, "ratio_median": ratio,
                        "ratio_min": ratio_min})
    load = os.getloadavg()
    print(f"{args.steps} steps x {args.repeats} repeats per simulator, dt {rows[0][1]['dt']} s, one thread each; "
          f"MuJoCo {mujoco.__version__}; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} "
          f"on {os.cpu_count()} cores")
    print("µs per world step, median (fastest-slowest repeat); ratio rapier / MuJoCo: the median over the "
          "interleaved repeats (each rapier's, then MuJoCo's) and of the fastest repeats")
    print(f"{'fingers':>7} {'rapier':>24} {'MuJoCo':>24} {'ratio (pairs)':>15} {'ratio (fastest)':>16}")
    for k, r, m, ratio, ratio_min in rows:
        rr = f"{r['us_per_step_median']:.1f} ({min(r['us_per_step']):.1f}-{max(r['us_per_step']):.1f})"
        mr = f"{m['us_per_step_median']:.1f} ({min(m['us_per_step']):.1f}-{max(m['us_per_step']):.1f})"
        print(f"{k:>7} {rr:>24} {mr:>24} {ratio:>15.1f} {ratio_min:>16.1f}")
    print(f"rapier: {rows[0][1]['solver_iterations']} solver iteration(s) (substeps; the search's setting); MuJoCo: Newton, "
          f"{', '.join(str(m['solver_iterations_last_step'][-1]) for _, _, m, _, _ in rows)} iterations and "
          f"{', '.join(str(m['constraint_rows'][-1]) for _, _, m, _, _ in rows)} constraint rows in the last step "
          f"({', '.join(str(k) for k, *_ in rows)} fingers)")
    if args.json_out:
        with open(args.json_out, "w", encoding="utf-8") as fh:
            json.dump(results, fh)
    return 0


if __name__ == "__main__":
    sys.exit(main())
