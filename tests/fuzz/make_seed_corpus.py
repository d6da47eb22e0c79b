#!/usr/bin/env python3
"""Writes the synthetic seeds of tests/fuzz/corpus/ (deterministic; stdlib only).

    tests/fuzz/make_seed_corpus.py            # rewrites the synthetic seeds

Seeds that come from the tool itself (flight records, manifests, exported
heightmap.png and map.bt) and the copied specs are listed in
tests/fuzz/corpus/README.md with the commands that made them.
"""
import math
import os
import struct
import zlib

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")


def write(target, name, data):
    os.makedirs(os.path.join(ROOT, target), exist_ok=True)
    with open(os.path.join(ROOT, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def heights(n, m):
    return [[10.0 + 2.0 * math.sin(0.7 * i) + 0.5 * j for i in range(n)] for j in range(m)]


# --- DEM: ESRI ASCII grids, an XYZ grid and a GeoTIFF covering [-1, 3] m ---
def ascii_grid(extra="", nodata=None, cells=None):
    rows = heights(8, 8)
    if cells:
        for (i, j), v in cells.items():
            rows[j][i] = v
    header = "ncols 8\nnrows 8\nxllcorner -1\nyllcorner -1\ncellsize 0.5\n" + extra
    if nodata is not None:
        header += "NODATA_value %s\n" % nodata
    return header + "".join(" ".join("%.3f" % v for v in row) + "\n" for row in rows)


write("dem", "grid.asc", ascii_grid())
write("dem", "grid_nodata_outside.asc", ascii_grid(nodata=-9999, cells={(7, 7): -9999}))
write("dem", "grid_nodata_inside.asc", ascii_grid(nodata=-9999, cells={(3, 3): -9999}))
write("dem", "grid_center.asc", ascii_grid().replace("xllcorner", "xllcenter").replace("yllcorner", "yllcenter"))
write("dem", "grid_small.asc", "ncols 2\nnrows 2\nxllcorner -1\nyllcorner -1\ncellsize 4\n1 2\n3 4\n")
write("dem", "grid.xyz", "".join("%g %g %g\n" % (-0.75 + 0.5 * i, 2.75 - 0.5 * j, heights(8, 8)[j][i])
                                  for j in range(8) for i in range(8)))


def geotiff(width, height, values, scale, tiepoint, sample_format=3, bits=32, pack="<f"):
    """A little-endian strip GeoTIFF with ModelPixelScale and ModelTiepoint."""
    pixels = b"".join(struct.pack(pack, v) for v in values)
    entries = []  # (tag, type, count, payload bytes)
    def short(tag, v): entries.append((tag, 3, 1, struct.pack("<HH", v, 0)))
    def long_(tag, v): entries.append((tag, 4, 1, struct.pack("<I", v)))
    def doubles(tag, vs): entries.append((tag, 12, len(vs), struct.pack("<%dd" % len(vs), *vs)))
    short(256, width); short(257, height); short(258, bits); short(259, 1); short(262, 1)
    long_(273, 0)  # strip offset, patched below
    short(277, 1); short(278, height); long_(279, len(pixels)); short(339, sample_format)
    doubles(33550, scale); doubles(33922, tiepoint)
    entries.sort()
    ifd_offset = 8
    ifd_size = 2 + 12 * len(entries) + 4
    extra_offset = ifd_offset + ifd_size
    extra = b""
    body = b""
    for tag, typ, count, payload in entries:
        if len(payload) <= 4:
            value = payload.ljust(4, b"\0")
        else:
            value = struct.pack("<I", extra_offset + len(extra))
            extra += payload
        body += struct.pack("<HHI", tag, typ, count) + value
    pixel_offset = extra_offset + len(extra)
    body = body.replace(struct.pack("<HHI", 273, 4, 1) + struct.pack("<I", 0),
                        struct.pack("<HHI", 273, 4, 1) + struct.pack("<I", pixel_offset))
    return (b"II*\0" + struct.pack("<I", ifd_offset) + struct.pack("<H", len(entries)) + body +
            b"\0\0\0\0" + extra + pixels)


flat = [v for row in heights(8, 8) for v in row]
write("dem", "grid.tif", geotiff(8, 8, flat, (0.5, 0.5, 0.0), (0, 0, 0, -1.0, 3.0, 0.0)))
write("dem", "grid_int16.tif", geotiff(8, 8, [int(v * 10) for v in flat], (0.5, 0.5, 0.0),
                                       (0, 0, 0, -1.0, 3.0, 0.0), sample_format=2, bits=16, pack="<h"))


# --- Heightmap: PNG greyscale, 16- and 8-bit (placed by the harness's world file) ---
def png(width, height, bit_depth, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    fmt = ">%dH" % width if bit_depth == 16 else "%dB" % width
    raw = b"".join(b"\0" + struct.pack(fmt, *row) for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


write("heightmap", "gray16.png", png(8, 8, 16, [[int(1000 + 300 * math.sin(i + j)) for i in range(8)] for j in range(8)]))
write("heightmap", "gray8.png", png(8, 8, 8, [[(16 * i + 8 * j) % 256 for i in range(8)] for j in range(8)]))
write("heightmap", "gray16_flat.png", png(8, 8, 16, [[0] * 8 for _ in range(8)]))


# --- OctoMap .bt: OctoMap's header and node stream (2 bits per child) ---
def bt(nodes, stream, res="0.1"):
    return ("# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
            "id OcTree\nsize %d\nres %s\ndata\n" % (nodes, res)).encode() + stream


def chain(depth, leaf_codes):
    """A single path from the root down `depth` inner nodes (child 0), ending in a node with `leaf_codes`."""
    stream = b""
    for _ in range(depth):
        stream += bytes([0b11, 0])  # child 0 has children
    first = sum(code << (2 * k) for k, code in enumerate(leaf_codes[:4]))
    second = sum(code << (2 * k) for k, code in enumerate(leaf_codes[4:]))
    return 1 + depth + sum(1 for c in leaf_codes if c), stream + bytes([first, second])


def serialize(node):
    """`node`: 8 children, each None, "free", "occupied" or a list (inner). Returns (node count, bytes)."""
    codes = [0 if c is None else 1 if c == "free" else 2 if c == "occupied" else 3 for c in node]
    first = sum(code << (2 * k) for k, code in enumerate(codes[:4]))
    second = sum(code << (2 * k) for k, code in enumerate(codes[4:]))
    count, stream = 1, bytes([first, second])
    for child in node:
        if child is not None:
            if isinstance(child, list):
                sub_count, sub_stream = serialize(child)
                count, stream = count + sub_count, stream + sub_stream
            else:
                count += 1
    return count, stream


def toward_origin(octant, levels, leaves):
    """From root child `octant`, `levels` inner nodes descending toward the origin, then `leaves`."""
    node = leaves
    for _ in range(levels):
        child = [None] * 8
        child[7 - octant] = node
        node = child
    return node


# Root -> 8 octants, each down to depth 13 (voxels of 8 x res = 0.8 m at res 0.1) around the origin.
leaves = ["occupied", "occupied", "occupied", "occupied", "free", None, "free", "occupied"]
root = [toward_origin(k, 11, list(leaves)) for k in range(8)]
count, stream = serialize(root)
write("octomap", "around_origin.bt", bt(count, stream))
count, stream = serialize([toward_origin(k, 11, ["occupied"] * 8) for k in range(8)])
write("octomap", "around_origin_full.bt", bt(count, stream, res="0.2"))

for name, depth, codes in [("occupied_deep.bt", 15, [2] * 8), ("mixed.bt", 15, [1, 2, 0, 2, 1, 0, 2, 2]),
                           ("shallow.bt", 3, [2, 2, 2, 2, 0, 0, 0, 0])]:
    count, stream = chain(depth, codes)
    write("octomap", name, bt(count, stream))
count, stream = chain(15, [2] * 8)
write("octomap", "coarse.bt", bt(count, stream, res="0.5"))

# --- JSON readers: inputs deep and long enough to reach the limits of
# results/json_input.h (limits::kMaxJsonDepth, kMaxEchoBytes). 100,000 levels
# overflowed the stack when a message printed the value; scripts/fuzz.sh
# passes -max_len 262144 so that these seeds are read whole and mutated.
DEEP = 100000
write("spec", "regression_deep_nesting.json", '{"flights": ' + "[" * DEEP + "]" * DEEP + "}\n")
write("spec", "regression_long_string.json", '{"name": "' + "x" * 200000 + '", "flights": 1}\n')
write("record", "regression_deep_nesting.json", '{"variant": "pid", "flight": 0, "result": ' + "[" * DEEP + "]" * DEEP + "}\n")
write("manifest", "regression_deep_nesting.json", '{"variants": ["pid"], "spec": ' + "[" * DEEP + "]" * DEEP + "}\n")

# --- The empty file, once committed at the repository root as the libFuzzer
# artifact crash-da39a3ee5e6b4b0d3255bfef95601890afd80709 (the SHA-1 of no
# bytes): every reader must refuse it with its documented error.
for target, extension in [("spec", "json"), ("record", "json"), ("manifest", "json"), ("dem", "asc"),
                          ("heightmap", "png"), ("octomap", "bt")]:
    write(target, "regression_empty_file." + extension, b"")

