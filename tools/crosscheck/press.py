#!/usr/bin/env python3
"""Cross-check of preshape's fingertip press and lift test in MuJoCo.

preshape's `examples/press.rs` pre-shapes the Stanford/JPL hand around a 50 mm cube, runs the
guarded approaches (each ends by commanding a press with `hand.hold_force` through the compliant
`hand.press_stiffness`), keeps pressing for 0.5 s and then runs the lift test; it reports the
steady fingertip normal forces, the penetrations and the whole state the press starts from.
This script rebuilds that state in MuJoCo from the same URDF and runs the same press and the
same lift (the same hybrid force/position grip law, computed here from MuJoCo's Jacobians), then
prints both side by side.

The MuJoCo scene (stated, so that the numbers can be judged):

* the hand from `robots/stanford_jpl_hand.urdf` through MuJoCo's URDF parser (radians), with
  `fusestatic` off so that the palm and the fingertips stay bodies of their own; the palm gets a
  free joint and is welded (`<weld>`, solref = the contact solref) to a mocap body at the reported
  palm pose, which the lift raises, so the hand moves with real velocities, as in preshape where a
  kinematic arm body holds the dynamic palm through a fixed joint;
* every hand body has `gravcomp = 1` (preshape's hand links have gravity scale 0); no joint
  damping, armature or friction loss (the URDF states none and preshape removes rapier's default
  multibody damping);
* a position actuator per finger joint (all nine: the parked finger holds its pose as in
  preshape) with kp = the reported stiffness (press stiffness for the pressing fingers), kv = the
  motor damping, force range +- the torque bound; controls = the reported joint targets; initial
  joint angles = the angles at the end of the approaches, velocities zero;
* the cube: a free box of the reported size and mass at the reported pose, on a table plane at
  z = 0; explicit contact pairs cube-table (friction 0.5) and fingertip-cube (friction mu_sim),
  condim 3; the phalanges and the fingertips also collide with the table, nothing in the hand
  with itself (preshape disables self contacts and lets only the fingertips touch the object);
* contacts: solref = (timeconst, 1) with timeconst = 2 dt by default, solimp MuJoCo's default
  (0.9, 0.95, 0.001, 0.5, 2), elliptic friction cones, impratio 1, Newton solver with MuJoCo's
  default iterations and tolerance, `implicitfast` integrator (explicit Euler diverges on this
  light hand with these motor gains), the reported dt.

Usage:
    python3 tools/crosscheck/press.py [--fingers 2|3] [--set KEY=VALUE ...] [--json OUT]
    python3 tools/crosscheck/press.py --from press.json

Without `--from` it runs `cargo run --release --example press -- --json` (passing `--fingers`
and every `--set`). Exits with status 2 when mujoco is not installed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys

try:
    import numpy as np
    import mujoco
except ImportError as err:  # pragma: no cover - depends on the machine
    print(f"press.py: the Python package {err.name or err} is not installed (the cross-check needs mujoco and "
          "numpy); run tools/crosscheck/install.sh", file=sys.stderr)
    sys.exit(2)

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
NUM_FINGERS = 3
JOINTS = ("abduction", "flex1", "flex2")
DEFAULT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
# Contact bits: the table collides with every hand geom; the hand never with itself; the cube
# touches only through the explicit pairs below.
TABLE_BITS, HAND_BITS = 1, 2


def run_preshape(fingers: int, overrides: list[str], extra: list[str] | None = None) -> dict:
    """Runs the press example (release build) and returns its JSON report."""
    cmd = ["cargo", "run", "--quiet", "--release", "--example", "press", "--", "--json", "--fingers", str(fingers)]
    for o in overrides:
        cmd += ["--set", o]
    cmd += extra or []
    out = subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def quat_z(azimuth: float) -> list[float]:
    """The unit quaternion (w, x, y, z) of a rotation by `azimuth` about z."""
    return [math.cos(azimuth / 2.0), 0.0, 0.0, math.sin(azimuth / 2.0)]


class Scene:
    """The MuJoCo model of a reported press, with the indices the press and the lift need."""

    def __init__(self, report: dict, timeconst: float | None, solimp, cone: str, impratio: float):
        dt = report["dt"]
        self.report = report
        self.timeconst = timeconst if timeconst is not None else 2.0 * dt
        self.solref = [self.timeconst, 1.0]
        self.solimp = list(solimp)
        spec = mujoco.MjSpec.from_file(os.path.join(ROOT, report["urdf"]))
        spec.compiler.fusestatic = False  # keep the palm and the fingertips as bodies
        spec.modelname = "preshape_press"
        opt = spec.option
        opt.timestep = dt
        opt.gravity = report["gravity"]
        opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if cone == "elliptic" else mujoco.mjtCone.mjCONE_PYRAMIDAL
        opt.impratio = impratio

        palm_pose = report["palm"]
        palm_pos = [palm_pose["x"], palm_pose["y"], palm_pose["z"]]
        palm_quat = quat_z(palm_pose["azimuth"])
        hand_bodies = [b for b in spec.bodies if b.name and b.name != "world"]
        for b in hand_bodies:
            b.gravcomp = 1.0
        palm = spec.body("palm")
        palm.pos, palm.quat = palm_pos, palm_quat
        palm.add_freejoint(name="palm_free")
        geoms_of = {}
        for g in spec.geoms:
            g.contype, g.conaffinity, g.condim = 0, TABLE_BITS, 3
            g.solref, g.solimp = self.solref, self.solimp
            if not g.name:  # the URDF's geoms are unnamed; the pairs below name the fingertips'
                # A phalanx has three geoms (its capsule as a cylinder and two spheres): the
                # first of a body is BODY_geom (a fingertip's only one), the others BODY_geom_K.
                k = geoms_of.get(g.parent.name, 0)
                geoms_of[g.parent.name] = k + 1
                g.name = g.parent.name + "_geom" + (f"_{k}" if k else "")

        world = spec.worldbody
        world.add_geom(
            name="table", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0.5, 0.5, 0.01],
            contype=TABLE_BITS, conaffinity=HAND_BITS, condim=3, solref=self.solref, solimp=self.solimp,
        )
        world.add_body(name="arm", mocap=True, pos=palm_pos, quat=palm_quat)
        weld = spec.add_equality(
            type=mujoco.mjtEq.mjEQ_WELD, name1="arm", name2="palm", objtype=mujoco.mjtObj.mjOBJ_BODY,
            solref=self.solref, solimp=self.solimp,
        )
        # Anchor at the palm origin, relative pose that of the reference configuration (zero
        # quaternion), torque scale 1. Stated in full: MjSpec's default equality data is a
        # connect's, whose anchor (0, 1, 0) would weld the palm through a 1 m lever.
        weld.data = [0.0] * 10 + [1.0] + [0.0] * (len(weld.data) - 11)
        cube_rep = report["cube"]
        side, height = cube_rep["side"], cube_rep["height"]
        cube = world.add_body(name="cube", pos=cube_rep["pose_start"]["position"],
                              quat=cube_rep["pose_start"]["quaternion_wxyz"])
        cube.add_freejoint(name="cube_free")
        cube.add_geom(
            name="cube", type=mujoco.mjtGeom.mjGEOM_BOX, size=[side / 2, side / 2, height / 2],
            mass=cube_rep["mass"], contype=0, conaffinity=0, condim=3,
        )
        mu = report["friction"]["fingertip"]
        spec.add_pair(name="cube_table", geomname1="cube", geomname2="table", condim=3,
                      friction=[report["friction"]["table"]] * 2 + [0.0, 0.0, 0.0],
                      solref=self.solref, solimp=self.solimp)
        for i in range(NUM_FINGERS):
            spec.add_pair(name=f"f{i}_tip_cube", geomname1=f"f{i}_tip_geom", geomname2="cube", condim=3,
                          friction=[mu, mu, 0.0, 0.0, 0.0], solref=self.solref, solimp=self.solimp)
        motor = report["motor"]
        for f in report["fingers"]:
            i = f["finger"]
            for jname in JOINTS:
                act = spec.add_actuator(name=f"f{i}_{jname}_motor", target=f"f{i}_{jname}",
                                        trntype=mujoco.mjtTrn.mjTRN_JOINT)
                act.set_to_position(kp=f["stiffness"], kv=motor["damping"])
                act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
                act.forcerange = [-motor["max_torque"], motor["max_torque"]]
        self.spec = spec
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        m = self.model

        def name(obj, n: str) -> int:
            return mujoco.mj_name2id(m, obj, n)

        self.palm_body = name(mujoco.mjtObj.mjOBJ_BODY, "palm")
        self.cube_body = name(mujoco.mjtObj.mjOBJ_BODY, "cube")
        self.cube_geom = name(mujoco.mjtObj.mjOBJ_GEOM, "cube")
        self.tip_body = [name(mujoco.mjtObj.mjOBJ_BODY, f"f{i}_tip") for i in range(NUM_FINGERS)]
        self.tip_geom = [name(mujoco.mjtObj.mjOBJ_GEOM, f"f{i}_tip_geom") for i in range(NUM_FINGERS)]
        self.qadr, self.vadr, self.act = [], [], []
        for i in range(NUM_FINGERS):
            js = [name(mujoco.mjtObj.mjOBJ_JOINT, f"f{i}_{j}") for j in JOINTS]
            self.qadr.append([m.jnt_qposadr[j] for j in js])
            self.vadr.append([m.jnt_dofadr[j] for j in js])
            self.act.append([name(mujoco.mjtObj.mjOBJ_ACTUATOR, f"f{i}_{j}_motor") for j in JOINTS])
        self.tip_radius = float(m.geom_size[self.tip_geom[0]][0])
        self.reset()

    def reset(self) -> None:
        """The state the press starts from: the reported joints, targets and cube pose, at rest."""
        m, d, rep = self.model, self.data, self.report
        mujoco.mj_resetData(m, d)
        palm = rep["palm"]
        jp = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "palm_free")]
        d.qpos[jp:jp + 7] = [palm["x"], palm["y"], palm["z"], *quat_z(palm["azimuth"])]
        jc = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "cube_free")]
        pose = rep["cube"]["pose_start"]
        d.qpos[jc:jc + 7] = [*pose["position"], *pose["quaternion_wxyz"]]
        d.mocap_pos[0] = [palm["x"], palm["y"], palm["z"]]
        d.mocap_quat[0] = quat_z(palm["azimuth"])
        for f in rep["fingers"]:
            i = f["finger"]
            for k in range(3):
                d.qpos[self.qadr[i][k]] = f["joints_start"][k]
                d.ctrl[self.act[i][k]] = f["target"][k]
        mujoco.mj_forward(m, d)

    # --- readings -------------------------------------------------------------------------

    def joints(self, i: int) -> np.ndarray:
        return np.array([self.data.qpos[a] for a in self.qadr[i]])

    def joint_velocities(self, i: int) -> np.ndarray:
        return np.array([self.data.qvel[a] for a in self.vadr[i]])

    def contact(self, i: int):
        """Fingertip i on the cube, or None: a dict of the normal force, the friction force
        (magnitude of the tangential force), the inward unit normal (fingertip into cube), the
        mean contact point and the deepest contact distance (negative: penetrating)."""
        m, d = self.model, self.data
        total, friction, normal, point, n_pts, dist = 0.0, np.zeros(3), np.zeros(3), np.zeros(3), 0, math.inf
        wrench = np.zeros(6)
        for c in range(d.ncon):
            con = d.contact[c]
            if {con.geom1, con.geom2} != {self.tip_geom[i], self.cube_geom}:
                continue
            mujoco.mj_contactForce(m, d, c, wrench)  # contact frame: normal, then the two tangents
            frame = np.array(con.frame).reshape(3, 3)
            sign = 1.0 if con.geom1 == self.tip_geom[i] else -1.0
            total += wrench[0]
            friction += wrench[1] * frame[1] + wrench[2] * frame[2]
            normal += sign * frame[0] * max(wrench[0], 1e-12)
            point += np.array(con.pos)
            dist = min(dist, con.dist)
            n_pts += 1
        if n_pts == 0:
            return None
        return {"force": total, "friction": float(np.linalg.norm(friction)),
                "normal": normal / np.linalg.norm(normal), "point": point / n_pts, "dist": dist}

    def penetration(self, i: int) -> float:
        """Tip radius minus the signed distance from the tip centre to the cube's surface (m)."""
        d = self.data
        rot = d.xmat[self.cube_body].reshape(3, 3)
        local = rot.T @ (d.xpos[self.tip_body[i]] - d.xpos[self.cube_body])
        half = self.model.geom_size[self.cube_geom]
        q = np.abs(local) - half
        outside = np.linalg.norm(np.maximum(q, 0.0))
        inside = min(max(q[0], q[1], q[2]), 0.0)
        return self.tip_radius - (outside + inside)

    def palm_frame(self):
        d = self.data
        return d.xpos[self.palm_body].copy(), d.xmat[self.palm_body].reshape(3, 3).copy()

    def tip_in_palm(self, i: int) -> np.ndarray:
        p, r = self.palm_frame()
        return r.T @ (self.data.xpos[self.tip_body[i]] - p)

    def jacobian(self, i: int) -> np.ndarray:
        """Palm-frame Jacobian of fingertip i's centre with respect to its three joints."""
        m, d = self.model, self.data
        jacp = np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jacp, None, d.xpos[self.tip_body[i]], self.tip_body[i])
        _, r = self.palm_frame()
        return r.T @ jacp[:, self.vadr[i]]

    def set_gains(self, i: int, kp: float, kv: float) -> None:
        for a in self.act[i]:
            self.model.actuator_gainprm[a, 0] = kp
            self.model.actuator_biasprm[a, 1] = -kp
            self.model.actuator_biasprm[a, 2] = -kv

    def refresh(self) -> None:
        """Positions, frames and Jacobian inputs of the current state (mj_step leaves them one step behind)."""
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)

    def step(self) -> None:
        mujoco.mj_step(self.model, self.data)


def spring_force(scene: Scene, i: int, q: np.ndarray, target: np.ndarray, k: float, normal: np.ndarray):
    """The force the joint springs of finger i exert at the fingertip's contact point at joints q,
    F = J_c^-T K (q* - q) with J_c the Jacobian of the contact point (tip centre + r n): its
    component along the inward `normal` (world) and its tangential magnitude (N), and the normal
    stiffness of the fingertip centre through the springs with its tangential position held,
    n . K (J J^T)^-1 n (N/m). Static, so the damping term is left out. Uses MuJoCo's kinematics of
    the same URDF on a scratch copy of the state."""
    m = scene.model
    d = mujoco.MjData(m)
    d.qpos[:] = scene.data.qpos
    for kk, a in enumerate(scene.qadr[i]):
        d.qpos[a] = q[kk]
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    tip = scene.tip_body[i]
    r = d.xmat[scene.palm_body].reshape(3, 3)

    def jac_at(point):
        jacp = np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jacp, None, point, tip)
        return r.T @ jacp[:, scene.vadr[i]]

    n_palm = r.T @ normal
    tau = k * (np.asarray(target) - q)
    force = np.linalg.solve(jac_at(d.xpos[tip] + scene.tip_radius * normal).T, tau)  # palm frame
    fn = float(force @ n_palm)
    ft = float(np.linalg.norm(force - fn * n_palm))
    jc = jac_at(d.xpos[tip].copy())
    kn = float(n_palm @ (k * np.linalg.inv(jc @ jc.T)) @ n_palm)
    return fn, ft, kn


def run_press(scene: Scene) -> dict:
    """Runs the press for the reported time; steady values are means over the reported window."""
    rep = scene.report
    dt = rep["dt"]
    n = max(1, round(rep["press_time"] / dt))
    window = min(n, max(1, round(rep["steady_window"] / dt)))
    active = rep["fingers_pressing"]
    forces = {i: [] for i in active}
    frictions = {i: [] for i in active}
    pens = {i: [] for i in active}
    dists = {i: [] for i in active}
    for _ in range(n):
        scene.step()
        # After mj_step the contacts, their forces and the body poses all belong to the state the
        # step started from: read together, they are consistent (one step behind the new state).
        for i in active:
            c = scene.contact(i)
            forces[i].append(c["force"] if c else 0.0)
            frictions[i].append(c["friction"] if c else 0.0)
            dists[i].append(-c["dist"] if c else 0.0)
            pens[i].append(scene.penetration(i))
    out = {}
    for i in active:
        c = scene.contact(i)
        normal = c["normal"] if c else np.array([0.0, 0.0, 0.0])
        f = next(x for x in rep["fingers"] if x["finger"] == i)
        k = f["stiffness"]
        fn, ft, kn = spring_force(scene, i, scene.joints(i), np.array(f["target"]), k, normal)
        out[i] = {
            "steady_force": float(np.mean(forces[i][-window:])),
            "steady_friction": float(np.mean(frictions[i][-window:])),
            "penetration": float(np.mean(pens[i][-window:])),
            "contact_depth": float(np.mean(dists[i][-window:])),
            "joints_end": scene.joints(i).tolist(),
            "spring_normal": fn,
            "spring_tangential": ft,
            "normal_stiffness": kn,
            "force_trace": forces[i],
        }
    return out


def run_lift(scene: Scene) -> dict:
    """preshape's lift test (`GraspWorld::lift_test`) with MuJoCo's Jacobians: grip each touching
    fingertip with a constant normal force along its contact normal and a stiff tangential hold of
    its palm-frame anchor, ramped up over the squeeze time; raise the palm (mocap) by the lift
    height with the minimum-jerk profile; hold. Rise and slip are those of the cube's material point at the
    contact centroid."""
    rep, lp = scene.report, scene.report["lift"]
    dt, d = rep["dt"], scene.data
    # The contacts and poses of the last step's state (consistent with each other, see run_press).
    grip, centroid = [], np.zeros(3)
    _, palm_rot = scene.palm_frame()
    for i in rep["fingers_pressing"]:
        c = scene.contact(i)
        if c is None:
            continue
        grip.append((i, scene.tip_in_palm(i), palm_rot.T @ c["normal"], c["force"]))
        centroid += c["point"]
    if not grip:
        return {"held": False, "rise": 0.0, "slip": 0.0, "grip_fingers": 0}
    centroid /= len(grip)
    kt, ct = lp["grip_tangential_stiffness"], lp["grip_tangential_damping"]
    km, cm = lp["grip_motor_stiffness"], lp["grip_motor_damping"]
    bound = rep["motor"]["max_torque"]
    for i, *_ in grip:
        scene.set_gains(i, km, cm)

    def grip_all(s: float) -> None:
        scene.refresh()
        for i, anchor, n, f0 in grip:
            force = f0 + (max(lp["grip_force"], 0.0) - f0) * s
            q, qd = scene.joints(i), scene.joint_velocities(i)
            x, jac = scene.tip_in_palm(i), scene.jacobian(i)
            v = jac @ qd
            dd = anchor - x
            f = force * n + kt * (dd - (dd @ n) * n) - ct * (v - (v @ n) * n)
            tau = jac.T @ f
            peak = np.max(np.abs(tau))
            if peak > bound:
                tau *= bound / peak
            for k, a in enumerate(scene.act[i]):
                d.ctrl[a] = q[k] + tau[k] / km

    def steps(t: float) -> int:
        return round(t / dt)

    squeeze = max(1, steps(lp["squeeze_time"]))
    for k in range(1, squeeze + 1):
        grip_all(k / squeeze)
        scene.step()
    scene.refresh()
    rot0, pos0 = d.xmat[scene.cube_body].reshape(3, 3).copy(), d.xpos[scene.cube_body].copy()
    local = rot0.T @ (centroid - pos0)
    palm0 = d.mocap_pos[0].copy()
    lift_steps = max(1, steps(lp["lift_time"]))
    for k in range(1, lift_steps + 1):
        s = k / lift_steps
        # The minimum-jerk profile of preshape's `world::lift_profile`.
        d.mocap_pos[0] = palm0 + [0.0, 0.0, lp["lift_height"] * s**3 * (10.0 - 15.0 * s + 6.0 * s * s)]
        grip_all(1.0)
        scene.step()
    for _ in range(steps(lp["hold_time"])):
        d.mocap_pos[0] = palm0 + [0.0, 0.0, lp["lift_height"]]
        grip_all(1.0)
        scene.step()
    scene.refresh()
    g0 = pos0 + rot0 @ local
    g1 = d.xpos[scene.cube_body] + d.xmat[scene.cube_body].reshape(3, 3) @ local
    rise = float(g1[2] - g0[2])
    rel = (g1 - g0) - (d.mocap_pos[0] - palm0)
    slip = float(np.linalg.norm(rel))
    held = rise > 0.5 * lp["lift_height"] and slip < lp["max_slip"]
    return {"held": bool(held), "rise": rise, "slip": slip, "grip_fingers": len(grip)}


def pct(a: float, b: float) -> str:
    return f"{100.0 * (b - a) / a:+.1f} %" if a else "-"


def print_table(rep: dict, mj: dict, scene: Scene) -> None:
    """The side-by-side table, then the spring-force breakdown of the steady force."""
    print(f"press on a {rep['cube']['side'] * 1e3:.0f} mm cube of {rep['cube']['mass'] * 1e3:.1f} g, "
          f"fingers {rep['fingers_pressing']}, hold force {rep['press']['hold_force']} N, "
          f"press stiffness {rep['motor']['press_stiffness']} N m/rad, dt {rep['dt']} s, "
          f"mu_sim {rep['friction']['fingertip']}")
    cm = rep.get("contact_model", {})
    if cm:
        print(f"preshape (rapier): contact softness {cm['contact_hz']:g} Hz, damping ratio {cm['contact_zeta']:g}, "
              f"allowed linear error {cm['allowed_linear_error'] * 1e3:g} mm, "
              f"{cm['solver_iterations']} solver iterations")
    cone = "elliptic" if scene.model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC else "pyramidal"
    print(f"MuJoCo {mujoco.__version__}: solref ({scene.timeconst:g}, 1), solimp {tuple(scene.solimp)}, "
          f"cone {cone}, impratio {scene.model.opt.impratio:g}, condim 3, implicitfast")
    rows = []
    for f in rep["fingers"]:
        i = f["finger"]
        if i not in mj["press"]:
            continue
        m = mj["press"][i]
        rows.append((f"finger {i} steady normal force (N)", f["steady_force"], m["steady_force"], "{:.4f}"))
        if "steady_friction" in f:
            rows.append((f"finger {i} friction force (N)", f["steady_friction"], m["steady_friction"], "{:.4f}"))
        rows.append((f"finger {i} penetration (mm)", f["penetration"] * 1e3, m["penetration"] * 1e3, "{:.4f}"))
    lift_p, lift_m = rep["lift"], mj["lift"]
    rows.append(("lift rise (mm)", lift_p["rise"] * 1e3, lift_m["rise"] * 1e3, "{:.2f}"))
    rows.append(("lift slip (mm)", lift_p["slip"] * 1e3, lift_m["slip"] * 1e3, "{:.2f}"))
    print(f"{'quantity':<38} {'preshape':>10} {'MuJoCo':>10} {'MuJoCo vs preshape':>20}")
    for label, a, b, fmt in rows:
        print(f"{label:<38} {fmt.format(a):>10} {fmt.format(b):>10} {pct(a, b):>20}")
    print(f"{'lift held (grip ' + str(lift_p['grip_force']) + ' N)':<38} {str(lift_p['held']):>10} "
          f"{str(lift_m['held']):>10}")
    hold = rep["press"]["hold_force"]
    print(f"breakdown: joint-spring force at the contact point from the final joints, J^-T K (q* - q) (N), "
          f"and the ideal-press estimate hold - k_n x penetration (hold {hold} N):")
    for f in rep["fingers"]:
        i = f["finger"]
        if i not in mj["press"] or i not in mj["preshape_spring"]:
            continue
        m = mj["press"][i]
        pn, pt, kn = mj["preshape_spring"][i]
        print(f"  finger {i}: k_n {kn:.0f} N/m; preshape spring normal {pn:.4f} tangential {pt:.4f}, "
              f"estimate {hold - kn * f['penetration']:.4f}; MuJoCo spring normal {m['spring_normal']:.4f} "
              f"tangential {m['spring_tangential']:.4f}, estimate {hold - m['normal_stiffness'] * m['penetration']:.4f}")


def crosscheck(rep: dict, timeconst=None, solimp=DEFAULT_SOLIMP, cone="elliptic", impratio=1.0) -> tuple[dict, Scene]:
    """Runs the MuJoCo press and lift of report `rep`; returns the results and the scene."""
    scene = Scene(rep, timeconst, solimp, cone, impratio)
    press = run_press(scene)
    # preshape's final joints through the same spring law, for the comparison of mechanisms.
    pre_spring = {}
    for f in rep["fingers"]:
        if f["finger"] in press and f["contact_normal"]:
            pre_spring[f["finger"]] = spring_force(
                scene, f["finger"], np.array(f["joints_end"]), np.array(f["target"]), f["stiffness"],
                np.array(f["contact_normal"]))
    lift = run_lift(scene)
    return {"mujoco": mujoco.__version__, "press": press, "lift": lift, "preshape_spring": pre_spring}, scene


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--from", dest="from_file", help="read the press report from this JSON file instead of cargo")
    ap.add_argument("--fingers", type=int, default=2, choices=(2, 3))
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                    help="scene override passed to the press example (repeatable)")
    ap.add_argument("--timeconst", type=float, default=None, help="contact/weld solref time constant (s); 2 dt")
    ap.add_argument("--solimp", type=float, nargs=5, default=DEFAULT_SOLIMP, metavar="X")
    ap.add_argument("--cone", choices=("elliptic", "pyramidal"), default="elliptic")
    ap.add_argument("--impratio", type=float, default=1.0)
    ap.add_argument("--json", dest="json_out", help="also write both reports to this JSON file")
    args = ap.parse_args()
    if args.from_file:
        with open(args.from_file, encoding="utf-8") as fh:
            rep = json.load(fh)
    else:
        rep = run_preshape(args.fingers, args.overrides)
    mj, scene = crosscheck(rep, args.timeconst, args.solimp, args.cone, args.impratio)
    print_table(rep, mj, scene)
    if args.json_out:
        with open(args.json_out, "w", encoding="utf-8") as fh:
            json.dump({"preshape": rep, "mujoco": mj}, fh)
    return 0


if __name__ == "__main__":
    sys.exit(main())
