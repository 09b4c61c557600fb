#!/usr/bin/python3
"""Compare a simulated stereo frame with real captures (docs/SIMULATOR.md, "Simulated vs real").

Statistics, computed the same way on every organized depth image (optical frame, metres):
  valid        fraction of pixels with a measurement
  table        the dominant plane (RANSAC): its distance and the viewing angle, and the
               residual noise of its points, robust sd (1.4826 MAD) per depth bin, with
               K = sd / z^2 (the simulator's model: K = sigma_d / (f b))
  isolated     fraction of measured pixels more than 5 cm from all 8 neighbours (speckle)
  flying       fraction of measured pixels lying between two neighbours that differ by
               more than 4 cm, more than 1 cm from both (mixed pixels)
  holes        fraction of unmeasured pixels inside the table's image region
  shadow       valid fraction in the 10 pixels left vs right of the object (points 2–30 cm
               off the table): the stereo occlusion shadow lies on the left

Usage: sim_vs_real.py SIM_FRAME.bin [DATA_DIR]
SIM_FRAME.bin is written by examples/sim_render_frame (header line "w h fx fy cx cy", then
float32 depth per pixel, NaN where unmeasured). Prints a Markdown table.

       sim_vs_real.py realsense [tune|check|all] [DATA_DIR]
The RealSense captures of DATA_DIR/captures/realsense_tabletop against the simulator with the
active-stereo noise preset, capture by capture: each is simulated with a camera like its own
(grasp.sim.camera_like, the realsense_d435 preset's baseline) and the YCB scan of its object
(data/meshes/ycb) at ROTATIONS turns, and both are measured alike — the table statistics
above and, for the object (the authors' segmentation object_points.xyz in the real frame, the
object label in the simulated one): measured pixels, holes inside its silhouette (pixels
unmeasured inside the morphological closing of its measured pixels) and the unmeasured
fraction of the 4-pixel bands left of, right of and below it. "tune" is the five captures the
active preset's values were chosen on, "check" the five held out. Needs the built Python
module (PYTHONPATH=build/python).
"""
import json
import os
import struct
import sys

import numpy as np


def lzf_decompress(data, out_len):
    out = bytearray(out_len)
    i = o = 0
    n = len(data)
    while i < n:
        ctrl = data[i]
        i += 1
        if ctrl < 32:
            ln = ctrl + 1
            out[o:o + ln] = data[i:i + ln]
            i += ln
            o += ln
        else:
            ln = ctrl >> 5
            ref = o - ((ctrl & 0x1F) << 8) - 1
            if ln == 7:
                ln += data[i]
                i += 1
            ref -= data[i]
            i += 1
            ln += 2
            for k in range(ln):  # may overlap
                out[o + k] = out[ref + k]
            o += ln
    return bytes(out)


def read_pcd_xyz(path):
    with open(path, 'rb') as f:
        header = {}
        while True:
            line = f.readline().decode('ascii').strip()
            if line.startswith('#') or not line:
                continue
            key, *vals = line.split()
            header[key] = vals
            if key == 'DATA':
                break
        body = f.read()
    w, h = int(header['WIDTH'][0]), int(header['HEIGHT'][0])
    fields = header['FIELDS']
    sizes = [int(s) for s in header['SIZE']]
    n = w * h
    kind = header['DATA'][0]
    if kind == 'binary_compressed':
        csize, usize = struct.unpack('<II', body[:8])
        raw = lzf_decompress(body[8:8 + csize], usize)
        cols, off = {}, 0
        for name, size in zip(fields, sizes):  # field-major (SoA)
            cols[name] = raw[off:off + n * size]
            off += n * size
        get = lambda k: np.frombuffer(cols[k], dtype=np.float32)
    elif kind == 'binary':
        rec = np.frombuffer(body[:n * sum(sizes)], dtype=np.uint8).reshape(n, sum(sizes))
        offs = np.cumsum([0] + sizes)
        get = lambda k: rec[:, offs[fields.index(k)]:offs[fields.index(k)] + 4].copy().view(np.float32)[:, 0]
    else:
        raise SystemExit('unsupported PCD data ' + kind)
    xyz = np.stack([get('x'), get('y'), get('z')], axis=1).reshape(h, w, 3)
    return xyz


def xyz_from_depth(depth, fx, fy, cx, cy):
    h, w = depth.shape
    u, v = np.meshgrid(np.arange(w), np.arange(h))
    return np.stack([(u - cx) / fx * depth, (v - cy) / fy * depth, depth], axis=2)


def read_png16(path):
    from PIL import Image  # Debian python3-pil
    return np.array(Image.open(path), dtype=np.float64)


def ransac_plane(pts, iters=400, tol=0.01, seed=1):
    rng = np.random.default_rng(seed)
    best, best_n = None, -1
    for _ in range(iters):
        s = pts[rng.choice(len(pts), 3, replace=False)]
        n = np.cross(s[1] - s[0], s[2] - s[0])
        if np.linalg.norm(n) < 1e-9:
            continue
        n /= np.linalg.norm(n)
        d = -n @ s[0]
        cnt = np.count_nonzero(np.abs(pts @ n + d) < tol)
        if cnt > best_n:
            best, best_n = (n, d), cnt
    n, d = best
    inl = pts[np.abs(pts @ n + d) < tol]
    c = inl.mean(axis=0)
    n = np.linalg.svd(inl - c, full_matrices=False)[2][2]  # least-squares refit
    return n, -n @ c


def stats(name, xyz):
    h, w, _ = xyz.shape
    z = xyz[:, :, 2]
    valid = np.isfinite(z) & (z > 0)
    pts = xyz[valid]
    n, d = ransac_plane(pts[pts[:, 2] < 2.0])
    if d < 0:
        n, d = -n, -d
    res = xyz @ n + d
    table = valid & (np.abs(res) < 0.02)
    out = {'name': name, 'valid': valid.mean()}
    out['plane_dist'] = abs(d)
    out['view_angle'] = np.degrees(np.arccos(abs(n[2])))  # optical axis vs plane normal
    # Noise of the table points vs depth: robust sd of the residual per 10 cm depth bin.
    zt, rt = z[table], res[table]
    ks = []
    rows = []
    for lo in np.arange(0.4, 2.0, 0.1):
        sel = (zt >= lo) & (zt < lo + 0.1)
        if sel.sum() < 2000:
            continue
        r = rt[sel] - np.median(rt[sel])
        sd = 1.4826 * np.median(np.abs(r))
        # Residual is along the normal; convert to along the ray: divide by |cos| of ray vs normal.
        p = xyz[table][sel]
        cosang = np.abs(p @ n) / np.linalg.norm(p, axis=1)
        sd_ray = sd / np.median(cosang)
        zm = np.median(zt[sel])
        rows.append((zm, sd_ray))
        ks.append(sd_ray / zm ** 2)
    out['noise_rows'] = rows
    out['K'] = float(np.median(ks)) if ks else float('nan')
    # Isolated and flying pixels.
    zz = np.where(valid, z, np.nan)
    pad = np.pad(zz, 1, constant_values=np.nan)
    neigh = np.stack([pad[1 + dv:h + 1 + dv, 1 + du:w + 1 + du]
                      for dv in (-1, 0, 1) for du in (-1, 0, 1) if (du, dv) != (0, 0)])
    with np.errstate(invalid='ignore'):
        diff = np.abs(neigh - zz[None])
        isolated = valid & np.all(~(diff <= 0.05), axis=0) & np.any(np.isfinite(neigh), axis=0)
        fly = np.zeros_like(valid)
        for a, b in ((3, 4), (1, 6)):  # left/right, up/down
            za, zb = neigh[a], neigh[b]
            jump = np.abs(za - zb) > 0.04
            between = (zz > np.minimum(za, zb) + 0.01) & (zz < np.maximum(za, zb) - 0.01)
            fly |= valid & jump & between
    out['isolated'] = isolated.sum() / valid.sum()
    out['flying'] = fly.sum() / valid.sum()
    # Holes inside the table's image region: unmeasured pixels whose neighbours (within 2 px)
    # are mostly table points.
    tb = table.astype(float)
    k = 5
    box = sum(np.pad(tb, k // 2)[dv:dv + h, du:du + w] for dv in range(k) for du in range(k)) / k ** 2
    region = box > 0.5
    out['holes'] = float((~valid & region).sum() / region.sum())
    # The occlusion shadow: per image row through the object, the valid fraction of the 10
    # pixels left of its leftmost and right of its rightmost point.
    obj = valid & (np.abs(res) > 0.02) & (np.abs(res) < 0.3) & (z < 1.5)
    left, right = [], []
    for r in np.where(obj.sum(axis=1) > 10)[0]:
        cols = np.where(obj[r])[0]
        c0, c1 = cols.min(), cols.max()
        if c1 - c0 > 200 or c0 < 12 or c1 + 13 > w:
            continue
        left.append(valid[r, c0 - 12:c0 - 2].mean())
        right.append(valid[r, c1 + 3:c1 + 13].mean())
    out['shadow'] = (float(np.mean(left)), float(np.mean(right))) if left else (float('nan'), float('nan'))
    return out


# Capture → the YCB scan of its object (None: no scan of it; table statistics only).
REALSENSE_MESHES = {
    'blue_mug': '025_mug', 'red_mug': '025_mug', 'white_mug': '025_mug',
    'cheezit': '003_cracker_box', 'sugar': '004_sugar_box', 'mustard': '006_mustard_bottle',
    'green_bowl': '024_bowl', 'white_bowl': '024_bowl',
    'cylinder': '005_tomato_soup_can',  # a can of about its diameter (7.6 cm measured, 6.7 cm)
    'pepper': None,
}
REALSENSE_TUNE = ['blue_mug', 'cheezit', 'green_bowl', 'mustard', 'pepper']
REALSENSE_CHECK = ['red_mug', 'sugar', 'white_bowl', 'white_mug', 'cylinder']
ROTATIONS = 4


def object_stats(valid, obj):
    """Measured pixels of the object mask `obj`, holes inside its closing, unmeasured fraction of
    the 4-pixel bands left, right and below it (per row / column of the closed silhouette)."""
    from scipy import ndimage as ndi
    closed = ndi.binary_fill_holes(ndi.binary_closing(obj, iterations=3))
    out = {'pixels': int((obj & valid).sum()), 'object_holes': float((closed & ~valid).sum() / max(1, closed.sum()))}
    h, w = valid.shape
    bands = {'left': [], 'right': [], 'below': []}
    for r in np.where(closed.any(axis=1))[0]:
        cols = np.where(closed[r])[0]
        if cols[0] >= 5:
            bands['left'].append(valid[r, cols[0] - 4:cols[0]])
        if cols[-1] + 5 <= w:
            bands['right'].append(valid[r, cols[-1] + 1:cols[-1] + 5])
    for c in np.where(closed.any(axis=0))[0]:
        rows = np.where(closed[:, c])[0]
        if rows[-1] + 5 <= h:
            bands['below'].append(valid[rows[-1] + 1:rows[-1] + 5, c])
    for k, v in bands.items():
        out['band_' + k] = float(1 - np.concatenate(v).mean()) if v else float('nan')
    return out


def realsense_real(cap):
    from PIL import Image
    intr = json.load(open(os.path.join(cap, 'intrinsics.json')))
    d = read_png16(os.path.join(cap, 'depth.png')) * intr['depth_unit_m']
    d[d == 0] = np.nan
    out = stats('real', xyz_from_depth(d, intr['fx'], intr['fy'], intr['cx'], intr['cy']))
    p = np.loadtxt(os.path.join(cap, 'object_points.xyz'))
    u = np.round(p[:, 0] / p[:, 2] * intr['fx'] + intr['cx']).astype(int)
    v = np.round(p[:, 1] / p[:, 2] * intr['fy'] + intr['cy']).astype(int)
    obj = np.zeros(d.shape, bool)
    obj[v, u] = True
    out.update(object_stats(np.isfinite(d), obj))
    return out


def realsense_sim(cap, mesh, noise, seed=1):
    import grasp
    import grasp.sim as sim
    with grasp.Camera.open('camera_files', {'path': cap}) as c:
        frame = c.capture()
    camera = sim.camera_like(frame, base=sim.camera_preset('realsense_d435'))
    scene = sim.Scene()
    scene.camera = camera
    obj = sim.load_mesh(mesh, name=os.path.basename(os.path.dirname(mesh))) if mesh else None
    runs = []
    for k in range(ROTATIONS if mesh else 1):
        if obj is not None:
            scene.set_object(obj, 0.6, 0.0, 2 * np.pi * k / ROTATIONS)
        else:
            scene.clear_object()
        r = sim.render(scene, noise, seed + k)
        depth = r.depth.astype(np.float64)
        out = stats('sim', xyz_from_depth(depth, camera.fx, camera.fy, camera.cx, camera.cy))
        if obj is not None:
            out.update(object_stats(np.isfinite(depth), r.label == sim.LABEL_OBJECT))
        runs.append(out)
    keys = [k for k in runs[0] if isinstance(runs[0][k], float) or isinstance(runs[0][k], int)]
    return {k: float(np.mean([r[k] for r in runs])) for k in keys}


REALSENSE_COLUMNS = [('valid', 'valid', 100, '%'), ('K', 'K (1/m)', 1, 'e'), ('pixels', 'object px', 1, 'd'),
                     ('object_holes', 'holes in object', 100, '%'), ('band_left', 'unmeasured left', 100, '%'),
                     ('band_right', 'right', 100, '%'), ('band_below', 'below', 100, '%')]


def realsense_mesh(root, name):
    """The YCB scan of capture `name`'s object, or None."""
    mesh = REALSENSE_MESHES[name]
    if mesh is None:
        return None
    path = os.path.join(root, 'meshes/ycb', mesh, 'google_16k/textured.obj')
    return path if os.path.exists(path) else os.path.join(root, 'meshes/ycb', mesh, 'textured.obj')


def realsense_error(real, simulated, key):
    """|sim − real| of one statistic: relative for K and object pixels, else in percentage points."""
    a, b = real[key], simulated[key]
    return abs(b - a) / a if key in ('K', 'pixels') else 100 * abs(b - a)


def realsense_main(which, root):
    import grasp.sim as sim
    names = {'tune': REALSENSE_TUNE, 'check': REALSENSE_CHECK, 'all': REALSENSE_TUNE + REALSENSE_CHECK}[which]
    presets = ['active_stereo', 'passive_stereo']
    print('| capture | set | ' + ' | '.join(c[1] + ' real / sim' for c in REALSENSE_COLUMNS) + ' |')
    print('|---|---|' + '---|' * len(REALSENSE_COLUMNS))
    errors = {(p, s): {c[0]: [] for c in REALSENSE_COLUMNS} for p in presets for s in ('tune', 'check')}
    for name in names:
        cap = os.path.join(root, 'captures/realsense_tabletop', name)
        mesh_path = realsense_mesh(root, name)
        real = realsense_real(cap)
        group = 'tune' if name in REALSENSE_TUNE else 'check'
        for preset in presets:
            simulated = realsense_sim(cap, mesh_path, sim.noise_preset(preset))
            cells = []
            for key, _, scale, fmt in REALSENSE_COLUMNS:
                if key not in simulated:
                    cells.append('–')
                    continue
                a, b = real[key] * scale, simulated[key] * scale
                errors[preset, group][key].append(realsense_error(real, simulated, key))
                cells.append(f'{a:.2e} / {b:.2e}' if fmt == 'e' else f'{a:.0f} / {b:.0f}' if fmt == 'd' else f'{a:.1f} / {b:.1f}')
            if preset == presets[0]:
                print(f"| {name} | {group} | " + ' | '.join(cells) + ' |')
    print()
    print('Mean |sim − real| (K and object pixels relative, the rest in percentage points):')
    print()
    print('| noise preset | set | ' + ' | '.join(c[1] for c in REALSENSE_COLUMNS) + ' |')
    print('|---|---|' + '---|' * len(REALSENSE_COLUMNS))
    for (preset, group), cols in errors.items():
        if not cols['valid']:
            continue
        cells = [f"{100 * np.mean(v):.0f} %" if k in ('K', 'pixels') else f"{np.mean(v):.1f}" for k, v in cols.items()]
        print(f'| {preset} | {group} | ' + ' | '.join(cells) + ' |')


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    if sys.argv[1] == 'realsense':
        which = sys.argv[2] if len(sys.argv) > 2 else 'all'
        root = sys.argv[3] if len(sys.argv) > 3 else os.path.join(os.path.dirname(__file__), '..', 'data')
        return realsense_main(which, root)
    root = sys.argv[2] if len(sys.argv) > 2 else os.path.join(os.path.dirname(__file__), '..', 'data')
    results = []
    with open(sys.argv[1], 'rb') as f:
        w, h, fx, fy, cx, cy = f.readline().split()
        w, h = int(w), int(h)
        depth = np.frombuffer(f.read(w * h * 4), dtype=np.float32).reshape(h, w).astype(np.float64)
    results.append(stats('simulated (grasp_sim)', xyz_from_depth(depth, float(fx), float(fy), float(cx), float(cy))))
    pcd = os.path.join(root, 'clouds/pcl/table_scene_mug_stereo_textured.pcd')
    if os.path.exists(pcd):
        results.append(stats('real stereo (PCL table_scene_mug)', read_pcd_xyz(pcd).astype(np.float64)))
    cap = os.path.join(root, 'captures/realsense_tabletop/blue_mug')
    if os.path.exists(cap):
        intr = json.load(open(os.path.join(cap, 'intrinsics.json')))
        d = read_png16(os.path.join(cap, 'depth.png')) * intr['depth_unit_m']
        d[d == 0] = np.nan
        results.append(stats('real RealSense (blue_mug)', xyz_from_depth(d, intr['fx'], intr['fy'], intr['cx'], intr['cy'])))
    print('| frame | valid | table dist (m) | view angle (°) | K = σ_z/z² (1/m) | isolated | flying | holes in table | valid left / right of object |')
    print('|---|---|---|---|---|---|---|---|---|')
    for r in results:
        print(f"| {r['name']} | {100 * r['valid']:.1f} % | {r['plane_dist']:.3f} | {r['view_angle']:.1f} | "
              f"{r['K']:.2e} | {100 * r['isolated']:.2f} % | {100 * r['flying']:.2f} % | {100 * r['holes']:.1f} % | "
              f"{100 * r['shadow'][0]:.0f} % / {100 * r['shadow'][1]:.0f} % |")
    print()
    for r in results:
        print(r['name'] + ': table noise along the ray, ' +
              ', '.join(f'z={z:.2f} m: {1000 * s:.2f} mm' for z, s in r['noise_rows']))


if __name__ == '__main__':
    main()
