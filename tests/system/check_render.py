#!/usr/bin/env python3
"""System test: `cooperrisk render` on crossroad_signal at t = 8 s writes one PNG per map
step and a contact sheet; each file has the PNG signature, an IHDR whose size matches its
image data, the layout's width, and a risk map that is not flat, with the ego drawn at the
ego-frame origin. Bad input (an unknown ego, a time outside the run) exits 2 naming the
flag.

Usage: check_render.py COOPERRISK_EXE DEPLOY_DIR
"""
import json
import pathlib
import struct
import subprocess
import sys
import tempfile
import zlib

exe, deploy = sys.argv[1], pathlib.Path(sys.argv[2])
scenario = deploy / "scenarios" / "crossroad_signal.yaml"
problems = []
SCALE = 3
MARGIN = 8
# Colour bar strip of the figure at label scale 2 (pixels_per_cell >= 3): bar, gap,
# the widest tick label "0.000e-00" (9 glyphs of 6 px, minus one column, x 2), margin.
BAR_STRIP = 12 * 2 + 4 + (9 * 6 - 1) * 2 + MARGIN


def read_png(path, pixels=True):
    """(width, height, rows of RGB bytes or None) of an 8-bit RGB PNG; raises on a bad
    file. Undoing the filters in Python is the slow part: `pixels=False` skips it."""
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("no PNG signature")
    at, idat, header = 8, b"", None
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        (crc,) = struct.unpack(">I", data[at + 8 + length:at + 12 + length])
        if zlib.crc32(kind + body) != crc:
            raise ValueError(f"bad CRC in {kind!r}")
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    width, height, depth, colour, _, _, interlace = header
    if (depth, colour, interlace) != (8, 2, 0):
        raise ValueError(f"not 8-bit RGB without interlace: {header}")
    raw = zlib.decompress(idat)
    stride = 3 * width
    if len(raw) != (stride + 1) * height:
        raise ValueError(f"image data {len(raw)} bytes, IHDR says {width} x {height}")
    if not pixels:
        return width, height, None
    rows, prior = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - 3] if i >= 3 else 0
            b = prior[i]
            c = prior[i - 3] if i >= 3 else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prior = line
    return width, height, rows


def render(*args):
    return subprocess.run([exe, "render", *args], capture_output=True, text=True, timeout=60)


with tempfile.TemporaryDirectory() as tmp:
    out = pathlib.Path(tmp) / "figs"
    result = render("--scenario", str(scenario), "--at", "8", "--ego", "cav1", "--out", str(out),
                    "--scale", str(SCALE), "--json")
    if result.returncode != 0:
        problems.append(f"render: exit {result.returncode}: {result.stderr}")
    else:
        summary = json.loads(result.stdout.strip().splitlines()[-1])
        files = [pathlib.Path(f) for f in summary["files"]]
        if len(files) != 8 or files[-1].name != "contact_sheet.png":
            problems.append(f"files: {summary['files']}")
        if summary["ego"] != "cav1" or abs(summary["t_s"] - 8.0) > 1e-9:
            problems.append(f"ego/t: {summary['ego']} {summary['t_s']}")
        if summary["objects"] <= 0 or summary["modes"] < summary["objects"]:
            problems.append(f"objects {summary['objects']}, modes {summary['modes']}")
        if len(summary["max_risk"]) != 7 or min(summary["max_risk"]) <= 0:
            problems.append(f"max_risk: {summary['max_risk']}")
        panel_w, panel_h = 282 * SCALE, 160 * SCALE
        for index, path in enumerate(files[:-1]):
            check_pixels = index in (0, 3)  # t = 0 and t = 1.5 s
            try:
                width, height, rows = read_png(path, check_pixels)
            except (OSError, ValueError, zlib.error) as e:
                problems.append(f"{path.name}: {e}")
                continue
            if width != MARGIN + panel_w + MARGIN + BAR_STRIP or not panel_h < height < panel_h + 200:
                problems.append(f"{path.name}: {width} x {height}")
                continue
            if not check_pixels:
                continue
            # The heatmap is not flat: many distinct colours along the panel's middle row.
            middle = rows[height // 2]
            colours = {middle[i:i + 3] for i in range(3 * MARGIN, 3 * (MARGIN + panel_w), 3)}
            if len(colours) < 50:
                problems.append(f"{path.name}: only {len(colours)} colours on the middle row")
            # The ego (white box) at the ego-frame origin: x = 70.4 m / 0.5 m cells from the
            # left edge; the panel's vertical middle lies within the title's few lines.
            ego_x = MARGIN + round(140.8 * SCALE)
            white = sum(1 for y in range(height // 2 - 40, height // 2 + 40)
                        for x in range(ego_x - 20, ego_x + 20)
                        if min(rows[y][3 * x:3 * x + 3]) >= 215)
            if white < 60:
                problems.append(f"{path.name}: ego not drawn ({white} white pixels at x = {ego_x})")
        try:
            sheet_w, sheet_h, _ = read_png(files[-1], pixels=False)
            expected_w = MARGIN + 4 * (panel_w + MARGIN) + BAR_STRIP
            if sheet_w != expected_w or sheet_h < 2 * panel_h:
                problems.append(f"contact sheet: {sheet_w} x {sheet_h}, expected width {expected_w}")
        except (OSError, ValueError, zlib.error) as e:
            problems.append(f"contact sheet: {e}")

    bad_ego = render("--scenario", str(scenario), "--at", "8", "--ego", "cav9", "--out", tmp)
    if bad_ego.returncode != 2 or "--ego cav9" not in bad_ego.stderr or "cav1" not in bad_ego.stderr:
        problems.append(f"unknown ego: exit {bad_ego.returncode}, {bad_ego.stderr!r}")
    # The fusion server's objects (the whole pipeline in one process) instead of the truth.
    fused_dir = pathlib.Path(tmp) / "fused"
    fused = render("--scenario", str(scenario), "--at", "5", "--fused", "--json", "--out", fused_dir)
    if fused.returncode != 0:
        problems.append(f"--fused: exit {fused.returncode}: {fused.stderr}")
    else:
        f = json.loads(fused.stdout.strip().splitlines()[-1])
        if f.get("objects_from") != "fused" or f.get("objects", 0) == 0 or len(f.get("files", [])) != 8:
            problems.append(f"--fused: {f}")
        elif not all(pathlib.Path(name).read_bytes().startswith(b"\x89PNG") for name in f["files"]):
            problems.append("--fused: not PNG files")
    late = render("--scenario", str(scenario), "--at", "100", "--out", tmp)
    if late.returncode != 2 or "--at" not in late.stderr or "crossroad_signal.yaml" not in late.stderr:
        problems.append(f"time outside the run: exit {late.returncode}, {late.stderr!r}")

for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
