#!/usr/bin/env python3
"""Writes the README's benchmark tables from the benchmarks' result files, so
no figure in them can go stale silently:

  docs/bench/slam.json     <- tools/bench_slam/bench_slam.sh
  docs/bench/texture.json  <- tools/bench_texture/bench_texture.py
  docs/bench/carmen.json   <- tools/bench_carmen/bench_carmen.py (two tables: CARMEN logs, bags)
  docs/bench/localize.json <- tools/bench_localize/bench_localize.py --real --docs docs/bench/localize.json

Each table sits between `<!-- bench:NAME -->` and `<!-- /bench:NAME -->` in
README.md and says which command, commit and machine load produced it.

  tools/make_readme_tables.py           rewrite README.md
  tools/make_readme_tables.py --check   exit 1 if README.md differs from what the files give (a ctest)
"""
import argparse, json, os, re, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")
DOCS = os.path.join(ROOT, "docs", "bench")


def provenance(meta):
    m = meta["machine"]
    dirty = " plus uncommitted changes" if meta.get("uncommitted_changes") else ""
    return (f"`{meta['command']}` at commit {meta['commit']}{dirty}, {meta['started_utc']}, "
            f"{meta['wall_s']:.0f} s; {m['cores']} cores ({m['cpu']}), load average "
            f"{meta['load_at_start'][0]:.1f} at the start and {meta['load_at_end'][0]:.1f} at the end")


def num(v, fmt):
    return "–" if v is None else format(v, fmt)


def slam_table(doc):
    r, meta = doc["results"], doc["meta"]
    runs = r["runs"]
    scans = f"{r['lidar_scans']:,}".replace(",", " ")
    out = [f"Measured by {provenance(meta)}. World `{r['world']}`: {scans} lidar scans, "
           f"{r['data_s']:.1f} s of data; wall time is the best of the repeats.", "",
           "| run | wall s | CPU s | peak RSS MiB | ATE cm | dead reckoning ATE cm | true walls found / map walls on a true "
           "wall (within one cell) |",
           "|---|---|---|---|---|---|---|"]
    ours_100 = next((x for x in runs if not x.get("mrpt") and not x.get("single_map") and x.get("particles") == 100),
                    None)
    for x in runs:
        if x.get("mrpt"):
            ratio = f" ({x['wall_s'] / ours_100['wall_s']:.1f}x our wall time at 100 particles)" if ours_100 else ""
            out.append(f"| MRPT 2.5 `rbpf-slam`, {x['particles']} particles (ICP-based, shipped intel settings) | "
                       f"{x['wall_s']:.1f}{ratio} | single thread | {x['peak_rss_mib']:.0f} | {100 * x['ate_m']:.2f} "
                       f"| | – |")
            continue
        name = (f"single-map mode (the source report's method), {x['particles']} particles" if x.get("single_map")
                else f"RBPF, {x['particles']} particles")
        ratio = x["dead_reckoning_ate_m"] / x["ate_m"] if x["ate_m"] > 0 else float("nan")
        out.append(f"| {name} | {x['wall_s']:.1f} | {x['cpu_s']:.1f} | {x['peak_rss_mib']:.0f} | "
                   f"{100 * x['ate_m']:.2f} ({ratio:.1f}x better) | {100 * x['dead_reckoning_ate_m']:.1f} | "
                   f"{100 * x['wall_recall_1cell']:.1f} % / {100 * x['occupied_precision_1cell']:.1f} % |")
    return "\n".join(out)


def texture_table(doc):
    r, meta = doc["results"], doc["meta"]
    out = [f"Measured by {provenance(meta)}.", "",
           "| world | frames | true poses | SLAM poses, placed | SLAM poses, aligned | aligned − true | SLAM ATE cm "
           "(max) | painted off the true floor, true / SLAM poses |",
           "|---|---|---|---|---|---|---|---|"]
    allcells = ["| world | true poses | SLAM poses, placed | SLAM poses, aligned |", "|---|---|---|---|"]
    speed = None
    for name, w in r["worlds"].items():
        if "skipped" in w:
            out.append(f"| {name} | skipped: {w['skipped']} | | | | | | |")
            continue
        t, s = w["truth"], w["slam"]
        tf, sf = t["floor_aligned"], s["floor_aligned"]
        off = lambda x: 100.0 * x["off_floor"] / max(1, x["cells"] + x["off_floor"])
        out.append(f"| {name} | {t['frames_textured']} | {tf['mae']:.2f} | {s['floor_placed']['mae']:.2f} | "
                   f"{sf['mae']:.2f} | {sf['mae'] - tf['mae']:+.2f} | {100 * s['ate_m']['aligned_mean']:.1f} "
                   f"({100 * s['ate_m']['aligned_max']:.1f}) | {off(tf):.1f} % / {off(sf):.1f} % |")
        allcells.append(f"| {name} | {t['aligned']['mae']:.2f} | {s['placed']['mae']:.2f} | {s['aligned']['mae']:.2f} |")
        if name == "course20":
            speed = s
    out += ["", "The same runs over every painted cell (wall margins and paint beyond walls included):", ""] + allcells
    demo = r["worlds"].get("demo", {})
    ab = [(k, demo[k]) for k in ("truth_without_rgb_motion", "slam_without_rgb_motion", "slam_paint_all_cells")
          if k in demo]
    if ab:
        label = {"truth_without_rgb_motion": "true poses, colours registered as if taken at the disparity stamp "
                                             "(`rgb_motion_compensation = false`)",
                 "slam_without_rgb_motion": "SLAM poses, the same",
                 "slam_paint_all_cells": "SLAM poses, painting every cell (`paint_cells = all`)"}
        base = {"truth": demo["truth"], "slam": demo["slam"]}
        out += ["", "What the texture's choices bring (demo; each switched off in turn):", "",
                "| run | aligned, true floor | aligned, every painted cell | painted off the true floor |",
                "|---|---|---|---|"]
        for k, v in [("truth", base["truth"]), ("slam", base["slam"])] + ab:
            name = {"truth": "true poses, as shipped", "slam": "SLAM poses, as shipped"}.get(k) or label[k]
            f = v["floor_aligned"]
            out.append(f"| {name} | {f['mae']:.2f} | {v['aligned']['mae']:.2f} | "
                       f"{100.0 * f['off_floor'] / max(1, f['cells'] + f['off_floor']):.1f} % |")
    pn = r.get("pose_noise")
    if pn:
        truth = r["worlds"].get("demo", {}).get("truth", {}).get("floor_aligned", {}).get("mae")
        out += ["", "How the error grows with the pose error (demo, true poses plus smooth noise with a 3 s time "
                    "constant; error on the true floor):", "",
                "| pose noise (std per axis) | mean position error cm | error |", "|---|---|---|"]
        if truth is not None:
            out.append(f"| none | 0 | {truth:.2f} |")
        for x in pn:
            out.append(f"| {100 * x['sigma_xy_m']:g} cm, {x['sigma_yaw_deg']:g}° | {100 * x['ate_mean_m']:.1f} | "
                       f"{x['floor']:.2f} |")
    fm = r.get("floor_methods")
    if fm:
        out += ["", "Floor detection on a ramp (`tools/bench_texture/ramp.ini`; the ramp's footprint, aligned error):", "",
                "| case | ramp covered | error on the ramp | error on the whole floor |", "|---|---|---|---|"]
        names = {"truth_ransac": "true poses, RANSAC plane (default)",
                 "truth_height": "true poses, height threshold (the report's method)",
                 "slam_ransac": "SLAM poses, RANSAC plane", "slam_height": "SLAM poses, height threshold"}
        for k, v in fm.items():
            out.append(f"| {names.get(k, k)} | {100 * v['ramp_coverage']:.1f} % | {v['ramp_aligned']:.2f} | "
                       f"{v['floor_aligned']:.2f} |")
    if speed:
        out += ["", f"Speed on course20 (as shipped, 3-D export on): {speed['frames_textured']} frames textured in "
                    f"{speed['texture_s']:.1f} s ({speed['frames_per_s']:.0f} frames/s, "
                    f"{speed['cpu_ms_per_frame']:.1f} ms of CPU per frame over the texture threads), "
                    f"{speed['texture_s'] / speed['slam_s']:.2f}x the run's SLAM stage ({speed['slam_s']:.1f} s); "
                    f"the 3-D export took {num(speed['export_3d_s'], '.1f')} s of it; peak RSS "
                    f"{speed['peak_rss_mib']:.0f} MiB."]
    return "\n".join(out)


def carmen_rows(doc):
    out, rows = [], []
    for i, run in enumerate(doc["runs"], 1):
        logs = sorted({x["set"] for x in run["results"]})
        out.append(f"[{i}] {provenance(run['meta'])}: {', '.join(logs)}.")
        rows += [dict(x, run=i) for x in run["results"]]
    return out, rows


NAMES = {"intel": "Intel", "aces": "ACES", "fr079": "FR079", "mit-killian": "MIT-Killian"}


def carmen_table(doc):
    """The shipped config/carmen.ini on each CARMEN log (seed 1), against MRPT's rbpf-slam."""
    runs, rows = carmen_rows(doc)
    rows = [x for x in rows if x.get("input", "carmen") == "carmen" and not x.get("sets")]
    mrpt = {x["set"]: x for x in rows if x["tool"] != "slam_app"}
    ours = [x for x in rows if x["tool"] == "slam_app" and str(x.get("seed", "1")) == "1"]
    used = sorted({x["run"] for x in ours} | {x["run"] for x in mrpt.values()})
    mrpt_particles = next((x["particles"] for x in mrpt.values()), None)
    head = "MRPT `rbpf-slam`" + (f" ({mrpt_particles} particles)" if mrpt_particles else "") + ": wall s, m / deg"
    out = [r for i, r in enumerate(runs, 1) if i in used]
    out += ["", f"| log | scans | data s | slam_app wall s (x real time) | peak RSS MiB | translation m | rotation deg | "
                f"filter alone, m / deg | {head} | run |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    pm = lambda m: "–" if not m else f"**{m['trans_m']:.4f}** ± {m['trans_std']:.3f}"
    pr = lambda m: "–" if not m else f"**{m['rot_deg']:.2f}** ± {m['rot_std']:.2f}"
    for x in ours:
        name = NAMES.get(x["set"], x["set"])
        if x.get("failed"):
            out.append(f"| {name} | FAILED | | | | | | | | [{x['run']}] |")
            continue
        f = x.get("filter")
        filt = f"{f['trans_m']:.3f} / {f['rot_deg']:.2f}" if f else "–"
        m = mrpt.get(x["set"])
        if m is None:
            mcol = "not run"
        elif m.get("failed"):
            mcol = f"failed [{m['run']}]"
        else:
            mf = m.get("final")
            # A speed ratio only between runs of one invocation (same machine load).
            ratio = f" ({m['wall_s'] / x['wall_s']:.1f}x ours)" if m["run"] == x["run"] else ""
            mcol = (f"{m['wall_s']:.1f}{ratio}" + (f", {mf['trans_m']:.3f} / {mf['rot_deg']:.2f}" if mf else ""))
            if m["run"] != x["run"]:
                mcol += f" [{m['run']}: another run, no speed ratio]"
        cells = [name, f"{x['scans']:,}".replace(",", " "), f"{x['data_s']:,.0f}".replace(",", " "),
                 f"{x['wall_s']:.1f} ({x['data_s'] / x['wall_s']:.0f}x)", f"{x['peak_rss_mib']:.0f}",
                 pm(x.get("final")), pr(x.get("final")), filt, mcol, f"[{x['run']}]"]
        out.append("| " + " | ".join(cells) + " |")
        if x.get("laser_frame"):
            lm = m.get("laser_frame") if m and not m.get("failed") else None
            lcol = f"{lm['trans_m']:.3f} / {lm['rot_deg']:.2f}" if lm else ""
            out.append(f"| {name}, laser's pose | | | | | {pm(x['laser_frame'])} | {pr(x['laser_frame'])} | | {lcol} | |")
    return "\n".join(out)


def bags_table(doc):
    """The benchmark's logs read as CARMEN text, ROS 1 bags and converted ROS 2 bags, per seed."""
    runs, rows = carmen_rows(doc)
    rows = [x for x in rows if x["tool"] == "slam_app" and not x.get("failed")]
    columns = [("carmen", (), "CARMEN log, `carmen.ini`"), ("rosbag", (), "ROS 1 bag, `rosbag.ini`"),
               ("ros2", (), "ROS 2 bag made by `bag_convert`"),
               ("rosbag", ("rosbag.order=seq",), "ROS 1 bag, `--set rosbag.order=seq`")]
    if not any(x.get("input") in ("rosbag", "ros2") for x in rows):
        return "No bag runs yet: run `tools/bench_carmen/bench_carmen.py --inputs carmen,rosbag,ros2`."
    used = set()
    out = ["| log | " + " | ".join(c[2] for c in columns) + " |", "|---" * (len(columns) + 1) + "|"]
    for log in ("intel", "aces", "fr079"):
        laser = log == "fr079"
        cells = []
        for inp, sets, _ in columns:
            picked = sorted((x for x in rows if x["set"] == log and x.get("input") == inp and
                             tuple(x.get("sets", [])) == sets), key=lambda x: int(x.get("seed", 1)))
            vals = []
            for x in picked:
                m = x.get("laser_frame") if laser else x.get("final")
                if m:
                    vals.append(f"{m['trans_m']:.4f} / {m['rot_deg']:.2f} (seed {x.get('seed', 1)}) [{x['run']}]")
                    used.add(x["run"])
            cells.append(", ".join(vals))
        label = NAMES[log] + (", laser's pose" if laser else "")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join([r for i, r in enumerate(runs, 1) if i in used] + [""] + out)


def localize_table(doc):
    """Localization on a saved map: simulated worlds against the truth, real logs against the mapping run."""
    r = doc["results"]
    f = lambda v, p=3: "–" if v is None else format(v, f".{p}f")
    out = ["| run | wall s (CPU s) | x real time: wall (CPU) | result |", "|---|---|---|---|"]
    for k, v in r.items():
        if not k.startswith("real_"):
            continue
        ac = v["after_convergence"] or {}
        c = v["convergence"] or {}
        out.append(f"| {k[5:]}: drifted odometry (carmen_drift seed 1), no start pose, on its own carmen.ini map | "
                   f"{v['wall_s']:.1f} ({f(v['cpu_s'], 1)}) | {v['x_real_time_wall']:.0f} ({f(v['x_real_time_cpu'], 0)}) | "
                   f"converged after {f(c.get('time_s'), 1)} s / {f(c.get('distance_m'), 2)} m, lost {v['lost']} times; "
                   f"after convergence vs the mapping run: mean {f(ac.get('mean_m'))} m, median {f(ac.get('median_m'))} m, "
                   f"p95 {f(ac.get('p95_m'))} m, {f(100 * ac['within_5cm'] if ac else None, 0)} % within 5 cm |")
        if "relations" in v:
            rl = v["relations"]
            out.append(f"| {k[5:]}: Kuemmerle's relations (local accuracy), mapping run / localization | – | – | "
                       f"translation mean {rl['mapping']['translation_m']['mean']:.4f} / "
                       f"{rl['localization']['translation_m']['mean']:.4f} m, rotation "
                       f"{rl['mapping']['rotation_deg']['mean']:.3f} / {rl['localization']['rotation_deg']['mean']:.3f} deg |")
        if "mrpt" in v:
            m = v["mrpt"]
            mc = m["after_convergence"] or {}
            mode = m.get("mode", "global")
            start = "from the mapping run's first pose" if mode == "tracking" else "no start pose"
            out.append(f"| {k[5:]}: MRPT pf-localization, same map and log, {start} | {m['wall_s']:.1f} ({f(m['cpu_s'], 1)}) | "
                       f"{m['data_s'] / m['wall_s']:.0f} ({f(m['data_s'] / m['cpu_s'] if m['cpu_s'] else None, 0)}) | "
                       f"converged {m['converged']} (step {m['convergence_step']}); mean particle distance to the mapping run after: "
                       f"{f(mc.get('mean_m'))} m, median {f(mc.get('median_m'))} m |")
            if "ours_tracking" in m:
                o = m["ours_tracking"]
                oc = o["vs_mapping_run"] or {}
                out.append(f"| {k[5:]}: ours from the same pose | {o['wall_s']:.1f} ({f(o['cpu_s'], 1)}) | "
                           f"{m['data_s'] / o['wall_s']:.0f} ({f(m['data_s'] / o['cpu_s'] if o['cpu_s'] else None, 0)}) | "
                           f"mean {f(oc.get('mean_m'))} m, median {f(oc.get('median_m'))} m vs the mapping run; "
                           f"MRPT's CPU / ours: {f(m.get('cpu_over_ours_tracking'), 1)} |")
    names = {"global": "hallway world, another path, no start pose", "tracking": "hallway world, from the true start",
             "kidnap": "hallway world, robot carried 14.5 m (localize.recovery=true)",
             "symmetric": "symmetric world (alike after a half turn)"}
    for k, label in names.items():
        if k not in r:
            continue
        v = r[k]
        if k == "global":
            a = v["after_convergence_online"] or {}
            res = (f"converged after {f(v['convergence'].get('distance_m'), 2)} m; then mean {f(a.get('mean_m'))} m, "
                   f"max {f(a.get('max_m'))} m against the truth")
        elif k == "tracking":
            res = f"mean {f(v['trajectory_all']['mean_m'])} m, max {f(v['trajectory_all']['max_m'])} m against the truth"
        elif k == "kidnap":
            a = v["after_recovery_online"] or {}
            res = f"found again {f(v['recovery_m'], 2)} m after the jump; then mean {f(a.get('mean_m'))} m"
        else:
            res = f"warned ambiguous: {v['ambiguity_warned']}; truth {f(v['truth_to_nearest_place_m'])} m from the nearest place"
        out.append(f"| {label} | {v['wall_s']:.1f} (–) | {v['x_real_time_wall']:.0f} (–) | {res} |")
    return "\n".join(out) + "\n\n" + provenance(doc["meta"]) + "."


TABLES = {"slam": ("slam.json", slam_table), "texture": ("texture.json", texture_table),
          "carmen": ("carmen.json", carmen_table), "bags": ("carmen.json", bags_table),
          "localize": ("localize.json", localize_table)}


def generate(text):
    for name, (file, make) in TABLES.items():
        path = os.path.join(DOCS, file)
        pattern = re.compile(r"(<!-- bench:%s -->\n).*?(<!-- /bench:%s -->)" % (name, name), re.S)
        if not pattern.search(text):
            sys.exit(f"make_readme_tables: README.md has no <!-- bench:{name} --> ... <!-- /bench:{name} --> block")
        if not os.path.exists(path):
            body = f"No results yet: run the benchmark (it writes docs/bench/{file}).\n"
        else:
            body = (f"<!-- generated by tools/make_readme_tables.py from docs/bench/{file}; edit that file's "
                    f"benchmark, not this table -->\n" + make(json.load(open(path))) + "\n")
        text = pattern.sub(lambda m: m.group(1) + body + m.group(2), text)
    return text


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    text = open(README).read()
    new = generate(text)
    if a.check:
        if new != text:
            sys.exit("make_readme_tables: README.md's benchmark tables differ from docs/bench/*.json; "
                     "run tools/make_readme_tables.py")
        print("make_readme_tables: README.md is current")
        return
    if new != text:
        open(README + ".tmp", "w").write(new)
        os.replace(README + ".tmp", README)
    print("make_readme_tables: README.md " + ("updated" if new != text else "already current"))


if __name__ == "__main__":
    main()
