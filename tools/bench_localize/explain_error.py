#!/usr/bin/env python3
"""Where a localization's error to the mapping run comes from.

  python3 tools/bench_localize/explain_error.py --map MAP_DIR --log LOG.clf.gz \\
      --reference MAP_DIR/trajectory.tum --estimate LOC_DIR/trajectory.tum [--from STAMP] [--bin 10]

MAP_DIR holds the mapping run's map.yaml / map.pgm; LOG is the CARMEN log both runs read (its
FLASER scans; the lidar on the body centre, as config/carmen.ini books it). For every scan it
measures how well each trajectory's pose fits the map (the share of the scan's end points within
0.1 m of an occupied cell: the map explains the scan there) and the position error of the
estimate to the reference, split along and across the reference's heading. Prints, per time bin,
the error and both fits; then the error by the reference's own fit (a reference that does not fit
its own map is no reference there) and by speed (an along-track error that grows with speed is a
timing offset between the two). Needs numpy.
"""
import argparse, gzip, math
import numpy as np


def read_tum(path):
    out = {}
    for line in open(path):
        if line.startswith("#") or not line.strip():
            continue
        t, x, y, _z, _qx, _qy, qz, qw = map(float, line.split()[:8])
        out[round(t, 3)] = (x, y, 2 * math.atan2(qz, qw))
    return out


def distance_field(map_dir, cap=0.6):
    """Distance (m, capped) from each cell to the nearest occupied one (p > 0.65), by chamfer passes."""
    res, ox, oy = 0.05, 0.0, 0.0
    for line in open(map_dir + "/map.yaml"):
        if line.startswith("resolution:"):
            res = float(line.split(":")[1])
        if line.startswith("origin:"):
            ox, oy = [float(v) for v in line.split("[")[1].split(",")[:2]]
    raw = open(map_dir + "/map.pgm", "rb").read()
    parts = raw.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    img = np.frombuffer(parts[4][-w * h:], dtype=np.uint8).reshape(h, w)[::-1]  # row 0 at the origin's y
    d = np.where((255 - img.astype(float)) / 255 > 0.65, 0.0, 1e3)
    for _ in range(int(cap / res) + 1):
        for dy, dx, c in ((0, 1, 1), (0, -1, 1), (1, 0, 1), (-1, 0, 1), (1, 1, 1.414), (1, -1, 1.414),
                          (-1, 1, 1.414), (-1, -1, 1.414)):
            s = np.full_like(d, 1e3)
            s[max(-dy, 0):h + min(-dy, 0), max(-dx, 0):w + min(-dx, 0)] = \
                d[max(dy, 0):h + min(dy, 0), max(dx, 0):w + min(dx, 0)] + c
            d = np.minimum(d, s)
    return np.minimum(d * res, cap), res, ox, oy


def scans(log):
    opener = gzip.open if log.endswith(".gz") else open
    for line in opener(log, "rt"):
        if line.startswith("FLASER"):
            f = line.split()
            n = int(f[1])
            yield round(float(f[2 + n + 6]), 3), np.array(list(map(float, f[2:2 + n])))


def fit(field, pose, ranges):
    d, res, ox, oy = field
    n = len(ranges)
    a = -math.pi / 2 + np.arange(n) * math.pi / (n - 1)
    ok = (ranges > 0.1) & (ranges < 20)
    x, y, th = pose
    px, py = x + ranges[ok] * np.cos(th + a[ok]), y + ranges[ok] * np.sin(th + a[ok])
    i, j = ((px - ox) / res).astype(int), ((py - oy) / res).astype(int)
    inside = (i >= 0) & (j >= 0) & (i < d.shape[1]) & (j < d.shape[0])
    dd = np.full(len(px), 1.0)
    dd[inside] = d[j[inside], i[inside]]
    return float((dd <= 0.1).mean()) if len(dd) else 0.0


def summary(rows):
    e = sorted(r["err"] for r in rows)
    if not e:
        return "n 0"
    return (f"n {len(e):5d}  mean {sum(e) / len(e):.4f}  median {e[len(e) // 2]:.4f}  p95 {e[int(0.95 * len(e))]:.4f}  "
            f"along {sum(r['along'] for r in rows) / len(rows):+.4f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--map", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--reference", required=True)
    ap.add_argument("--estimate", required=True)
    ap.add_argument("--from", dest="t_from", type=float, default=-1e18, help="first stamp compared (convergence)")
    ap.add_argument("--bin", type=float, default=10.0, help="time bin (s)")
    a = ap.parse_args()
    field = distance_field(a.map)
    ref, est = read_tum(a.reference), read_tum(a.estimate)
    stamps = sorted(ref)
    speed = {}
    for k in range(2, len(stamps) - 2):
        t0, t1 = stamps[k - 2], stamps[k + 2]
        if 0 < t1 - t0 < 2:
            speed[stamps[k]] = math.hypot(ref[t1][0] - ref[t0][0], ref[t1][1] - ref[t0][1]) / (t1 - t0)
    rows = []
    for t, ranges in scans(a.log):
        if t < a.t_from or t not in ref or t not in est:
            continue
        r, e = ref[t], est[t]
        dx, dy = e[0] - r[0], e[1] - r[1]
        c, s = math.cos(r[2]), math.sin(r[2])
        rows.append({"t": t, "err": math.hypot(dx, dy), "along": c * dx + s * dy, "across": -s * dx + c * dy,
                     "ref_fit": fit(field, r, ranges), "est_fit": fit(field, e, ranges), "v": speed.get(t)})
    if not rows:
        raise SystemExit("explain_error: no scan has a pose in both trajectories")
    t0 = rows[0]["t"]
    print(f"{'t (s)':>7} {'n':>4} {'error m':>8} {'along':>7} {'across':>7} {'ref fit':>7} {'est fit':>7}")
    bins = {}
    for r in rows:
        bins.setdefault(int((r["t"] - t0) // a.bin), []).append(r)
    for k in sorted(bins):
        b = bins[k]
        m = lambda key: sum(r[key] for r in b) / len(b)
        print(f"{k * a.bin:7.0f} {len(b):4d} {m('err'):8.3f} {m('along'):+7.3f} {m('across'):+7.3f} "
              f"{m('ref_fit'):7.3f} {m('est_fit'):7.3f}")
    print("\nall scans                    ", summary(rows))
    for lo, hi in ((0.9, 1.01), (0.8, 0.9), (0.5, 0.8), (0.0, 0.5)):
        sel = [r for r in rows if lo <= r["ref_fit"] < hi]
        print(f"reference fits {lo:.1f}-{min(hi, 1):.1f} ({100 * len(sel) / len(rows):3.0f} %)", summary(sel))
    for lo, hi in ((0, 0.1), (0.1, 0.3), (0.3, 0.5), (0.5, 9)):
        sel = [r for r in rows if r["v"] is not None and lo <= r["v"] < hi]
        print(f"speed {lo:.1f}-{hi:.1f} m/s ({100 * len(sel) / len(rows):3.0f} %)      ", summary(sel))


if __name__ == "__main__":
    main()
