#!/usr/bin/env python3
"""Loop-closure benchmark (issue 12): slam_app with ONE configuration (config/carmen.ini)
on data whose truth is known and whose odometry drifts far before loops close:

  * hospital          simulated hospital-scale building (config/sim/hospital.ini: 152 x 82 m,
                      wards of look-alike rooms, three loops of 310-380 m, 180-beam CARMEN scans
                      at 1.5 Hz, laser 0.22 m ahead, dead reckoning tens of metres off);
  * hospital-hokuyo   the same run with a Hokuyo-like lidar (1081 beams over 270 deg, 30 m);
  * radish/<name>     the 13 Radish "corrected" logs (../shared/data/radish-corrected-carmen)
                      with their odometry replaced by drifted reference increments
                      (tools/carmen_drift, seed 1, default drift model).

  tools/bench_loops/bench_loops.py [--data DIR] [--out DIR] [--sets hospital,hospital-hokuyo,radish]
                                   [--regenerate] [--set SECTION.KEY=VALUE ...] [--app SLAM_APP]

For each data set: ATE against the truth (SE(2)-aligned), the relation metric on short-term
relations (< 1 min apart) and on revisits of one place minutes apart (slam_relations from the
truth), for the final trajectory and the filter alone; wall seconds, x real time, peak RSS,
and what the refinement reports (closures, consistency). Writes OUT/results.md and OUT/results.json.
Test data is generated under OUT/data the first time (or with --regenerate).
"""
import argparse, glob, json, os, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("SLAM_BUILD_DIR", os.path.join(ROOT, "build"))
APP = os.path.join(BUILD, "apps/slam_app/slam_app")
EVAL = os.path.join(BUILD, "tools/slam_eval/slam_eval")
RELATIONS = os.path.join(BUILD, "tools/slam_eval/slam_relations")
SIM = os.path.join(BUILD, "tools/slam_sim/slam_sim")
DRIFT = os.path.join(BUILD, "tools/carmen_drift/carmen_drift")
HOKUYO = ["lidar.beams=1081", "lidar.fov_deg=270", "lidar.first_deg=-135", "lidar.range_max=30"]
SIM_SETS = {"hospital": [], "hospital-hokuyo": HOKUYO}


def call(cmd, log_path):
    with open(log_path, "w") as log:
        t0 = time.monotonic()
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
        return rc, time.monotonic() - t0


def make_relations(truth, folder):
    short, revisit = os.path.join(folder, "short.relations"), os.path.join(folder, "revisit.relations")
    if call([RELATIONS, "--ground-truth", truth, "--short", short, "--revisits", revisit],
            os.path.join(folder, "relations.log"))[0] != 0:
        sys.exit(f"bench_loops: slam_relations failed; see {folder}/relations.log")
    return short, revisit


def prepare(name, a):
    """Generates (once) the log, the truth and the relations of one data set."""
    folder = os.path.join(a.out, "data", name)
    done = os.path.join(folder, "ready.json")
    if os.path.exists(done) and not a.regenerate:
        return json.load(open(done))
    os.makedirs(folder, exist_ok=True)
    if name in SIM_SETS:
        cmd = [SIM, "--ini", os.path.join(ROOT, "config/sim/hospital.ini"), "--out", folder, "--quiet"]
        for s in SIM_SETS[name]:
            cmd += ["--set", s]
        if call(cmd, os.path.join(folder, "slam_sim.log"))[0] != 0:
            sys.exit(f"bench_loops: slam_sim failed; see {folder}/slam_sim.log")
        spec = {"log": os.path.join(folder, "log.clf.gz"), "truth": os.path.join(folder, "ground_truth/lidar.tum"),
                "laser_x": 0.22, "stamps": "simulated"}
    else:
        src = os.path.join(a.data, "radish-corrected-carmen", name.split("/", 1)[1] + "-corrected.log.gz")
        log, truth, js = (os.path.join(folder, f) for f in ("log.clf.gz", "reference.tum", "drift.json"))
        if call([DRIFT, "--in", src, "--out", log, "--reference", truth, "--json", js, "--seed", "1"],
                os.path.join(folder, "carmen_drift.log"))[0] != 0:
            sys.exit(f"bench_loops: carmen_drift failed; see {folder}/carmen_drift.log")
        d = json.load(open(js))
        spec = {"log": log, "truth": truth, "laser_x": 0.0, "stamps": d["stamps"],
                "dead_reckoning_max_m": d["dead_reckoning_max_error_m"]}
    spec["short"], spec["revisit"] = make_relations(spec["truth"], folder)
    if "dead_reckoning_max_m" not in spec:
        spec["dead_reckoning_max_m"] = None
    json.dump(spec, open(done, "w"), indent=1)
    return spec


def evaluate(estimate, spec, folder, tag):
    if not os.path.exists(estimate):
        return None
    out = {}
    for kind, extra in (("ate", ["--ground-truth", spec["truth"]]), ("short", ["--relations", spec["short"]]),
                        ("revisit", ["--relations", spec["revisit"]])):
        js = os.path.join(folder, f"eval_{tag}_{kind}.json")
        if subprocess.call([EVAL, "--estimate", estimate, "--json", js] + extra, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL) != 0:
            out[kind] = None
            continue
        j = json.load(open(js))
        if kind == "ate":
            out["ate_rmse"] = j["ate"]["aligned_m"]["rmse"]
            out["ate_max"] = j["ate"]["aligned_m"]["max"]
        else:
            r = j["relations"]
            out[kind] = {"mean": r["translation_m"]["mean"], "max": r["translation_m"]["max"],
                         "rot_mean": r["rotation_deg"]["mean"], "n": r["evaluated"], "worst": r.get("worst", [])}
    return out


def duration(tum):
    t = [float(l.split()[0]) for l in open(tum) if l.strip() and not l.startswith("#")]
    return max(t) - min(t) if t else 0.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench_loops"))
    ap.add_argument("--sets", default="hospital,hospital-hokuyo,radish",
                    help="comma list of hospital, hospital-hokuyo, radish (all 13 logs) or radish/<name>")
    ap.add_argument("--regenerate", action="store_true", help="make the test data again")
    ap.add_argument("--set", action="append", default=[], help="extra slam_app override, for experiments")
    ap.add_argument("--app", default=APP, help="the slam_app to measure (default: this build's)")
    a = ap.parse_args()
    for exe in (a.app, EVAL, RELATIONS, SIM, DRIFT):
        if not os.access(exe, os.X_OK):
            sys.exit(f"bench_loops: {exe} is missing: build first (tools/build.sh)")
    names = []
    for s in a.sets.split(","):
        if s == "radish":
            logs = sorted(glob.glob(os.path.join(a.data, "radish-corrected-carmen", "*-corrected.log.gz")))
            if not logs:
                sys.exit(f"bench_loops: no Radish logs under {a.data}/radish-corrected-carmen")
            names += ["radish/" + os.path.basename(l)[:-len("-corrected.log.gz")] for l in logs]
        elif s in SIM_SETS or s.startswith("radish/"):
            names.append(s)
        else:
            sys.exit(f"bench_loops: unknown set '{s}'")
    rows = []
    for name in names:
        spec = prepare(name, a)
        folder = os.path.join(a.out, "runs", name)
        os.makedirs(folder, exist_ok=True)
        ours = os.path.join(folder, "slam_app")
        cmd = [a.app, "--ini", os.path.join(ROOT, "config/carmen.ini"), "--set", f"input.path={spec['log']}",
               "--set", f"robot.lidar_x={spec['laser_x']}", "--out", ours, "--quiet"]
        for s in a.set:
            cmd += ["--set", s]
        print(f"[{name}] slam_app ...", flush=True)
        rc, wall = call(cmd, os.path.join(folder, "slam_app.log"))
        row = {"set": name, "exit": rc, "wall_s": wall, "stamps": spec["stamps"],
               "dead_reckoning_max_m": spec["dead_reckoning_max_m"]}
        summary_path = os.path.join(ours, "summary.json")
        if os.path.exists(summary_path):
            summary = json.load(open(summary_path))
            row.update({"scans": summary["counts"]["scans"], "peak_rss_mib": summary["peak_rss_mib"],
                        "warnings": summary.get("warnings", []), "refine": summary.get("refine", {})})
            row["data_s"] = duration(os.path.join(ours, "trajectory.tum"))
            row["final"] = evaluate(os.path.join(ours, "trajectory.tum"), spec, folder, "final")
            row["filter"] = evaluate(os.path.join(ours, "trajectory_filter.tum"), spec, folder, "filter")
        else:
            row["failed"] = True
        rows.append(row)
        f = row.get("final") or {}
        print(f"[{name}] exit {rc}, {wall:.1f} s, ATE {f.get('ate_rmse', float('nan')):.3f} m", flush=True)
    json.dump(rows, open(os.path.join(a.out, "results.json"), "w"), indent=1)

    def m(v, d=3):
        return "n/a" if v is None else f"{v:.{d}f}"

    def rel(r):
        return "n/a" if not r else f"{r['mean']:.3f} / {r['max']:.3f}"

    lines = ["| data set | scans | data s | wall s | x real time | peak RSS MiB | ATE m (filter) "
             "| short rel. m mean/max | revisit rel. m mean/max (filter) | closures acc/rej | exit |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r.get("failed"):
            lines.append(f"| {r['set']} | FAILED (exit {r['exit']}) | | | | | | | | | |")
            continue
        f, g = r.get("final") or {}, r.get("filter") or {}
        rt = "n/a (synthetic stamps)" if r["stamps"] == "synthesized" else f"{r['data_s'] / r['wall_s']:.0f}"
        ref = r.get("refine", {})
        closures = f"{ref.get('loop_closures_accepted', 'n/a')}/{ref.get('loop_closures_rejected', 'n/a')}"
        lines.append(f"| {r['set']} | {r['scans']} | {r['data_s']:.0f} | {r['wall_s']:.1f} | {rt} | {r['peak_rss_mib']:.0f} "
                     f"| {m(f.get('ate_rmse'))} ({m(g.get('ate_rmse'))}) | {rel(f.get('short'))} "
                     f"| {rel(f.get('revisit'))} ({rel(g.get('revisit'))}) | {closures} | {r['exit']} |")
    text = "\n".join(lines)
    open(os.path.join(a.out, "results.md"), "w").write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
