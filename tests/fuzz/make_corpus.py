#!/usr/bin/env python3
"""Writes the seed corpora of tests/fuzz/corpus/<target>/ (small valid inputs of every format
and layout the readers accept; the regression inputs of found bugs are kept beside them as
files named regress-*, which this script does not touch). Run from anywhere:
    python3 tests/fuzz/make_corpus.py"""
import json, os, struct

HERE = os.path.dirname(os.path.abspath(__file__))


def put(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def lzf_literal(raw):
    """An LZF stream of literal runs only, and one with a back reference when it repeats."""
    out = bytearray()
    for i in range(0, len(raw), 32):
        chunk = raw[i:i + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def lzf_repeat(byte, n):
    """`n` (>= 4) copies of one byte: a literal, then back references at distance 1."""
    out = bytearray([0, byte])
    left = n - 1
    while left >= 3:
        ln = min(left, 264)
        if ln - 2 < 7:
            out += bytes([(ln - 2) << 5, 0])
        else:
            out += bytes([7 << 5, ln - 2 - 7, 0])
        left -= ln
    for _ in range(left):
        out += bytes([0, byte])
    return bytes(out)


PTS = [(0.5, -1.25, 2.0), (1e-3, 3.5, -0.75), (10.0, 20.0, 1.5), (-4.0, 0.0, 0.25)]


def pcd_header(fields, sizes, types, counts, width, height, data, points=None):
    h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
    h += "FIELDS " + " ".join(fields) + "\nSIZE " + " ".join(map(str, sizes)) + "\n"
    h += "TYPE " + " ".join(types) + "\n"
    if counts is not None:
        h += "COUNT " + " ".join(map(str, counts)) + "\n"
    h += "WIDTH %d\nHEIGHT %d\nVIEWPOINT 0 0 0 1 0 0 0\n" % (width, height)
    h += "POINTS %d\n" % (width * height if points is None else points)
    return h + "DATA " + data + "\n"


def pcds():
    n = len(PTS)
    xyz = pcd_header("x y z".split(), [4] * 3, "F F F".split(), [1] * 3, n, 1, "ascii")
    put("pcd", "ascii_xyz.pcd", xyz + "".join("%g %g %g\n" % p for p in PTS))
    # extra fields of other types and counts, an organised cloud, a NaN point
    rows = ["%g %g %g 7 1 2 3 0.5\n" % p for p in PTS]
    rows[1] = "nan nan nan 0 0 0 0 0\n"
    put("pcd", "ascii_fields.pcd",
        pcd_header("x y z rgb normal curv".split(), [4, 4, 4, 4, 4, 8], "F F F U F F".split(),
                   [1, 1, 1, 1, 3, 1], 2, 2, "ascii") + "".join(rows))
    put("pcd", "ascii_crlf.pcd", (xyz + "".join("%g %g %g\n" % p for p in PTS)).replace("\n", "\r\n"))
    binary = b"".join(struct.pack("<fff", *p) for p in PTS)
    put("pcd", "binary_xyz.pcd", pcd_header("x y z".split(), [4] * 3, "F F F".split(), None, n, 1, "binary").encode() + binary)
    # x as double, y int16, z uint8, then a padding field
    mixed = b"".join(struct.pack("<dhBi", p[0], int(p[1] * 10), int(abs(p[2])), -1) for p in PTS)
    put("pcd", "binary_mixed.pcd",
        pcd_header("x y z _".split(), [8, 2, 1, 4], "F I U I".split(), [1, 1, 1, 1], n, 1, "binary").encode() + mixed)
    cols = b"".join(struct.pack("<%df" % n, *[p[k] for p in PTS]) for k in range(3))
    for name, stream in (("binary_compressed.pcd", lzf_literal(cols)),):
        put("pcd", name, pcd_header("x y z".split(), [4] * 3, "F F F".split(), [1] * 3, n, 1,
                                    "binary_compressed").encode() + struct.pack("<II", len(stream), len(cols)) + stream)
    # 64 points at the origin: a stream of back references
    zeros = bytes(64 * 12)
    stream = lzf_repeat(0, len(zeros))
    put("pcd", "binary_compressed_repeat.pcd",
        pcd_header("x y z".split(), [4] * 3, "F F F".split(), None, 64, 1, "binary_compressed").encode()
        + struct.pack("<II", len(stream), len(zeros)) + stream)
    put("pcd", "empty_cloud.pcd", pcd_header("x y z".split(), [4] * 3, "F F F".split(), None, 0, 1, "binary"))


def plys():
    n = len(PTS)
    head = "ply\nformat %s 1.0\ncomment fuzz seed\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
    put("ply", "ascii.ply", (head % ("ascii", n)) + "end_header\n" + "".join("%g %g %g\n" % p for p in PTS))
    put("ply", "binary.ply", (head % ("binary_little_endian", n) + "end_header\n").encode()
        + b"".join(struct.pack("<fff", *p) for p in PTS))
    # a face element with a list before the vertices, doubles and extra properties
    h = ("ply\nformat binary_little_endian 1.0\nobj_info x\nelement face 2\nproperty list uchar int vertex_indices\n"
         "element vertex %d\nproperty double x\nproperty uchar red\nproperty double y\nproperty double z\n"
         "property list ushort float extra\nend_header\n" % n)
    body = struct.pack("<B3i", 3, 0, 1, 2) + struct.pack("<B4i", 4, 0, 1, 2, 3)
    for p in PTS:
        body += struct.pack("<dBdd", p[0], 200, p[1], p[2]) + struct.pack("<H2f", 2, 1.0, 2.0)
    put("ply", "binary_faces.ply", h.encode() + body)
    h = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty int8 x\nproperty int16 y\nproperty uint32 z\n"
         "property list uint8 uint8 l\nelement edge 1\nproperty int a\nend_header\n" % n)
    put("ply", "ascii_ints.ply", h + "".join("%d %d %d 2 5 6\n" % (int(p[0]), int(p[1]), int(abs(p[2]))) for p in PTS) + "1\n")


def lzfs():
    raw = bytes(range(64)) * 3
    put("lzf", "roundtrip_text", b"\x01" + b"the quick brown fox jumps over the lazy dog " * 4)
    put("lzf", "decompress_literal", b"\x00" + struct.pack("<I", len(raw)) + lzf_literal(raw))
    put("lzf", "decompress_repeat", b"\x00" + struct.pack("<I", 600) + lzf_repeat(7, 600))
    put("lzf", "roundtrip_zeros", b"\x01" + bytes(300))


def trajectories():
    rows = ["t,x,y,z,vx,vy,vz,ax,ay,az"]
    for i in range(4):
        t = 0.05 * i
        rows.append(",".join("%.6f" % v for v in (t, t, 2 * t, 1.5, 1, 2, 0, 0, 0, -0.5)))
    put("trajectory_csv", "four_rows.csv", "\n".join(rows) + "\n")
    put("trajectory_csv", "header_only.csv", rows[0] + "\n")
    put("trajectory_csv", "special.csv", rows[0] + "\n0,nan,inf,-inf,1e308,-0,0,0,0,0\n\n1.5,1,2,3,4,5,6,7,8,9")


def depth_images():
    for name, (w, h, pad, fx, depths) in {
            "packed_4x3": (4, 3, 2, 100.0, [1.0, 2.0, 0.0, float("nan")] * 3),
            "strided_2x2": (2, 2, 4, 50.0, [1.5, 0.0, 9.0, 9.0, 2.5, -1.0]),
            "zero_focal": (3, 1, 2, 0.0, [1.0, 1.0, 1.0]),
            "narrow_stride": (3, 2, 1, 80.0, [1.0] * 5)}.items():
        data = bytes([w, h, pad]) + struct.pack("<5d", fx, fx, w / 2, h / 2, 10.0)
        data += struct.pack("<3d", 1.0, -2.0, 1.5) + struct.pack("<4f", 1.0, 0.0, 0.0, 0.0)
        data += struct.pack("<%df" % len(depths), *depths)
        put("depth_image", name, data)


def configs():
    good = open(os.path.join(HERE, "..", "cli", "good.yaml")).read()
    put("config", "good.yaml", good)
    put("config", "good_with_sets", good + "\0map.params.d_map=0.25\0planner.poi_radius=d_opt\0vehicle.max_vel=[1, 2]")
    put("config", "flow.yaml",
        "{map: {plugin: test_map}, searcher: {plugin: test_line}, optimizer: {plugin: test_pass},"
        " planner: {preferred_z: 1.5, poi_radius: 0.5, z_min: -1, z_max: 3}, fly: {start_yaw: goal}}")
    put("config", "anchors.yaml",
        "base: &b {plugin: test_map, params: {d_map: 0.5}}\n"
        "map: *b\nsearcher: {plugin: test_line}\noptimizer: {plugin: test_pass}\n")
    put("config", "sets_only", "\0map.plugin=test_map\0searcher.plugin=test_line\0optimizer.plugin=test_pass")


def benches():
    configs = [{"label": "a", "path": "a.yaml", "overrides": ["map.params.d_map=0.5"],
                "yaml": "map:\n  plugin: test_map\n  params:\n    d_map: 0.5\n"},
               {"label": "b", "path": "b.yaml", "overrides": [], "yaml": "map:\n  plugin: test_map\n"}]
    def manifest(shards, trials=3):
        return {"format": 1, "tool": "poiplan 0.1.0", "name": "fuzz", "trials": trials,
                "variation": "scene", "shards": [{"index": i, "count": c} for i, c in shards],
                "sweep_keys": ["map.params.d_map"], "jobs": 1, "wall_s": 1.5, "started": "2026-01-01T00:00:00",
                "host": "h", "cpu": "c", "rows": 0, "configs": configs}
    def row(trial, c, status="success", loops=2):
        return {"config": configs[c]["label"], "config_index": c, "trial": trial, "scene": "forest",
                "scene_seed": 7, "query_seed": 8, "start": [0, 0, 1], "goal": [5, 0, 1], "status": status,
                "message": "", "values": {"loops": loops, "total_ms": 12.5, "path_length": 10.25,
                                          "min_clearance": None}}
    rows = [row(t, c) for t in range(3) for c in range(2)]
    rows[3] = row(1, 1, "search_failed", None)
    put("bench_merge", "whole.bench", json.dumps(manifest([(1, 1)]), indent=2) + "\0" +
        "\n".join(json.dumps(r) for r in rows) + "\n")
    put("bench_merge", "shard_2_of_3.bench", json.dumps(manifest([(2, 3)])) + "\0" + json.dumps(row(1, 0)) + "\n")


def ros_msgs():
    # depth: selector 0, K as (byte < 200, value byte) pairs, max_range byte, then the image
    k = bytes([0, 100, 0, 100, 0, 2, 0, 1])
    depths = [1.0, 2.0, 0.0, float("nan"), 3.0, 9.0]
    img = bytes([0, 0, 3, 2, 0]) + struct.pack("<6f", *depths)
    put("ros_msgs", "depth_32fc1", bytes([0]) + k + bytes([9]) + img)
    mm = bytes([1, 0, 3, 2, 2]) + bytes(2) + struct.pack("<3H", 1000, 0, 2500) + bytes(2) + struct.pack("<3H", 1, 2, 3)
    put("ros_msgs", "depth_16uc1_padded", bytes([0]) + k + bytes([4]) + mm)
    put("ros_msgs", "depth_zero_focal", bytes([0, 0, 0, 0, 0, 0, 2, 0, 1, 9]) + img)
    # cloud: selector 1, big-endian, width, height, fields (name, offset, datatype, count)...
    fields = bytes([3, 0, 0, 7, 1, 1, 4, 7, 1, 2, 8, 7, 1])
    pts = b"".join(struct.pack("<ffff", *p, 0.5) for p in PTS)
    put("ros_msgs", "cloud_xyz_f32", bytes([1, 0, 4, 1]) + fields + bytes([4, 0]) + pts)
    f64 = bytes([4, 0, 0, 8, 1, 3, 24, 2, 1, 1, 8, 8, 1, 2, 16, 8, 1])
    pts64 = b"".join(struct.pack("<dddI", *p, 7) for p in PTS[:2])
    put("ros_msgs", "cloud_xyz_f64_2rows", bytes([1, 0, 1, 2]) + f64 + bytes([16, 0]) + pts64)
    # odometry: selector 2, ten values as (byte < 128, byte) pairs: (b - 128) / 64
    vals = [1.0, -2.0, 1.5, 0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0]
    put("ros_msgs", "odometry", bytes([2]) + b"".join(bytes([0, int(v * 64 + 128)]) for v in vals))
    put("ros_msgs", "odometry_nan", bytes([2, 200]) + struct.pack("<d", float("nan")) +
        b"".join(bytes([0, int(v * 64 + 128)]) for v in vals[1:]))
    put("ros_msgs", "goal", bytes([3]) + struct.pack("<3d", 5.0, -1.0, 1.5))
    put("ros_msgs", "goal_far", bytes([3]) + struct.pack("<3d", 1e30, 0.0, float("inf")))


def dicts():
    pcd = ["VERSION", "FIELDS", "COLUMNS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS",
           "DATA", "ascii", "binary", "binary_compressed", " x", " y", " z", " F", " I", " U", " 1", " 2", " 4", " 8",
           "\\x0a", "\\x00\\x00\\x80\\x7f", "\\x00\\x00\\xc0\\x7f", "\\xff\\xff\\xff\\xff"]
    ply = ["ply", "format", "ascii", "binary_little_endian", "binary_big_endian", "element", "vertex", "face",
           "property", "list", "uchar", "int", "float", "double", "uint8", "int16", "float64", "comment",
           "obj_info", "end_header", " x", " y", " z", "\\x0a", "\\xff\\xff\\xff\\xff", "\\x00\\x00\\x80\\x7f"]
    yaml = ["map:", "searcher:", "optimizer:", "planner:", "vehicle:", "scene:", "query:", "fly:", "plugin:",
            "params:", "test_map", "test_line", "test_pass", "d_map", "&a ", "*a", "<<: ", "!!str ", "!!binary ",
            "[", "]", "{", "}", ": ", "- ", "---", "...", "? ", ".nan", ".inf", "-.inf", "~", "null", "true", "'", "\"",
            "|", ">", "#", "\\x00", "=", ".", "poi_radius", "preferred_z", "max_loops", "generator"]
    jsn = ["\"format\"", "\"trials\"", "\"shards\"", "\"index\"", "\"count\"", "\"configs\"", "\"label\"",
           "\"config_index\"", "\"trial\"", "\"status\"", "\"values\"", "\"loops\"", "\"variation\"", "null",
           "true", "1e308", "-1", "2147483648", "[]", "{}", "\\x00", "\"success\""]
    for name, toks in (("pcd.dict", pcd), ("ply.dict", ply), ("yaml.dict", yaml), ("json.dict", jsn)):
        with open(os.path.join(HERE, name), "w") as f:
            f.write("# libFuzzer dictionary (also read by replay_main.cpp); written by make_corpus.py\n")
            for t in toks:
                f.write('"%s"\n' % t.replace('"', '\\"') if '\\x' not in t else '"%s"\n' % t)


pcds(); plys(); lzfs(); trajectories(); depth_images(); configs(); benches(); ros_msgs(); dicts()
