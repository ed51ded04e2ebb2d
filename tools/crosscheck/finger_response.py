"""A finger's free-space answer to its position motor, in MuJoCo, for preshape's regression test.

`tests/finger_dynamics.rs` ramps the position target of one joint of a parked finger (no contact,
no gravity: preshape's hand links have gravity scale 0) and compares the joint's motion with the
reference this script prints. Both simulate the same URDF (`robots/stanford_jpl_hand.urdf`) with
the same motor law τ = kp (q* − q) − kv q̇, bounded by ±max_torque; MuJoCo steps at 10 µs with
`implicitfast`, so its answer is the continuous one. The palm is fixed (`--free-palm`: a free
joint welded to a mocap body instead, as in `press.py`; the answer is the same).

    python3 tools/crosscheck/finger_response.py --q0 A,B,C [--finger 0] [--joint flex1]
        [--kp 5 --kv 0.05 --max-torque 0.5 --ramp 0.02 --interval 0.002 --samples 8]

prints the joint's displacement from q0 at the end of each interval, the values the test stores.
Exits with status 2 when mujoco is missing (run tools/crosscheck/install.sh).
"""

from __future__ import annotations

import argparse
import json
import os
import sys

try:
    import mujoco
except ImportError as err:  # pragma: no cover - depends on the machine
    print(f"finger_response.py: the Python package {err.name or err} is not installed; "
          "run tools/crosscheck/install.sh", file=sys.stderr)
    sys.exit(2)

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
JOINTS = ("abduction", "flex1", "flex2")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--q0", required=True, help="the finger's three joint angles (rad), comma-separated")
    ap.add_argument("--finger", type=int, default=0)
    ap.add_argument("--joint", default="flex1", choices=JOINTS)
    ap.add_argument("--kp", type=float, default=5.0, help="motor stiffness (N·m/rad)")
    ap.add_argument("--kv", type=float, default=0.05, help="motor damping (N·m·s/rad)")
    ap.add_argument("--max-torque", type=float, default=0.5, help="motor torque bound (N·m)")
    ap.add_argument("--ramp", type=float, default=0.02, help="target increase per interval (rad)")
    ap.add_argument("--interval", type=float, default=0.002, help="sampling interval (s)")
    ap.add_argument("--samples", type=int, default=8)
    ap.add_argument("--dt", type=float, default=1e-5)
    ap.add_argument("--free-palm", action="store_true")
    args = ap.parse_args()
    q0 = [float(x) for x in args.q0.split(",")]

    spec = mujoco.MjSpec.from_file(os.path.join(ROOT, "robots", "stanford_jpl_hand.urdf"))
    spec.compiler.fusestatic = False
    spec.option.timestep = args.dt
    spec.option.gravity = [0.0, 0.0, 0.0]
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for g in spec.geoms:
        g.contype, g.conaffinity = 0, 0
    if args.free_palm:
        spec.body("palm").add_freejoint(name="palm_free")
        spec.worldbody.add_body(name="arm", mocap=True)
        weld = spec.add_equality(type=mujoco.mjtEq.mjEQ_WELD, name1="arm", name2="palm",
                                 objtype=mujoco.mjtObj.mjOBJ_BODY)
        weld.data = [0.0] * 10 + [1.0] + [0.0] * (len(weld.data) - 11)
    prefix = f"f{args.finger}_"
    for j in JOINTS:
        act = spec.add_actuator(name="m_" + j, target=prefix + j, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=args.kp, kv=args.kv)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-args.max_torque, args.max_torque]
    m = spec.compile()
    d = mujoco.MjData(m)
    qadr = [m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, prefix + j)] for j in JOINTS]
    moved = JOINTS.index(args.joint)
    for k in range(3):
        d.qpos[qadr[k]] = q0[k]
        d.ctrl[k] = q0[k]
    mujoco.mj_forward(m, d)
    per = int(round(args.interval / args.dt))
    out = []
    for k in range(args.samples):
        for j in range(per):
            d.ctrl[moved] = q0[moved] + args.ramp * (k + j / per)
            mujoco.mj_step(m, d)
        out.append(round(float(d.qpos[qadr[moved]] - q0[moved]), 6))
    print(json.dumps({"mujoco": mujoco.__version__, "q0": q0, "displacement": out}))


if __name__ == "__main__":
    main()
