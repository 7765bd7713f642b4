#!/usr/bin/env python3
"""Localization on a saved map, end to end on simulated worlds, against the ground truth.

One invocation: slam_sim makes the runs, slam_app maps the first run of each world
(config/demo.ini, SLAM), then localizes other runs on that map (config/localize.ini):
  hallway   a second run on another path, with no start pose (global localization)
  tracking  the same run from its true start pose (localize.initial)
  kidnap    a third run whose robot is picked up and put down 9 m away (slam_sim teleport)
  symmetric a world that looks the same after a half turn: the run must be reported ambiguous
Each localization's trajectory is compared with the truth in the map's frame (the SE(2)
transform between the world and the map comes from the mapping run's alignment, so the
localization is not re-aligned). Speed is given in seconds, as x real time, and as a ratio
to the SLAM run of the same world in the same invocation.

Real logs (--real, the Kuemmerle logs under --data): each log is mapped with
config/carmen.ini, its odometry corrupted with tools/carmen_drift (seed 1), and the
drifted log localized on that map with no start pose; the trajectory is compared with the
mapping run's by stamp, after convergence, and both trajectories with Kuemmerle's relations
(slam_eval). With --mrpt, MRPT's pf-localization (Debian mrpt-apps) runs on the same map and log
(tools/log2rawlog) in the same invocation, with the mapping run's trajectory as its ground truth
(its GT_error.txt): by default from the mapping run's first pose, ours too (--mrpt-mode
tracking; with no start pose its demo settings never converge on ACES), or --mrpt-mode global.
--localize-set KEY=VALUE adds a --set to every localization run (e.g. localize.smooth=false).

  python3 tools/bench_localize/bench_localize.py [--build build] [--out /tmp/bench_localize]
      [--real [--logs aces,intel] [--mrpt [--mrpt-mode tracking|global]]] [--no-sim]
      [--localize-set KEY=VALUE ...] [--docs docs/bench/localize.json]
Writes OUT/results.json (and --docs) and prints a Markdown table.
"""
import argparse, bisect, json, math, os, shutil, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import bench_meta  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SIM_MOUNT = ["--set", "robot.lidar_x=0.30", "--set", "robot.lidar_z=0.51"]

# Runs: (name, world ini, slam_sim --set overrides).
HALL = os.path.join(ROOT, "config/sim/hallway.ini")
SYM = os.path.join(ROOT, "config/sim/symmetric.ini")
RUNS = {
    "hall_map": (HALL, []),
    "hall_b": (HALL, ["world.seed=21", "motion.waypoints=28.75 12.75  1.25 12.75  1.25 1.25  20 1.25",
                      "motion.closed=false"]),
    "hall_kidnap": (HALL, ["world.seed=22", "motion.waypoints=3 1.25  20 1.25  15 12.75  1.25 12.75  1.25 5",
                           "motion.closed=false", "motion.teleport=1 28.75 12.75 180"]),
    "sym_map": (SYM, []),
    "sym_b": (SYM, ["world.seed=32", "motion.waypoints=18.5 6  18.5 10.5  1.5 10.5  1.5 1.5  10 1.5"]),
}


def sh(cmd, log):
    t = time.time()
    with open(log, "w") as f:
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    if rc != 0:
        sys.exit(f"bench_localize: {' '.join(cmd)} failed ({rc}); see {log}")
    return time.time() - t


def read_tum(path):
    out = []
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        t, x, y, _z, qx, qy, qz, qw = map(float, line.split()[:8])
        out.append((t, x, y, 2 * math.atan2(qz, qw)))
    return out


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


class Truth:
    """The true body poses in the map's frame, looked up by stamp (nearest within 1 ms)."""

    def __init__(self, path, world_to_map):
        self.poses = [(t,) + compose(world_to_map, (x, y, th)) for t, x, y, th in read_tum(path)]
        self.stamps = [p[0] for p in self.poses]

    def at(self, t):
        i = bisect.bisect_left(self.stamps, t)
        best = min((j for j in (i - 1, i) if 0 <= j < len(self.stamps)), key=lambda j: abs(self.stamps[j] - t))
        return self.poses[best][1:] if abs(self.stamps[best] - t) < 1e-3 else None


def errors(est, truth, t_from=-1e18, t_to=1e18):
    """(stamp, position error m, heading error deg, true travel m) for each pose in [t_from, t_to]."""
    out, travel, prev = [], 0.0, None
    for t, x, y, th in est:
        g = truth.at(t)
        if g is None:
            continue
        if prev is not None:
            step = math.hypot(g[0] - prev[0], g[1] - prev[1])
            travel += step if step < 0.5 else 0.0  # a teleport is no travel
        prev = g
        if t_from <= t <= t_to:
            out.append((t, math.hypot(x - g[0], y - g[1]), abs(math.degrees(wrap(th - g[2]))), travel))
    return out


def stats(errs):
    if not errs:
        return None
    e = sorted(x[1] for x in errs)
    return {"n": len(e), "mean_m": sum(e) / len(e), "rmse_m": math.sqrt(sum(x * x for x in e) / len(e)),
            "median_m": e[len(e) // 2], "max_m": e[-1],
            "mean_deg": sum(x[2] for x in errs) / len(errs)}


LOCALIZE_SETS = []  # --localize-set: extra --set for every localization run


def localize_sets():
    return [x for kv in LOCALIZE_SETS for x in ("--set", kv)]


def localize(app, name, map_path, data, out, extra):
    cmd = [app, "--ini", os.path.join(ROOT, "config/localize.ini"), "--set", "localize.map=" + map_path,
           "--set", "input.path=" + data, "--out", out, "--quiet"] + SIM_MOUNT + extra + localize_sets()
    wall = sh(cmd, out + ".log")
    summary = json.load(open(os.path.join(out, "summary.json")))
    return cmd, wall, summary


def timed(cmd, log):
    """Runs cmd under /usr/bin/time: (wall s, CPU s); CPU time is the fairer speed on a shared machine."""
    t = time.time()
    with open(log, "w") as f:
        rc = subprocess.call(["/usr/bin/time", "-f", "CPU %U %S"] + cmd, stdout=f, stderr=subprocess.STDOUT)
    wall = time.time() - t
    if rc != 0:
        sys.exit(f"bench_localize: {' '.join(cmd)} failed ({rc}); see {log}")
    cpu = None
    for line in open(log, errors="replace"):
        if line.startswith("CPU "):
            u, sy = line.split()[1:3]
            cpu = float(u) + float(sy)
    return wall, cpu


def after(errs, t_conv):
    e = sorted(x for t, x in errs if t >= t_conv)
    if not e:
        return None
    return {"n": len(e), "mean_m": sum(e) / len(e), "median_m": e[len(e) // 2], "p95_m": e[int(0.95 * len(e))],
            "max_m": e[-1], "within_5cm": sum(1 for x in e if x <= 0.05) / len(e)}


def map_bounds(out):
    res, ox, oy = 0.05, 0.0, 0.0
    for line in open(os.path.join(out, "map.yaml")):
        if line.startswith("resolution:"):
            res = float(line.split(":")[1])
        if line.startswith("origin:"):
            ox, oy = [float(v) for v in line.split("[")[1].split(",")[:2]]
    pgm = open(os.path.join(out, "map.pgm"), "rb").read().split(maxsplit=3)
    w, h = int(pgm[1]), int(pgm[2])
    return ox, ox + w * res, oy, oy + h * res


def mrpt_run(a, d, name, map_dir, log, ref, app, mount):
    """MRPT's pf-localization on the same map and drifted log. Tracking (--mrpt-mode tracking, the
    default): its particles start uniform within 0.3 m and 6 deg of the mapping run's first pose
    (pf-localization has no Gaussian start), 2000 of them as our tracking_particles, and ours runs
    the same log from the same pose (localize.initial) for the speed ratio. Global: its
    localization_demo.ini's 40000 particles over the map's bounds. Either way the rest is MRPT's
    demo ini. Its accuracy is its per-step mean particle distance to the mapping run's trajectory
    (GT_error.txt: the cloud's spread included); converged at the first step from which it stays
    under 0.5 m for 20 steps."""
    rawlog = d(name + "_drift.rawlog")
    sh([os.path.join(a.build, "tools/log2rawlog/log2rawlog"), "--in", log, "--out", rawlog], rawlog + ".log")
    gt = d(name + "_mrpt_gt.txt")
    with open(gt, "w") as f:
        for t, x, y, th in ref:
            f.write(f"{t:.6f} {x:.4f} {y:.4f} {th:.5f}\n")
    tracking = a.mrpt_mode == "tracking"
    _, x0, y0, th0 = ref[0]
    if tracking:
        particles = 2000
        box = (x0 - 0.3, x0 + 0.3, y0 - 0.3, y0 + 0.3)
        extra = f"init_PDF_min_yaw_deg={math.degrees(th0) - 6:.3f}\ninit_PDF_max_yaw_deg={math.degrees(th0) + 6:.3f}\n"
    else:
        particles, box, extra = 40000, map_bounds(map_dir), ""
    demo = "/usr/share/mrpt/config_files/pf-localization/localization_demo.ini"
    ini, out = d(f"{name}_mrpt_{a.mrpt_mode}.ini"), d(f"{name}_mrpt_{a.mrpt_mode}")
    keys = {"map_file": map_dir + "/map.gridmap", "rawlog_file": rawlog, "logOutput_dir": out,
            "3DSceneFrequency": "-1", "SHOW_PROGRESS_3D_REAL_TIME": "false", "particles_count": particles,
            "init_PDF_min_x": box[0], "init_PDF_max_x": box[1], "init_PDF_min_y": box[2], "init_PDF_max_y": box[3]}
    with open(ini, "w") as f:
        for line in open(demo):
            k = line.split("=", 1)[0].strip()
            if k in keys:
                line = f"{k}={keys[k]}\n"
            f.write(line)
            if line.strip() == "[LocalizationExperiment]":
                f.write(f"ground_truth_path_file={gt}\nSAVE_STATS_ONLY=true\n" + extra)
    wall, cpu = timed(["pf-localization", ini], out + ".log")
    errs = [float(v) for v in open(f"{out}_000_{particles:07d}/GT_error.txt").read().split()]
    conv = next((i for i in range(len(errs)) if all(x < 0.5 for x in errs[i:i + 20])), None)
    r = {"mode": a.mrpt_mode,
         "command": "pf-localization " + ini + f" (MRPT's localization_demo.ini: {particles} particles, KLD, "
                    "likelihood field; map, rawlog, start box and ground truth set)",
         "wall_s": wall, "cpu_s": cpu, "steps": len(errs), "converged": conv is not None,
         "convergence_step": conv, "data_s": ref[-1][0] - ref[0][0],
         "after_convergence": after(list(enumerate(errs)), conv if conv is not None else 1e18)}
    if tracking:  # ours from the same start pose, for the speed ratio and the accuracy on the same terms
        loc = d(f"loc_{name}_tracking")
        cmd = [app, "--ini", os.path.join(ROOT, "config/localize.ini"), "--set", "localize.map=" + map_dir + "/map.gridmap",
               "--set", "input.path=" + log, "--set", f"localize.initial={x0:.4f},{y0:.4f},{th0:.5f}", "--out", loc,
               "--quiet"] + mount + localize_sets()
        lwall, lcpu = timed(cmd, loc + ".log")
        r["ours_tracking"] = {"command": " ".join(cmd), "wall_s": lwall, "cpu_s": lcpu,
                              "vs_mapping_run": after(errors_by_stamp(ref, read_tum(loc + "/trajectory.tum")), -1e18)}
        r["cpu_over_ours_tracking"] = cpu / lcpu if cpu and lcpu else None
    return r


def errors_by_stamp(ref, est):
    """(stamp, position error) of each estimated pose with a mapping-run pose at its stamp (within 1 ms)."""
    stamps = [r[0] for r in ref]
    errs = []
    for t, x, y, _ in est:  # by stamp (carmen_drift repairs Intel's backward stamps: those are not compared)
        i = bisect.bisect_left(stamps, t)
        j = min((k for k in (i - 1, i) if 0 <= k < len(stamps)), key=lambda k: abs(stamps[k] - t))
        if abs(stamps[j] - t) < 1e-3:
            errs.append((t, math.hypot(x - ref[j][1], y - ref[j][2])))
    return errs


def relations(a, traj, rel, out):
    """slam_eval against Kuemmerle's relations: mean squared translation / rotation error (m^2, deg^2)."""
    sh([os.path.join(a.build, "tools/slam_eval/slam_eval"), "--estimate", traj, "--relations", rel, "--json", out],
       out + ".log")
    j = json.load(open(out))
    return j.get("relations", j)


REAL = {"aces": "aces.from-bag.clf.gz", "intel": "intel.from-bag.clf.gz", "fr079": "fr079.from-bag.clf.gz"}


def real_logs(a, d, app, results):
    """Maps each log, drifts its odometry, localizes the drifted log on the map with no start pose."""
    drift = os.path.join(a.build, "tools/carmen_drift/carmen_drift")
    for name in a.logs.split(","):
        log = os.path.join(a.data, "derived", REAL[name])
        mount = ["--set", "robot.lidar_x=0.04"] if name == "fr079" else []
        out = d("map_" + name)
        wall = sh([app, "--ini", os.path.join(ROOT, "config/carmen.ini"), "--set", "input.path=" + log, "--out", out,
                   "--quiet"] + mount, out + ".log")
        dlog = d(name + "_drift.clf.gz")
        sh([drift, "--in", log, "--out", dlog, "--reference", d(name + "_odometry.tum"), "--seed", "1",
            "--json", d(name + "_drift.json")], dlog + ".log")
        loc = d("loc_" + name)
        cmd = [app, "--ini", os.path.join(ROOT, "config/localize.ini"), "--set", "localize.map=" + out + "/map.gridmap",
               "--set", "input.path=" + dlog, "--out", loc, "--quiet"] + mount + localize_sets()
        lwall, lcpu = timed(cmd, loc + ".log")
        s = json.load(open(os.path.join(loc, "summary.json")))
        ls = s["localization"]
        ref = read_tum(out + "/trajectory.tum")
        est = read_tum(loc + "/trajectory.tum")
        errs = errors_by_stamp(ref, est)
        t_conv = est[0][0] + ls["convergence"]["time_s"] if ls["converged"] else 1e18
        with open(d(name + "_errors.tsv"), "w") as f:  # the per-time error, for a plot
            f.write("# time since the first scan (s)\tposition error to the mapping run (m)\tconverged\n")
            for t, e in errs:
                f.write(f"{t - est[0][0]:.3f}\t{e:.4f}\t{int(t >= t_conv)}\n")
        r = {"log": log, "mapping_command": "slam_app --ini config/carmen.ini --set input.path=" + log,
             "mapping_wall_s": wall, "drift": json.load(open(d(name + "_drift.json"))), "command": " ".join(cmd),
             "wall_s": lwall, "cpu_s": lcpu, "localize_s": ls["seconds"], "data_s": ls["data_s"],
             "x_real_time_wall": ls["data_s"] / lwall, "x_real_time_cpu": ls["data_s"] / lcpu if lcpu else None,
             "converged": ls["converged"], "convergence": ls["convergence"], "lost": len(ls["lost"]),
             "compared_poses": len(errs), "after_convergence": after(errs, t_conv),
             "warnings": s.get("warnings", [])}
        rel = os.path.join(a.data, name + ".relations")
        if os.path.exists(rel):  # Kuemmerle's relations: the local accuracy of each trajectory, the mapping run's too
            r["relations"] = {k: relations(a, path, rel, d(f"{name}_{k}_relations.json"))
                              for k, path in (("mapping", out + "/trajectory.tum"), ("localization", loc + "/trajectory.tum"))}
        if a.mrpt:
            r["mrpt"] = mrpt_run(a, d, name, out, dlog, ref, app, mount)
            r["mrpt_cpu_over_ours"] = r["mrpt"]["cpu_s"] / lcpu if lcpu and r["mrpt"]["cpu_s"] else None
        results["real_" + name] = r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="/tmp/bench_localize")
    ap.add_argument("--good", type=float, default=0.10, help="recovered: position error below this (m) from then on")
    ap.add_argument("--real", action="store_true", help="also the real logs (Kuemmerle, under --data)")
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "kuemmerle2009-slam-benchmark"))
    ap.add_argument("--logs", default="aces,intel")
    ap.add_argument("--mrpt", action="store_true", help="MRPT's pf-localization side by side (mrpt-apps)")
    ap.add_argument("--mrpt-mode", choices=("tracking", "global"), default="tracking",
                    help="MRPT from the mapping run's first pose (and ours too, for the ratio), or global with its demo's 40000 particles")
    ap.add_argument("--no-sim", dest="sim", action="store_false", help="skip the simulated worlds")
    ap.add_argument("--localize-set", action="append", default=[], metavar="KEY=VALUE",
                    help="an extra --set for every localization run (e.g. localize.smooth=true)")
    ap.add_argument("--docs", help="also write the results here for the README (e.g. docs/bench/localize.json)")
    a = ap.parse_args()
    meta = bench_meta.start(sys.argv)
    LOCALIZE_SETS.extend(a.localize_set)
    if a.mrpt and not shutil.which("pf-localization"):
        sys.exit("bench_localize: pf-localization not found: bash tools/setup.sh --with-baseline")
    sim = os.path.join(a.build, "tools/slam_sim/slam_sim")
    app = os.path.join(a.build, "apps/slam_app/slam_app")
    ev = os.path.join(a.build, "tools/slam_eval/slam_eval")
    os.makedirs(a.out, exist_ok=True)
    d = lambda *p: os.path.join(a.out, *p)

    results = {}
    if a.real:
        real_logs(a, d, app, results)
    if not a.sim:
        return finish(a, meta, results)
    for name, (ini, sets) in RUNS.items():
        cmd = [sim, "--ini", ini, "--set", "kinect.enabled=false", "--out", d("data", name)]
        for s in sets:
            cmd += ["--set", s]
        sh(cmd, d(name + ".sim.log"))

    frames = {}
    for world in ("hall", "sym"):
        out = d("map_" + world)
        cmd = [app, "--ini", os.path.join(ROOT, "config/demo.ini"), "--set", "input.path=" + d("data", world + "_map"),
               "--set", "input.use_camera=false", "--out", out, "--quiet"]
        wall = sh(cmd, out + ".log")
        sh([ev, "--estimate", out + "/trajectory.tum", "--ground-truth", d("data", world + "_map", "ground_truth",
            "trajectory.tum"), "--json", out + "/eval.json"], out + ".eval.log")
        e = json.load(open(out + "/eval.json"))["ate"]
        al = e["alignment"]
        frames[world] = inverse((al["x"], al["y"], math.radians(al["yaw_deg"])))  # world -> map
        s = json.load(open(out + "/summary.json"))
        tr = read_tum(out + "/trajectory.tum")
        results["slam_" + world] = {"command": " ".join(cmd), "wall_s": wall, "data_s": tr[-1][0] - tr[0][0],
                                    "peak_rss_mib": s.get("peak_rss_mib"), "ate_aligned_m": e["aligned_m"]["rmse"]}

    def truth(run, world):
        return Truth(d("data", run, "ground_truth", "trajectory.tum"), frames[world])

    def record(key, cmd, wall, s, extra=None):
        loc = s["localization"]
        r = {"command": " ".join(cmd), "wall_s": wall, "peak_rss_mib": s.get("peak_rss_mib"),
             "localize_s": loc["seconds"], "data_s": loc["data_s"], "x_real_time_localize": loc["x_real_time"],
             "x_real_time_wall": loc["data_s"] / wall, "converged": loc["converged"],
             "convergence": loc["convergence"], "final_ambiguous": loc["final"]["ambiguous"],
             "lost": loc["lost"], "recoveries": loc.get("recoveries"), "warnings": s.get("warnings", [])}
        r.update(extra or {})
        results[key] = r
        return r

    # Global localization on the hallway map, then tracking from the true start.
    tb = truth("hall_b", "hall")
    cmd, wall, s = localize(app, "global", d("map_hall", "map.gridmap"), d("data", "hall_b"), d("loc_global"), [])
    loc = s["localization"]
    online = read_tum(d("loc_global", "trajectory_online.tum"))
    t_conv = online[0][0] + loc["convergence"]["time_s"] if loc["converged"] else 1e18
    full = read_tum(d("loc_global", "trajectory.tum"))
    conv_errs = errors(online, tb)
    at_conv = [e for e in conv_errs if e[0] >= t_conv]
    record("global", cmd, wall, s, {
        "error_at_convergence_m": at_conv[0][1] if at_conv else None,
        "true_travel_to_convergence_m": at_conv[0][3] if at_conv else None,
        "after_convergence_online": stats(errors(online, tb, t_conv)),
        "trajectory_all": stats(errors(full, tb))})

    start = tb.poses[0][1:]
    init = "localize.initial=%.4f,%.4f,%.4f" % start
    cmd, wall, s = localize(app, "tracking", d("map_hall", "map.gridmap"), d("data", "hall_b"), d("loc_tracking"),
                            ["--set", init])
    record("tracking", cmd, wall, s, {"trajectory_all": stats(errors(read_tum(d("loc_tracking", "trajectory.tum")), tb))})

    # The kidnapped robot.
    tk = truth("hall_kidnap", "hall")
    world = json.load(open(d("data", "hall_kidnap", "ground_truth", "world.json")))
    t_jump = world["teleports"][0]["stamp"]
    cmd, wall, s = localize(app, "kidnap", d("map_hall", "map.gridmap"), d("data", "hall_kidnap"), d("loc_kidnap"),
                            ["--set", "localize.recovery=true"])
    errs = errors(read_tum(d("loc_kidnap", "trajectory_online.tum")), tk)
    after = [e for e in errs if e[0] > t_jump]
    # Recovered at the first pose after the jump from which the error stays below --good.
    k = len(after)
    while k > 0 and after[k - 1][1] < a.good:
        k -= 1
    rec = after[k] if k < len(after) else None
    jump_travel = next((e[3] for e in errs if e[0] > t_jump), None)
    record("kidnap", cmd, wall, s, {
        "teleport_stamp": t_jump,
        "recovered": rec is not None,
        "recovery_m": rec[3] - jump_travel if rec else None,
        "recovery_s": rec[0] - t_jump if rec else None,
        "after_recovery_online": stats([e for e in after if rec and e[0] >= rec[0]])})

    # The symmetric world: ambiguity must be reported, with the truth among the places.
    ts = truth("sym_b", "sym")
    cmd, wall, s = localize(app, "symmetric", d("map_sym", "map.gridmap"), d("data", "sym_b"), d("loc_symmetric"), [])
    loc = s["localization"]
    fin = loc["final"]
    g = ts.poses[-1][1:]
    places = [fin["pose"]] + ([fin["second"]] if "second" in fin else [])
    record("symmetric", cmd, wall, s, {
        "ambiguity_warned": any(w.startswith("ambiguous") for w in s.get("warnings", [])),
        "truth_to_nearest_place_m": min(math.hypot(p[0] - g[0], p[1] - g[1]) for p in places)})

    for k in ("global", "tracking", "kidnap"):
        results[k]["speed_vs_slam"] = results["slam_hall"]["wall_s"] / results[k]["wall_s"]
    results["symmetric"]["speed_vs_slam"] = results["slam_sym"]["wall_s"] / results["symmetric"]["wall_s"]
    finish(a, meta, results)

    f = lambda v, p=3: "-" if v is None else (f"{v:.{p}f}" if isinstance(v, float) else str(v))
    print("| run | wall s | x real time (wall) | vs SLAM wall | peak RSS MiB | result |")
    print("|---|---|---|---|---|---|")
    for k in ("slam_hall", "slam_sym"):
        r = results[k]
        print(f"| {k} (mapping) | {r['wall_s']:.1f} | {r['data_s'] / r['wall_s']:.0f} | 1 | {f(r['peak_rss_mib'], 0)} "
              f"| ATE aligned {r['ate_aligned_m']:.4f} m |")
    g, t, kd, sy = (results[k] for k in ("global", "tracking", "kidnap", "symmetric"))
    ac = g["after_convergence_online"] or {}
    print(f"| global | {g['wall_s']:.1f} | {g['x_real_time_wall']:.0f} | {g['speed_vs_slam']:.1f} | "
          f"{f(g['peak_rss_mib'], 0)} | converged {g['converged']} after {f(g['convergence'].get('distance_m'), 2)} m "
          f"(odometry) / {f(g['true_travel_to_convergence_m'], 2)} m (true), {f(g['convergence'].get('time_s'), 1)} s; "
          f"error there {f(g['error_at_convergence_m'])} m; online after: mean {f(ac.get('mean_m'))} m, "
          f"max {f(ac.get('max_m'))} m; trajectory.tum mean {f(g['trajectory_all']['mean_m'])} m |")
    print(f"| tracking | {t['wall_s']:.1f} | {t['x_real_time_wall']:.0f} | {t['speed_vs_slam']:.1f} | "
          f"{f(t['peak_rss_mib'], 0)} | trajectory.tum mean {f(t['trajectory_all']['mean_m'])} m, "
          f"rmse {f(t['trajectory_all']['rmse_m'])} m, max {f(t['trajectory_all']['max_m'])} m |")
    ar = kd["after_recovery_online"] or {}
    print(f"| kidnap | {kd['wall_s']:.1f} | {kd['x_real_time_wall']:.0f} | {kd['speed_vs_slam']:.1f} | "
          f"{f(kd['peak_rss_mib'], 0)} | recovered {kd['recovered']} {f(kd['recovery_m'], 2)} m / "
          f"{f(kd['recovery_s'], 1)} s after the jump; then mean {f(ar.get('mean_m'))} m |")
    print(f"| symmetric | {sy['wall_s']:.1f} | {sy['x_real_time_wall']:.0f} | {sy['speed_vs_slam']:.1f} | "
          f"{f(sy['peak_rss_mib'], 0)} | ambiguous at the end {sy['final_ambiguous']}, warned {sy['ambiguity_warned']}; "
          f"truth {f(sy['truth_to_nearest_place_m'])} m from the nearest reported place |")



def finish(a, meta, results):
    json.dump(results, open(os.path.join(a.out, "results.json"), "w"), indent=1)
    if a.docs:
        bench_meta.write(a.docs, bench_meta.finish(meta), results)
    f = lambda v, p=3: "-" if v is None else (f"{v:.{p}f}" if isinstance(v, float) else str(v))
    for k, r in results.items():
        if not k.startswith("real_"):
            continue
        ac = r["after_convergence"] or {}
        print(f"| {k[5:]} drifted, global | {r['wall_s']:.1f} s wall, {f(r['cpu_s'], 1)} s CPU | "
              f"{r['x_real_time_wall']:.0f}x wall, {f(r['x_real_time_cpu'], 0)}x CPU | converged {r['converged']} after "
              f"{f(r['convergence'].get('time_s'), 1)} s / {f(r['convergence'].get('distance_m'), 2)} m; lost {r['lost']}; "
              f"vs the mapping run after convergence: mean {f(ac.get('mean_m'))} m, median {f(ac.get('median_m'))} m, "
              f"p95 {f(ac.get('p95_m'))} m, within 5 cm {f(ac.get('within_5cm'), 2)} |")
        if "relations" in r:
            rl = r["relations"]
            print(f"| {k[5:]} Kuemmerle relations | translation mean {rl['mapping']['translation_m']['mean']:.4f} m "
                  f"(mapping run) / {rl['localization']['translation_m']['mean']:.4f} m (localization) | "
                  f"rotation {rl['mapping']['rotation_deg']['mean']:.3f} / {rl['localization']['rotation_deg']['mean']:.3f} deg |")
        if "mrpt" in r:
            m = r["mrpt"]
            mc = m["after_convergence"] or {}
            print(f"| {k[5:]} MRPT pf-localization ({m.get('mode', 'global')}) | {m['wall_s']:.1f} s wall, {f(m['cpu_s'], 1)} s CPU | "
                  f"{m['data_s'] / m['wall_s']:.0f}x wall; ours (global) {f(r['mrpt_cpu_over_ours'], 1)}x less CPU | converged "
                  f"{m['converged']} at step {m['convergence_step']}; mean particle distance after: {f(mc.get('mean_m'))} m, "
                  f"median {f(mc.get('median_m'))} m |")
            if "ours_tracking" in m:
                o = m["ours_tracking"]
                oc = o["vs_mapping_run"] or {}
                print(f"| {k[5:]} ours, tracking from the same pose | {o['wall_s']:.1f} s wall, {f(o['cpu_s'], 1)} s CPU | "
                      f"MRPT / ours CPU {f(m['cpu_over_ours_tracking'], 1)}x | mean {f(oc.get('mean_m'))} m, "
                      f"median {f(oc.get('median_m'))} m vs the mapping run |")


if __name__ == "__main__":
    main()
