#!/usr/bin/env python3
"""Texture benchmark on simulated data (tools/slam_sim): the floor texture's
colour error against the simulator's true floor, textured with the true poses
and with the SLAM estimate, on every world the simulator ships and on course
sets' real motion in another world; the RANSAC floor against the height
threshold on a ramp; speed on a course-size run.

  tools/bench_texture/bench_texture.py [--build DIR] [--out DIR] [--quick] [--worlds W,W,...]
                                       [--data DIR] [--app SLAM_APP] [--docs FILE | --no-docs] [--no-ablations]

  --quick    the demo and ramp worlds only (no course sets, floor methods or pose-noise runs)
  --worlds   any of demo, ramp, hallway, loop_floor (config/sim/), course20, course21
             (tools/bench_texture/course_hall.ini driven by the real Encoders/Imu of sets 20
             and 21 from DATA/ucsd-ece276a-pr2; skipped with a message when absent), floor_methods
  --app      the slam_app to measure (default BUILD's): before/after comparisons with one command
  --docs     where the results go for the README (default docs/bench/texture.json; a --quick
             or --worlds run writes OUT/results.json only, unless --docs is given)

Every run of slam_app is config/ds20.ini (the course configuration) pointed at the simulated
set, with the simulator's sensor mount (its world.json), [texture] export_3d off except on the
course sets (as shipped). The true-pose case sets [texture] trajectory to the true poses and
[slam] enabled = false. Scores (tools/bench_texture/texture_error): mean absolute error per
channel (0-255)
  - "placed": the SLAM texture in the frame the run defines (its first pose on the true one);
  - "aligned": moved by the SE(2) transform that best aligns the SLAM trajectory with the
    truth (the ATE's), so a small rotation of the whole map does not count as colour error;
  - "floor": the same, over the cells whose centre lies on the true free floor (the true
    occupancy map), with "off_floor" the painted cells elsewhere (walls, beyond walls); this is
    the fair comparison of true and SLAM poses, which paint different wall margins.
On the demo world the texture's own choices are also switched off one at a time (colour
registration at the RGB stamp, painting only free cells; --no-ablations skips these, e.g. for an
older slam_app without those keys), and the true poses are run with smooth pose noise of 0.5, 1 and 2 cm (and
0.05, 0.1, 0.2 degrees): how the colour error grows with the pose error.
Slam_sim data sets are cached in OUT/<world>/data, keyed by the world file's sha256.
"""
import argparse, hashlib, json, os, shutil, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import bench_meta  # noqa: E402

SHIPPED = ["demo", "ramp", "hallway", "loop_floor"]
COURSE = ["course20", "course21"]
RAMP_REGION = ["3.6", "0.4", "7.2", "1.6"]  # the ramp's footprint (inner part) in tools/bench_texture/ramp.ini


def world_ini(name, out, data_dir):
    """(path of the world file to simulate, or None with a reason)."""
    if name in SHIPPED:
        return os.path.join(ROOT, "config", "sim", name + ".ini"), None
    if name == "floor_methods":
        return os.path.join(HERE, "ramp.ini"), None
    n = name[len("course"):]
    data_dir = os.path.realpath(data_dir)
    enc = os.path.join(data_dir, "ucsd-ece276a-pr2", f"Encoders{n}.npz")
    imu = os.path.join(data_dir, "ucsd-ece276a-pr2", f"Imu{n}.npz")
    if not (os.path.exists(enc) and os.path.exists(imu)):
        return None, f"{enc} or {imu} not found"
    text = open(os.path.join(HERE, "course_hall.ini")).read().replace("\ndataset = 20\n", f"\ndataset = {n}\n")
    text += f"\n[motion]\nmode = replay\nencoders = {enc}\nimu = {imu}\n"
    os.makedirs(os.path.join(out, name), exist_ok=True)
    path = os.path.join(out, name, "world.ini")
    open(path, "w").write(text)
    return path, None


def simulate(sim, ini, data):
    key = hashlib.sha256(open(ini, "rb").read()).hexdigest()
    stamp = os.path.join(data, ".world_hash")
    if os.path.exists(stamp) and open(stamp).read().strip() == key:
        return
    print(f"== simulating {ini} into {data}", flush=True)
    shutil.rmtree(data + ".tmp", ignore_errors=True)
    subprocess.check_call([sim, "--ini", ini, "--out", data + ".tmp", "--quiet"])
    open(os.path.join(data + ".tmp", ".world_hash"), "w").write(key + "\n")
    shutil.rmtree(data, ignore_errors=True)
    os.replace(data + ".tmp", data)


def run_app(app, data, out, sets):
    world = json.load(open(os.path.join(data, "ground_truth", "world.json")))
    lidar = world["lidar"]
    cmd = [app, "--ini", os.path.join(ROOT, "config", "ds20.ini"), "--quiet", "--out", out,
           "--set", f"input.path={data}", "--set", f"input.dataset={world['dataset']}",
           "--set", f"robot.lidar_x={lidar['x']}", "--set", f"robot.lidar_y={lidar['y']}",
           "--set", f"robot.lidar_z={lidar['z']}", "--set", f"robot.lidar_yaw={lidar['yaw']}"]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.monotonic()
    subprocess.check_call(cmd)
    wall = time.monotonic() - t0
    summary = json.load(open(os.path.join(out, "summary.json")))
    return wall, summary


def score(err, out, data, estimate, region=None):
    gt = os.path.join(data, "ground_truth")
    base = [err, os.path.join(out, "texture.yaml"), os.path.join(gt, "floor_texture.yaml"),
            "--estimate", estimate, "--ground-truth", os.path.join(gt, "trajectory.tum")]
    if region:
        return json.loads(subprocess.check_output(base + ["--region"] + region))
    every = json.loads(subprocess.check_output(base))
    floor = json.loads(subprocess.check_output(base + ["--floor", os.path.join(gt, "occupancy.yaml")]))
    keep = ("cells", "mae", "best_shift_cells", "mae_at_best_shift")
    return {"placed": {k: every["placed"][k] for k in keep}, "aligned": {k: every["aligned"][k] for k in keep},
            "floor_placed": {k: floor["placed"][k] for k in keep},
            "floor_aligned": {k: floor["aligned"][k] for k in keep + ("off_floor",)},
            "alignment": every["alignment"], "ate_m": every["ate_m"]}


def bench_world(name, a, tools, data, ablations=False):
    world = json.load(open(os.path.join(data, "ground_truth", "world.json")))
    gt = os.path.join(data, "ground_truth", "trajectory.tum")
    course = name in COURSE
    export = "texture.export_3d=true" if course else "texture.export_3d=false"
    row = {"duration_s": world["duration"], "path_m": world["path_length"]}
    truth = [export, f"texture.trajectory={gt}", "slam.enabled=false"]
    cases = [("truth", truth), ("slam", [export])]
    if ablations:  # what two of the texture's choices bring, each switched off
        cases += [("truth_without_rgb_motion", truth + ["texture.rgb_motion_compensation=false"]),
                  ("slam_without_rgb_motion", [export, "texture.rgb_motion_compensation=false"]),
                  ("slam_paint_all_cells", [export, "texture.paint_cells=all"])]
    for case, sets in cases:
        out = os.path.join(a.out, name, case)
        print(f"== {name} / {case}", flush=True)
        wall, summary = run_app(tools["app"], data, out, sets)
        est = gt if case.startswith("truth") else os.path.join(out, "trajectory.tum")
        r = score(tools["err"], out, data, est)
        t, st = summary.get("texture", {}), summary["stages"]
        r.update({"wall_s": round(wall, 1), "frames_textured": t.get("frames_textured"),
                  "texture_s": st.get("texture_s"), "slam_s": st.get("slam_s"),
                  "cpu_ms_per_frame": t.get("cpu_ms_per_frame"), "frames_per_s": t.get("frames_per_s"),
                  "export_3d_s": (t["export_3d_gather_s"] + t["export_3d_write_s"]) if t.get("export_3d") else None,
                  "peak_rss_mib": summary["peak_rss_mib"], "warnings": summary["warnings"]})
        row[case] = r
    return row


def perturbed_tum(src, dst, sigma_xy, sigma_yaw, tau=3.0, seed=1):
    """The true trajectory with smooth pose noise (first-order Gauss-Markov, time constant tau s,
    stationary std sigma_xy m per axis and sigma_yaw rad), the kind of slowly varying error SLAM
    leaves, to show how the colour error grows with pose error."""
    import math, random
    rng = random.Random(seed)
    state = [0.0, 0.0, 0.0]
    last = None
    with open(dst, "w") as out:
        out.write(f"# true poses with smooth noise: {sigma_xy} m, {sigma_yaw} rad, tau {tau} s\n")
        for line in open(src):
            if not line.strip() or line.startswith("#"):
                continue
            t, x, y, z, qx, qy, qz, qw = map(float, line.split())
            k = math.exp(-(t - last) / tau) if last is not None else 0.0
            last = t
            for i, sd in enumerate((sigma_xy, sigma_xy, sigma_yaw)):
                state[i] = k * state[i] + math.sqrt(1 - k * k) * sd * rng.gauss(0, 1)
            h = state[2] / 2  # rotate the orientation about z by state[2]
            c, s = math.cos(h), math.sin(h)
            qx, qy, qz, qw = c * qx - s * qy, c * qy + s * qx, c * qz + s * qw, c * qw - s * qz
            out.write(f"{t:.6f} {x + state[0]:.6f} {y + state[1]:.6f} {z:.6f} {qx:.9f} {qy:.9f} {qz:.9f} {qw:.9f}\n")


def bench_pose_noise(a, tools, data):
    """Colour error on the true floor against pose error: true poses with smooth noise added."""
    gt = os.path.join(data, "ground_truth", "trajectory.tum")
    rows = []
    for sxy, syaw_deg in ((0.005, 0.05), (0.01, 0.1), (0.02, 0.2)):
        out = os.path.join(a.out, "pose_noise", f"{sxy}")
        os.makedirs(out, exist_ok=True)
        traj = os.path.join(out, "poses.tum")
        perturbed_tum(gt, traj, sxy, syaw_deg * 3.141592653589793 / 180)
        print(f"== pose noise {sxy} m / {syaw_deg} deg", flush=True)
        run_app(tools["app"], data, out, ["texture.export_3d=false", f"texture.trajectory={traj}",
                                           "slam.enabled=false"])
        r = score(tools["err"], out, data, gt)  # placed where the noisy poses put it, scored in the true frame
        ate = json.loads(subprocess.check_output([tools["err"], os.path.join(out, "texture.yaml"),
                                                  os.path.join(data, "ground_truth", "floor_texture.yaml"),
                                                  "--estimate", traj, "--ground-truth", gt]))["ate_m"]
        rows.append({"sigma_xy_m": sxy, "sigma_yaw_deg": syaw_deg, "floor": r["floor_placed"]["mae"],
                     "ate_mean_m": ate["unaligned_mean"]})
    return rows


def bench_floor_methods(a, tools, data):
    gt = os.path.join(data, "ground_truth", "trajectory.tum")
    rows = {}
    for case, sets in (("truth_ransac", [f"texture.trajectory={gt}", "slam.enabled=false"]),
                       ("truth_height", [f"texture.trajectory={gt}", "slam.enabled=false",
                                         "texture.floor_method=height"]),
                       ("slam_ransac", []), ("slam_height", ["texture.floor_method=height"])):
        out = os.path.join(a.out, "floor_methods", case)
        print(f"== floor_methods / {case}", flush=True)
        run_app(tools["app"], data, out, ["texture.export_3d=false"] + sets)
        est = gt if case.startswith("truth") else os.path.join(out, "trajectory.tum")
        whole = score(tools["err"], out, data, est)
        ramp = score(tools["err"], out, data, est, RAMP_REGION)
        rows[case] = {"floor_aligned": whole["floor_aligned"]["mae"], "ramp_aligned": ramp["aligned"]["mae"],
                      "ramp_coverage": ramp["aligned"]["coverage"]}
    return rows


def table(results):
    lines = ["world | frames | true poses | SLAM placed | SLAM aligned | aligned - true | SLAM ATE cm (max)"]
    for name, r in results.get("worlds", {}).items():
        if "skipped" in r:
            lines.append(f"{name} | skipped: {r['skipped']}")
            continue
        t, s = r["truth"], r["slam"]
        lines.append(f"{name} | {t['frames_textured']} | {t['floor_aligned']['mae']:.2f} | "
                     f"{s['floor_placed']['mae']:.2f} | {s['floor_aligned']['mae']:.2f} | "
                     f"{s['floor_aligned']['mae'] - t['floor_aligned']['mae']:+.2f} | "
                     f"{100 * s['ate_m']['aligned_mean']:.1f} ({100 * s['ate_m']['aligned_max']:.1f})")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("SLAM_BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench_texture"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--worlds")
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--app")
    ap.add_argument("--docs")
    ap.add_argument("--no-docs", action="store_true")
    ap.add_argument("--no-ablations", action="store_true",
                    help="skip the demo's runs with rgb_motion_compensation / paint_cells switched off")
    a = ap.parse_args()
    meta = bench_meta.start(sys.argv)
    tools = {"app": a.app or os.path.join(a.build, "apps/slam_app/slam_app"),
             "sim": os.path.join(a.build, "tools/slam_sim/slam_sim"),
             "err": os.path.join(a.build, "tools/bench_texture/texture_error")}
    for exe in tools.values():
        if not os.access(exe, os.X_OK):
            sys.exit(f"bench_texture: {exe} is missing: build first (tools/build.sh)")
    if a.worlds:
        worlds = a.worlds.split(",")
    else:
        worlds = ["demo", "ramp"] if a.quick else SHIPPED + COURSE + ["floor_methods"]
    for w in worlds:
        if w not in SHIPPED + COURSE + ["floor_methods"]:
            sys.exit(f"bench_texture: unknown world '{w}'")
    docs = a.docs or (None if (a.no_docs or a.quick or a.worlds) else os.path.join(ROOT, "docs", "bench",
                                                                                 "texture.json"))
    os.makedirs(a.out, exist_ok=True)
    results = {"worlds": {}}
    for w in worlds:
        ini, why = world_ini(w, a.out, a.data)
        if ini is None:
            print(f"== {w}: skipped ({why})", flush=True)
            results["worlds"][w] = {"skipped": why}
            continue
        data = os.path.join(a.out, w, "data")
        simulate(tools["sim"], ini, data)
        if w == "floor_methods":
            results["floor_methods"] = bench_floor_methods(a, tools, data)
        else:
            results["worlds"][w] = bench_world(w, a, tools, data, ablations=w == "demo" and not a.no_ablations)
            if w == "demo" and not a.quick and not a.no_ablations:
                results["pose_noise"] = bench_pose_noise(a, tools, data)
    meta = bench_meta.finish(meta)
    bench_meta.write(os.path.join(a.out, "results.json"), meta, results)
    if docs:
        bench_meta.write(docs, meta, results)
    print(table(results))
    print(f"results: {os.path.join(a.out, 'results.json')}" + (f", {docs}" if docs else ""))


if __name__ == "__main__":
    main()
