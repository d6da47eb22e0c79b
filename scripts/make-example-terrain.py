#!/usr/bin/env python3
"""Writes the example terrain files of campaigns/specs/data/ (docs/world.md).

- hillside_4326.tif: a synthetic hillside DEM in geographic coordinates
  (EPSG:4326, WGS 84 longitude/latitude), 100 x 100 cells of 3e-5 deg
  longitude by 2e-5 deg latitude (about 2.3 m x 2.2 m) around 46.52 N,
  6.63 E; heights 420 m plus rolling hills. Flown by dem_hillside.json,
  which reprojects it on load.
- yard_scan.bt: an OctoMap binary of a scanned yard at 0.1 m voxels: flat
  ground, a ramp, a 0.4 m platform and a mound, with 3 % of the voxel
  columns missing in small clusters (the holes of a real scan). Flown by
  scanned_yard.json, which fills them.

Plain Python (no numpy); the GeoTIFF goes through gdal_translate (Debian
gdal-bin). Deterministic: the same bytes on every run.
"""
import math
import os
import subprocess
import sys
import tempfile

DATA = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "campaigns", "specs", "data"))

# --- DEM -------------------------------------------------------------------
LON0, LAT0 = 6.6300, 46.5200          # the corridor origin of dem_hillside.json
COLUMNS, ROWS = 100, 100
DLON, DLAT = 3e-5, 2e-5               # cell size [deg]
WEST, NORTH = LON0 - 50 * DLON, LAT0 + 50 * DLAT
M_PER_DEG_LON = 111412.84 * math.cos(math.radians(LAT0))   # approximate, for the shape only
M_PER_DEG_LAT = 111132.95


def dem_height(lon, lat):
    east = (lon - LON0) * M_PER_DEG_LON
    north = (lat - LAT0) * M_PER_DEG_LAT
    return (420.0 + 0.03 * east + 1.2 * math.sin(2 * math.pi * east / 40.0)
            + 0.6 * math.sin(2 * math.pi * north / 25.0 + 1.0)
            + 0.4 * math.sin(2 * math.pi * (east + north) / 17.0))


def write_dem(path):
    with tempfile.TemporaryDirectory() as tmp:
        asc = os.path.join(tmp, "dem.asc")
        with open(asc, "w") as out:
            # Cell size 1 here; gdal_translate -a_ullr sets the real (non-square) cells.
            out.write(f"ncols {COLUMNS}\nnrows {ROWS}\nxllcorner 0\nyllcorner 0\ncellsize 1\n")
            for row in range(ROWS):           # north first
                lat = NORTH - (row + 0.5) * DLAT
                out.write(" ".join(f"{dem_height(WEST + (c + 0.5) * DLON, lat):.3f}" for c in range(COLUMNS)) + "\n")
        subprocess.run(["gdal_translate", "-q", "-ot", "Float32", "-a_srs", "EPSG:4326",
                        "-a_ullr", repr(WEST), repr(NORTH), repr(WEST + COLUMNS * DLON), repr(NORTH - ROWS * DLAT),
                        "-co", "COMPRESS=DEFLATE", "-co", "PREDICTOR=3", "-mo", "AREA_OR_POINT=Area", asc, path],
                       check=True)


# --- OctoMap scan ------------------------------------------------------------
RES = 0.1
X_RANGE = (-2.5, 32.5)
Y_RANGE = (-3.5, 3.5)


def yard_height(x, y):
    z = 0.0
    if 4.0 <= x < 8.0:
        z = 0.1 * (x - 4.0)                     # ramp up to 0.4 m
    elif 8.0 <= x < 10.0:
        z = 0.4
    elif 10.0 <= x < 12.0:
        z = 0.4 - 0.2 * (x - 10.0)              # ramp down
    if 14.0 <= x < 17.0 and abs(y) <= 1.5:
        z = 0.4                                 # platform
    r = math.hypot(x - 23.0, y - 0.5)
    if r < 3.0:
        z = max(z, 0.5 * math.cos(0.5 * math.pi * r / 3.0) ** 2)   # mound
    return z


def lcg(state):
    state = (6364136223846793005 * state + 1442695040888963407) % (1 << 64)
    return state, state >> 33


def write_scan(path):
    ix = range(round(X_RANGE[0] / RES), round(X_RANGE[1] / RES))
    iy = range(round(Y_RANGE[0] / RES), round(Y_RANGE[1] / RES))
    columns = {(i, j) for i in ix for j in iy}
    # Holes: 3 % of the columns in clusters of 1 to 3 x 1 to 3, away from the border.
    holes, state, target = set(), 2026, round(0.03 * len(columns))
    while len(holes) < target:
        state, a = lcg(state)
        state, b = lcg(state)
        state, c = lcg(state)
        i0 = ix.start + 10 + a % (len(ix) - 20)
        j0 = iy.start + 5 + b % (len(iy) - 10)
        w, h = 1 + c % 3, 1 + (c >> 2) % 3
        for i in range(i0, i0 + w):
            for j in range(j0, j0 + h):
                if len(holes) < target:
                    holes.add((i, j))
    voxels = set()
    for (i, j) in columns - holes:
        top = yard_height((i + 0.5) * RES, (j + 0.5) * RES)
        k_top = math.floor(top / RES + 1e-9) - 1      # the voxel whose top face is at `top`
        for k in (k_top, k_top - 1):                  # a two-voxel crust
            voxels.add((i + 32768, j + 32768, k + 32768))
    # OctoMap's binary node stream: depth-first, children 0..7, child index
    # bit 0 = x, bit 1 = y, bit 2 = z of the key at the level's bit.
    nodes = [0]
    out = bytearray()

    def child(key, depth):
        bit = 15 - depth
        return ((key[0] >> bit) & 1) | (((key[1] >> bit) & 1) << 1) | (((key[2] >> bit) & 1) << 2)

    def write(keys, depth):
        groups = [[] for _ in range(8)]
        for key in keys:
            groups[child(key, depth)].append(key)
        codes = 0
        for index, group in enumerate(groups):
            if group:
                nodes[0] += 1
                code = 2 if depth == 15 else 3        # occupied leaf (0, 1) or inner node (1, 1)
                codes |= code << (2 * index)
        out.append(codes & 0xFF)
        out.append(codes >> 8)
        if depth < 15:
            for group in groups:
                if group:
                    write(group, depth + 1)

    write(sorted(voxels), 0)
    header = f"# Octomap OcTree binary file\nid OcTree\nsize {nodes[0] + 1}\nres {RES}\ndata\n"
    with open(path, "wb") as f:
        f.write(header.encode() + bytes(out))
    return len(columns), len(holes)


def main():
    os.makedirs(DATA, exist_ok=True)
    write_dem(os.path.join(DATA, "hillside_4326.tif"))
    total, holes = write_scan(os.path.join(DATA, "yard_scan.bt"))
    print(f"wrote {DATA}/hillside_4326.tif and yard_scan.bt ({holes} of {total} columns missing)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
