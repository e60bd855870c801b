#!/usr/bin/env python3
"""The snowman for POV-Ray, and the comparison of the two programs' pictures.

    compare_povray.py scene SNOWMAN.scene OUT.pov WIDTH HEIGHT
    compare_povray.py compare RAYTERM.ppm POVRAY.ppm

`scene` writes the scene of SNOWMAN.scene (the handout's snowman as rayterm ships it) in
POV-Ray's language for a WIDTH x HEIGHT picture. It reads the keyword lines it needs and
refuses anything else, so that the two scenes cannot drift apart unnoticed. Conventions:
  - POV-Ray is left-handed: every z is negated (a mirror), which keeps the picture the same.
  - rayterm's fov is vertical; POV's `angle` is horizontal: angle = 2 atan(tan(fov/2) W/H).
  - The group's rotation is applied here, in rayterm's convention (right-handed, about +y),
    so no rotation convention of POV's is involved.
  - Shading: rayterm's Phong terms are POV's `ambient` (times ambient_light), `diffuse` and
    `phong` with `phong_size` (white highlights, (R.E)^n), a point light without fading, no
    radiosity, gamma 1 inside and sRGB in the file.

`compare` prints the coverage of each picture (pixels that are not the background), the
pixels whose coverage differs, the RMS and the mean difference in 8-bit sRGB levels over
all channels, the share of pixels whose largest channel difference exceeds 24 levels
(silhouette and shadow edges, where a sample point falls on the other side) and the bytes
that differ at all; it exits with status 1 unless the pictures agree: coverage differs on
at most 0.5% of the pixels and the RMS difference is at most 2 levels.
"""
import math
import sys


def read_ppm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while data[pos:pos + 1] != b"\n":
                pos += 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    if fields[0] != b"P6" or int(fields[3]) != 255:
        sys.exit(f"{path}: not an 8-bit binary PPM")
    w, h = int(fields[1]), int(fields[2])
    return w, h, data[pos + 1:pos + 1 + 3 * w * h]


def rotate_y(p, degrees):
    # Right-handed about +y: +x turns toward -z for a positive angle.
    a = math.radians(degrees)
    x, y, z = p
    return (x * math.cos(a) + z * math.sin(a), y, -x * math.sin(a) + z * math.cos(a))


def vec(p):
    # The mirror z -> -z into POV's left-handed frame.
    return f"<{p[0]:.9g}, {p[1]:.9g}, {-p[2]:.9g}>"


def fields_of(words, names):
    out = {}
    i = 0
    while i < len(words):
        n = names.get(words[i])
        if n is None:
            sys.exit(f"compare_povray: unexpected word '{words[i]}'")
        out[words[i]] = words[i + 1:i + 1 + n] if n > 1 else words[i + 1]
        i += 1 + n
    return out


def point(ws):
    return tuple(float(w) for w in ws)


def write_scene(scene_path, out_path, width, height):
    lines = [ln.split("#")[0].split() for ln in open(scene_path)]
    lines = [ln for ln in lines if ln]
    pov = ["#version 3.7;", "global_settings { assumed_gamma 1.0 max_trace_level 1 "]
    materials, rotation, body = {}, 0.0, []
    for ws in lines:
        kind, rest = ws[0], ws[1:]
        if kind == "camera":
            f = fields_of(rest, {"eye": 3, "at": 3, "up": 3, "fov": 1})
            fov = math.radians(float(f["fov"]))
            angle = math.degrees(2 * math.atan(math.tan(fov / 2) * width / height))
            camera = (f"camera {{ perspective location {vec(point(f['eye']))} "
                      f"look_at {vec(point(f['at']))} sky {vec(point(f['up']))} "
                      f"right x*{width}/{height} up y angle {angle:.9g} }}")
        elif kind == "background":
            body.append(f"background {{ rgb <{', '.join(rest)}> }}")
        elif kind == "material":
            f = fields_of(rest[1:], {"color": 3, "ambient": 1, "diffuse": 1, "specular": 1,
                                     "shininess": 1})
            phong = (f" phong {f['specular']} phong_size {f['shininess']}"
                     if "specular" in f else "")
            materials[rest[0]] = (f"texture {{ pigment {{ rgb <{', '.join(f['color'])}> }} "
                                  f"finish {{ ambient {f.get('ambient', '0')} "
                                  f"diffuse {f.get('diffuse', '0')}{phong} }} }}")
        elif kind == "light":
            f = fields_of(rest[1:], {"color": 3, "intensity": 1, "position": 3})
            rgb = f"<{', '.join(f['color'])}>*{f['intensity']}"
            if rest[0] == "ambient":
                pov[1] += f"ambient_light rgb {rgb} "
            else:
                body.append(f"light_source {{ {vec(point(f['position']))} color rgb {rgb} }}")
        elif kind == "plane":
            f = fields_of(rest, {"name": 1, "point": 3, "normal": 3, "material": 1})
            n, p = point(f["normal"]), point(f["point"])
            d = sum(a * b for a, b in zip(n, p)) / math.sqrt(sum(a * a for a in n))
            body.append(f"plane {{ {vec(n)}, {d:.9g} {materials[f['material']]} }}")
        elif kind == "group":
            f = fields_of(rest, {"name": 1, "rotate": 4, "about": 3})
            if "rotate" in f:
                axis = point(f["rotate"][:3])
                if axis != (0.0, 1.0, 0.0) or point(f.get("about", ["0"] * 3)) != (0, 0, 0):
                    sys.exit("compare_povray: only rotations about the y axis are written")
                rotation = float(f["rotate"][3])
        elif kind == "end":
            pass
        elif kind == "sphere":
            f = fields_of(rest, {"name": 1, "center": 3, "radius": 1, "material": 1})
            c = rotate_y(point(f["center"]), rotation)
            body.append(f"sphere {{ {vec(c)}, {f['radius']} {materials[f['material']]} }}")
        elif kind in ("cone", "cylinder"):
            ends = ("base", "apex") if kind == "cone" else ("base", "top")
            f = fields_of(rest, {"name": 1, ends[0]: 3, ends[1]: 3, "radius": 1,
                                 "material": 1})
            a = vec(rotate_y(point(f[ends[0]]), rotation))
            b = vec(rotate_y(point(f[ends[1]]), rotation))
            shape = (f"cone {{ {a}, {f['radius']}, {b}, 0" if kind == "cone"
                     else f"cylinder {{ {a}, {b}, {f['radius']}")
            body.append(f"{shape} {materials[f['material']]} }}")
        else:
            sys.exit(f"compare_povray: no POV-Ray form for '{kind}'")
    pov[1] += "}"
    with open(out_path, "w") as out:
        out.write("\n".join(pov + [camera] + body) + "\n")


def compare(ours_path, theirs_path):
    w, h, a = read_ppm(ours_path)
    w2, h2, b = read_ppm(theirs_path)
    if (w, h) != (w2, h2):
        sys.exit(f"compare_povray: sizes differ, {w}x{h} against {w2}x{h2}")
    # The background is the colour of the top left pixel (the sky above the snowman).
    bg_a, bg_b = a[0:3], b[0:3]
    n = w * h
    cover_a = cover_b = differ = edges = bytes_differ = 0
    sq = total = 0
    for i in range(n):
        pa, pb = a[3 * i:3 * i + 3], b[3 * i:3 * i + 3]
        ca, cb = pa != bg_a, pb != bg_b
        cover_a += ca
        cover_b += cb
        differ += ca != cb
        d = [abs(x - y) for x, y in zip(pa, pb)]
        sq += sum(x * x for x in d)
        total += sum(d)
        bytes_differ += sum(x > 0 for x in d)
        edges += max(d) > 24
    rms = math.sqrt(sq / (3 * n))
    # Agreement: coverage differs on at most 0.5% of pixels, the RMS within 2 levels.
    agree = differ <= 0.005 * n and rms <= 2
    print(f"coverage {100 * cover_a / n:.2f}% (rayterm) {100 * cover_b / n:.2f}% (POV-Ray), "
          f"{differ} pixels differ; rms {rms:.2f}, mean {total / (3 * n):.2f} levels; "
          f"{100 * edges / n:.2f}% of pixels off by > 24; {bytes_differ} of {3 * n} bytes "
          f"differ: {'agree' if agree else 'DISAGREE'}")
    return agree


if __name__ == "__main__":
    if len(sys.argv) == 6 and sys.argv[1] == "scene":
        write_scene(sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]))
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(0 if compare(sys.argv[2], sys.argv[3]) else 1)
    else:
        sys.exit(__doc__)
