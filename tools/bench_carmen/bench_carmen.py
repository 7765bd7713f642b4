#!/usr/bin/env python3
"""Real-data benchmark (Kuemmerle et al. 2009 logs): slam_app with ONE configuration
(config/carmen.ini, not tuned per data set) against MRPT's own rbpf-slam, in one run.

  tools/bench_carmen/bench_carmen.py [--data DIR] [--out DIR] [--sets intel,aces,fr079,mit-killian]
                                     [--inputs carmen,rosbag,ros2] [--seeds 1,2,3]
                                     [--no-mrpt] [--mrpt-particles 20] [--set SECTION.KEY=VALUE ...]

--inputs picks what slam_app reads of each log: carmen = the derived CARMEN text
(config/carmen.ini, laser offset given), rosbag = the benchmark's own ROS 1 bag
(config/rosbag.ini, mount from its /tf_static), ros2 = that bag converted to a
ROS 2 sqlite3 bag by tools' bag_convert (timed separately). MRPT runs once per log,
on the CARMEN input.

For each log: slam_app's wall time, scans/s, peak RSS and the relation metric of the
final (refined) and the filter-only trajectory; MRPT rbpf-slam (ICP-based proposal,
its shipped gridmapping_RBPF_ICPbased_intel.ini) on the same log converted by our io
module; the ratio of wall times. Writes OUT/results.md and OUT/results.json.
"""
import argparse, json, os, shutil, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import bench_meta  # noqa: E402
BUILD = os.environ.get("SLAM_BUILD_DIR", os.path.join(ROOT, "build"))
APP = os.path.join(BUILD, "apps/slam_app/slam_app")
EVAL = os.path.join(BUILD, "tools/slam_eval/slam_eval")
MRPT = os.path.join(ROOT, "tools/baseline/mrpt_rbpf_slam.sh")
CONVERT = os.path.join(BUILD, "tools/bag_convert/bag_convert")
# Per-log facts from the data's SOURCE.md (laser mount; whether its stamps match the relations).
LOGS = {
    "intel": {"log": "derived/intel.from-bag.clf.gz", "bag": "intel.orig.bag", "laser_x": 0.0,
              "relations": "intel.relations"},
    "aces": {"log": "derived/aces.from-bag.clf.gz", "bag": "aces.orig.bag", "laser_x": 0.0,
             "relations": "aces.relations"},
    "fr079": {"log": "derived/fr079.from-bag.clf.gz", "bag": "fr079.orig.bag", "laser_x": 0.04,
              "relations": "fr079.relations"},
    # Synthetic stamps: cannot be matched to its relations; speed and map only.
    "mit-killian": {"log": "derived/mit-killian.from-clf2bag.clf.gz", "bag": "mit-killian.clf2bag.bag",
                    "laser_x": 0.0, "relations": None},
}


def run(cmd, log_path):
    with open(log_path, "w") as log:
        t0 = time.monotonic()
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
        return rc, time.monotonic() - t0


def relation_metric(estimate, relations, out_json, laser_x=0.0):
    """Relation metric of the body's trajectory, or of the laser's when laser_x != 0."""
    if relations is None or not os.path.exists(estimate):
        return None
    cmd = [EVAL, "--estimate", estimate, "--relations", relations, "--json", out_json]
    if laser_x:
        cmd += ["--frame", f"{laser_x},0,0"]
    rc = subprocess.call(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if rc != 0:
        return None
    r = json.load(open(out_json))["relations"]
    return {"trans_m": r["translation_m"]["mean"], "trans_std": r["translation_m"]["std"],
            "rot_deg": r["rotation_deg"]["mean"], "rot_std": r["rotation_deg"]["std"],
            "evaluated": r["evaluated"], "unmatched": r["unmatched"]}


def log_duration(tum):
    stamps = [float(l.split()[0]) for l in open(tum) if l.strip() and not l.startswith("#")]
    return max(stamps) - min(stamps) if stamps else 0.0


def row_key(r):
    return (r["set"], r["tool"], r.get("input"), str(r.get("seed")), tuple(r.get("sets", [])))


def merge_docs(path, meta, rows):
    """docs file: {"runs": [{"meta", "results": rows}]}; this run's rows replace their keys' rows in older runs."""
    runs = json.load(open(path))["runs"] if os.path.exists(path) else []
    mine = {row_key(r) for r in rows}
    kept = []
    for run in runs:
        run["results"] = [r for r in run["results"] if row_key(r) not in mine]
        if run["results"]:
            kept.append(run)
    kept.append({"meta": meta, "results": rows})
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    json.dump({"runs": kept}, open(path + ".tmp", "w"), indent=1)
    os.replace(path + ".tmp", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "kuemmerle2009-slam-benchmark"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "bench_carmen"))
    ap.add_argument("--sets", default="intel,aces,fr079,mit-killian")
    ap.add_argument("--inputs", default="carmen", help="comma list of carmen, rosbag, ros2")
    ap.add_argument("--seeds", default="1", help="comma list of slam.seed values")
    ap.add_argument("--no-mrpt", action="store_true", help="skip MRPT's rbpf-slam (it takes minutes per log)")
    ap.add_argument("--mrpt-particles", type=int, default=20)
    ap.add_argument("--set", action="append", default=[], help="extra slam_app override, for experiments")
    ap.add_argument("--docs", help="results file for the README (default docs/bench/carmen.json)")
    ap.add_argument("--no-docs", action="store_true")
    a = ap.parse_args()
    meta = bench_meta.start(sys.argv)
    if not os.path.isdir(a.data):
        sys.exit(f"bench_carmen: data folder {a.data} not found")
    for exe in (APP, EVAL):
        if not os.access(exe, os.X_OK):
            sys.exit(f"bench_carmen: {exe} is missing: build first (tools/build.sh)")
    inputs = a.inputs.split(",")
    for i in inputs:
        if i not in ("carmen", "rosbag", "ros2"):
            sys.exit(f"bench_carmen: unknown input '{i}' (carmen, rosbag, ros2)")
    if "ros2" in inputs and not os.access(CONVERT, os.X_OK):
        sys.exit(f"bench_carmen: {CONVERT} is missing: build first (tools/build.sh)")
    rows = []
    for name in a.sets.split(","):
        spec = LOGS[name]
        log = os.path.join(a.data, spec["log"])
        rel = os.path.join(a.data, spec["relations"]) if spec["relations"] else None
        out = os.path.join(a.out, name)
        os.makedirs(out, exist_ok=True)
        for inp in inputs:
            if inp == "carmen":
                cmd = [APP, "--ini", os.path.join(ROOT, "config/carmen.ini"), "--set", f"input.path={log}",
                       "--set", f"robot.lidar_x={spec['laser_x']}"]
            else:
                source = os.path.join(a.data, spec["bag"])
                if inp == "ros2":
                    source = os.path.join(out, "ros2_bag")
                    shutil.rmtree(source, ignore_errors=True)
                    rc, cwall = run([CONVERT, "--in", os.path.join(a.data, spec["bag"]), "--out", source],
                                    os.path.join(out, "bag_convert.log"))
                    if rc != 0:
                        print(f"[{name}] bag_convert failed (exit {rc}); see {out}/bag_convert.log", flush=True)
                        rows.append({"set": name, "tool": "slam_app", "input": inp, "failed": True})
                        continue
                    print(f"[{name}] bag_convert: {cwall:.1f} s", flush=True)
                cmd = [APP, "--ini", os.path.join(ROOT, "config/rosbag.ini"), "--set", f"input.path={source}"]
            for seed in a.seeds.split(","):
                tag = f"{inp}_seed{seed}"
                ours = os.path.join(out, "slam_app" if tag == "carmen_seed1" else f"slam_app_{tag}")
                full = cmd + ["--set", f"slam.seed={seed}", "--out", ours, "--quiet"]
                for x in a.set:
                    full += ["--set", x]
                print(f"[{name}] slam_app ({inp}, seed {seed}) ...", flush=True)
                rc, wall = run(full, os.path.join(out, f"slam_app_{tag}.log"))
                if rc != 0:
                    print(f"[{name}] slam_app failed (exit {rc}); see {out}/slam_app_{tag}.log", flush=True)
                    rows.append({"set": name, "tool": "slam_app", "input": inp, "seed": seed, "failed": True})
                    continue
                summary = json.load(open(os.path.join(ours, "summary.json")))
                duration = log_duration(os.path.join(ours, "trajectory.tum"))
                ev = os.path.join(out, f"eval_{tag}")
                row = {"set": name, "tool": "slam_app", "input": inp, "seed": seed,
                       "scans": summary["counts"]["scans"],
                       "processed": summary.get("slam", {}).get("updates", 0),
                       "particles": summary.get("slam", {}).get("particles", 0), "wall_s": wall,
                       "load_s": summary["stages"]["load_s"],
                       "slam_s": summary["stages"].get("slam_s", 0.0),
                       "refine_s": summary["stages"].get("refine_s", 0.0),
                       "filter_stats": {k: summary.get("slam", {}).get(k) for k in
                                        ("resample_count", "failed_matches", "ess_summary", "distinct_ancestors")},
                       "data_s": duration, "peak_rss_mib": summary["peak_rss_mib"],
                       "final": relation_metric(os.path.join(ours, "trajectory.tum"), rel, ev + ".json"),
                       "filter": relation_metric(os.path.join(ours, "trajectory_filter.tum"), rel,
                                                 ev + "_filter.json"),
                       "map": os.path.join(ours, "map.png")}
                if spec["laser_x"]:
                    row["laser_frame"] = relation_metric(os.path.join(ours, "trajectory.tum"), rel,
                                                         ev + "_laser.json", spec["laser_x"])
                    row["filter_laser_frame"] = relation_metric(os.path.join(ours, "trajectory_filter.tum"), rel,
                                                                ev + "_filter_laser.json", spec["laser_x"])
                rows.append(row)
        if not a.no_mrpt:
            base = next((r for r in rows if r["set"] == name and not r.get("failed")), None)
            print(f"[{name}] MRPT rbpf-slam ...", flush=True)
            mrpt_out = os.path.join(out, "mrpt")
            rc, mwall = run([MRPT, "--log", log, "--out", mrpt_out, "--particles", str(a.mrpt_particles),
                             "--laser-x", str(spec["laser_x"])], os.path.join(out, "mrpt.log"))
            m = {"set": name, "tool": "mrpt rbpf-slam", "input": "carmen", "seed": "-",
                 "scans": base["scans"] if base else 0, "particles": a.mrpt_particles,
                 "failed": rc != 0 or base is None, "data_s": base["data_s"] if base else 0}
            if not m["failed"]:
                t = dict(l.split() for l in open(os.path.join(mrpt_out, "time.txt")))
                m.update({"wall_s": float(t["wall_s"]), "peak_rss_mib": float(t["peak_rss_mib"]),
                          "final": relation_metric(os.path.join(mrpt_out, "trajectory.tum"), rel,
                                                   os.path.join(out, "eval_mrpt.json"))})
                if spec["laser_x"]:
                    m["laser_frame"] = relation_metric(os.path.join(mrpt_out, "trajectory.tum"), rel,
                                                       os.path.join(out, "eval_mrpt_laser.json"), spec["laser_x"])
                base["mrpt_wall_ratio"] = m["wall_s"] / base["wall_s"]
            rows.append(m)
    for r in rows:
        r["sets"] = list(a.set) if r["tool"] == "slam_app" else []
    meta = bench_meta.finish(meta)
    bench_meta.write(os.path.join(a.out, "results.json"), meta, rows)
    docs = a.docs or (None if a.no_docs else os.path.join(ROOT, "docs", "bench", "carmen.json"))
    if docs:
        merge_docs(docs, meta, rows)
    lines = ["| data set | tool | input | seed | scans | processed | particles | wall s | load s | scans/s "
             "| x real time | peak RSS MiB | trans m (filter) | rot deg (filter) | MRPT wall / ours |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    fmt = lambda m: "n/a" if not m else f"{m['trans_m']:.4f} ± {m['trans_std']:.4f}"
    fmr = lambda m: "n/a" if not m else f"{m['rot_deg']:.3f} ± {m['rot_std']:.3f}"
    for r in rows:
        if r.get("failed"):
            lines.append(f"| {r['set']} | {r['tool']} | {r.get('input', '')} | {r.get('seed', '')} | FAILED "
                         "| | | | | | | | | | |")
            continue
        filt_t = f" ({r['filter']['trans_m']:.4f})" if r.get("filter") else ""
        filt_r = f" ({r['filter']['rot_deg']:.3f})" if r.get("filter") else ""
        ratio = f"{r['mrpt_wall_ratio']:.1f}" if "mrpt_wall_ratio" in r else ""
        load = f"{r['load_s']:.1f}" if "load_s" in r else ""
        lines.append(
            f"| {r['set']} | {r['tool']} | {r.get('input', '')} | {r.get('seed', '')} | {r['scans']} "
            f"| {r.get('processed', '')} | {r['particles']} | {r['wall_s']:.1f} | {load} "
            f"| {r['scans'] / r['wall_s']:.0f} | {r['data_s'] / r['wall_s']:.0f} "
            f"| {r['peak_rss_mib']:.0f} | {fmt(r.get('final'))}{filt_t} | {fmr(r.get('final'))}{filt_r} | {ratio} |")
    # The filter alone (trajectory_filter.tum, its stage's seconds) beside the refined result and MRPT.
    lines += ["", "Filter alone beside the refined result (relation metric; FR079 also at the laser's pose):", "",
              "| data set | tool | input | seed | filter trans m | filter rot deg | filter s | filter x real time "
              "| refined trans m | refined rot deg | laser: filter / refined trans m | resamplings "
              "| median ESS / N | ancestors 100 updates back |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r.get("failed"):
            continue
        f, fin, st = r.get("filter"), r.get("final"), r.get("filter_stats") or {}
        if r["tool"] != "slam_app":
            f = None
        laser_cell = ""
        if r.get("laser_frame"):
            fl = r.get("filter_laser_frame")
            laser_cell = f"{fl['trans_m']:.4f} / " if fl else "n/a / "
            laser_cell += f"{r['laser_frame']['trans_m']:.4f}"
        slam_s = r.get("slam_s")
        ess = (st.get("ess_summary") or {}).get("median_fraction")
        anc = (st.get("distinct_ancestors") or {}).get("100_updates_back")
        lines.append(
            f"| {r['set']} | {r['tool']} | {r.get('input', '')} | {r.get('seed', '')} | {f['trans_m']:.4f} "
            f"| {f['rot_deg']:.3f} " if f else f"| {r['set']} | {r['tool']} | {r.get('input', '')} | {r.get('seed', '')} | | ")
        lines[-1] += (f"| {slam_s:.1f} | {r['data_s'] / slam_s:.0f} " if slam_s else "| | ") + \
            (f"| {fin['trans_m']:.4f} | {fin['rot_deg']:.3f} " if fin else "| n/a | n/a ") + \
            f"| {laser_cell} | {st.get('resample_count', '')} | " + \
            (f"{ess:.2f}" if ess is not None else "") + f" | {anc if anc is not None else ''} |"
    laser = [r for r in rows if r.get("laser_frame")]
    if laser:
        # The relations may be given for the laser's pose rather than the body's (FR079: see README).
        lines += ["", "Same trajectories, relation metric of the laser's pose (body pose (+) laser mount):", "",
                  "| data set | tool | input | seed | laser x m | trans m | rot deg |",
                  "|---|---|---|---|---|---|---|"]
        for r in laser:
            lines.append(f"| {r['set']} | {r['tool']} | {r.get('input', '')} | {r.get('seed', '')} "
                         f"| {LOGS[r['set']]['laser_x']} | {fmt(r['laser_frame'])} | {fmr(r['laser_frame'])} |")
    text = "\n".join(lines)
    open(os.path.join(a.out, "results.md"), "w").write(text + "\n")
    print(text)
    for r in rows:
        if r.get("map"):
            print(f"map: {r['map']}")


if __name__ == "__main__":
    main()
