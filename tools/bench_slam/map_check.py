#!/usr/bin/env python3
"""Compares a SLAM map (map.pgm + map.yaml, frame = odometry frame starting at
the first ground-truth pose) with the simulator's ground_truth/occupancy.png.
Prints JSON: precision = SLAM occupied cells within one cell of a true wall,
recall = observed true wall cells with a SLAM occupied cell within one cell."""
import json, math, sys, zlib
import numpy as np

def read_png_gray(path):
    data = open(path, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', path
    pos, idat, w = 8, b'', 0
    while pos < len(data):
        n = int.from_bytes(data[pos:pos + 4], 'big'); kind = data[pos + 4:pos + 8]; body = data[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h, depth, ctype = int.from_bytes(body[0:4], 'big'), int.from_bytes(body[4:8], 'big'), body[8], body[9]
            assert depth == 8 and ctype == 0, 'need 8-bit grey PNG'
        elif kind == b'IDAT':
            idat += body
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, w + 1)
    out = np.zeros((h, w), np.int32)
    prev = np.zeros(w, np.int32)
    for r in range(h):
        f, line = raw[r, 0], raw[r, 1:].astype(np.int32)
        cur = np.zeros(w, np.int32)
        for c in range(w):
            a = cur[c - 1] if c else 0; b = prev[c]; cc = prev[c - 1] if c else 0
            if f == 0: v = line[c]
            elif f == 1: v = line[c] + a
            elif f == 2: v = line[c] + b
            elif f == 3: v = line[c] + (a + b) // 2
            else:
                p = a + b - cc; pa, pb, pc = abs(p - a), abs(p - b), abs(p - cc)
                v = line[c] + (a if pa <= pb and pa <= pc else (b if pb <= pc else cc))
            cur[c] = v & 255
        out[r] = cur; prev = cur
    return out

def read_pgm(path):
    data = open(path, 'rb').read()
    parts = data.split(maxsplit=4)
    w, h = int(parts[1]), int(parts[2])
    return np.frombuffer(parts[4][:w * h], np.uint8).reshape(h, w).astype(np.int32)

def read_yaml(path):
    y = {}
    for line in open(path):
        if ':' in line and not line.startswith('#'):
            k, v = line.split(':', 1); y[k.strip()] = v.strip()
    origin = [float(x) for x in y['origin'].strip('[]').split(',')]
    return float(y['resolution']), origin[0], origin[1]

def main(slam_dir, gt_dir):
    gt = read_png_gray(gt_dir + '/occupancy.png'); gres, gox, goy = read_yaml(gt_dir + '/occupancy.yaml')
    sm = read_pgm(slam_dir + '/map.pgm'); sres, sox, soy = read_yaml(slam_dir + '/map.yaml')
    first = next(l for l in open(gt_dir + '/lidar.tum') if not l.startswith('#')).split()
    x0, y0 = float(first[1]), float(first[2]); qz, qw = float(first[6]), float(first[7])
    yaw0 = 2 * math.atan2(qz, qw); c, s = math.cos(yaw0), math.sin(yaw0)
    gh, gw = gt.shape; sh, sw = sm.shape
    # Ground-truth wall cells -> SLAM frame -> SLAM pixel.
    rows, cols = np.nonzero(gt < 50)
    wx = gox + (cols + 0.5) * gres; wy = goy + (gh - rows - 0.5) * gres
    dx, dy = wx - x0, wy - y0
    mx, my = c * dx + s * dy, -s * dx + c * dy
    pc = np.floor((mx - sox) / sres).astype(int); pr = sh - 1 - np.floor((my - soy) / sres).astype(int)
    occ = sm == 0; known = sm != 205
    def near(mask, r, cidx):
        hit = np.zeros(len(r), bool)
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                rr, cc = r + a, cidx + b; ok = (rr >= 0) & (rr < sh) & (cc >= 0) & (cc < sw)
                hit[ok] |= mask[rr[ok], cc[ok]]
        return hit
    observed = near(known & ~(sm == 254), pr, pc) | near(occ, pr, pc)
    recall_hits = near(occ, pr, pc)
    recall = float(recall_hits[observed].mean()) if observed.any() else float('nan')
    # SLAM occupied cells -> world -> GT pixel, within one cell of a GT wall?
    r2, c2 = np.nonzero(occ)
    sx_, sy_ = sox + (c2 + 0.5) * sres, soy + (sh - r2 - 0.5) * sres
    wx2, wy2 = x0 + c * sx_ - s * sy_, y0 + s * sx_ + c * sy_
    gc = np.floor((wx2 - gox) / gres).astype(int); gr = gh - 1 - np.floor((wy2 - goy) / gres).astype(int)
    wall = gt < 50
    hit2 = np.zeros(len(gr), bool)
    for a in (-1, 0, 1):
        for b in (-1, 0, 1):
            rr, cc = gr + a, gc + b; ok = (rr >= 0) & (rr < gh) & (cc >= 0) & (cc < gw)
            hit2[ok] |= wall[rr[ok], cc[ok]]
    print(json.dumps({'wall_cells': int(len(rows)), 'observed_wall_cells': int(observed.sum()),
                      'wall_recall_1cell': recall, 'occupied_cells': int(len(r2)),
                      'occupied_precision_1cell': float(hit2.mean()) if len(r2) else float('nan')}))

if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])
