#!/usr/bin/env python3
"""Writes the bad-input corpus (test/corpus/manifest.yaml names the cases) into a folder.

Usage: make_corpus.py OUT_DIR. Every mesh file a case of the manifest names is built here from
code, so the corpus never goes stale as a pile of binary files; the standard library is enough,
so the gtest can run it with any python3.
"""
import math
import os
import struct
import sys

NAN = float("nan")
INF = float("inf")


def box(sx, sy, sz, x0=0.0, y0=0.0, z0=0.0):
    """Returns the 12 triangles of a box, counter-clockwise seen from outside."""
    c = [(x0 + x * sx, y0 + y * sy, z0 + z * sz) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    tris = []
    for a, b, cc, d in quads:
        tris += [(c[a], c[b], c[cc]), (c[a], c[cc], c[d])]
    return tris


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    u = (bx - ax, by - ay, bz - az)
    v = (cx - ax, cy - ay, cz - az)
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = math.sqrt(sum(x * x for x in n)) if all(math.isfinite(x) for x in n) else 0.0
    return tuple(x / length for x in n) if length > 0 else (0.0, 0.0, 0.0)


def binary_stl(tris, count=None, normals=None):
    """Binary STL bytes; 'count' overrides the header's facet count (a lie, on purpose)."""
    out = [b"corpus".ljust(80, b" "), struct.pack("<I", len(tris) if count is None else count)]
    for i, t in enumerate(tris):
        n = normals[i] if normals else normal(t)
        out.append(struct.pack("<3f", *n))
        for p in t:
            out.append(struct.pack("<3f", *p))
        out.append(b"\0\0")
    return b"".join(out)


def ascii_stl(tris, numbers=None):
    """ASCII STL text; 'numbers' may replace the coordinate text (to write 'nan' or '1e999')."""
    lines = ["solid corpus"]
    for t in tris:
        lines.append("  facet normal %g %g %g" % normal(t))
        lines.append("    outer loop")
        for p in t:
            lines.append("      vertex " + (" ".join(numbers(p)) if numbers else "%.6f %.6f %.6f" % p))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid corpus")
    return ("\n".join(lines) + "\n").encode()


def flip(tris):
    return [(a, c, b) for a, b, c in tris]


CUBE = box(20, 20, 20)


def with_corner(tris, index, value):
    """'tris' with the first corner of facet 'index' set to 'value' in x."""
    tris = list(tris)
    (x, y, z), b, c = tris[index]
    tris[index] = ((value, y, z), b, c)
    return tris


def obj(vertices, faces):
    text = "".join("v %s %s %s\n" % v for v in vertices)
    text += "".join("f %s\n" % " ".join(str(i) for i in f) for f in faces)
    return text.encode()


def ply_ascii_cube(vertex_count=None, face_count=None, body=True):
    verts = [(x, y, z) for z in (0, 10) for y in (0, 10) for x in (0, 10)]
    faces = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4),
             (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)]
    head = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
            "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
            % (len(verts) if vertex_count is None else vertex_count,
               len(faces) if face_count is None else face_count))
    if not body:
        return head.encode()
    text = head + "".join("%g %g %g\n" % v for v in verts) + "".join("3 %d %d %d\n" % f for f in faces)
    return text.encode()


def big_ascii_cube():
    """A valid ASCII STL just over 1 MB: many thin slabs stacked into a 20 mm tower."""
    tris = []
    for i in range(1300):
        tris += box(10, 10, 0.01, 0, 0, i * 0.01)
    return ascii_stl(tris)


def overlapping_boxes():
    """Two boxes that pass through each other, as one facet soup (self-intersecting)."""
    return binary_stl(box(20, 20, 10) + box(10, 10, 20, 5, 5, 0))


def wavy_part(n=80, size=40.0):
    """A closed block whose top is a sin-cos surface: thousands of facets, slow enough to time out."""
    def z(i, j):
        return 8.0 + 2.0 * math.sin(i * 6.0 / n) * math.cos(j * 6.0 / n)
    step = size / n
    tris = []
    for i in range(n):
        for j in range(n):
            a = (i * step, j * step, z(i, j))
            b = ((i + 1) * step, j * step, z(i + 1, j))
            c = ((i + 1) * step, (j + 1) * step, z(i + 1, j + 1))
            d = (i * step, (j + 1) * step, z(i, j + 1))
            tris += [(a, b, c), (a, c, d)]
            tris += [((a[0], a[1], 0), (c[0], c[1], 0), (b[0], b[1], 0)),
                     ((a[0], a[1], 0), (d[0], d[1], 0), (c[0], c[1], 0))]
    for k in range(n):  # the four walls, each a strip of quads from the floor to the surface
        for p0, p1 in (((k, 0), (k + 1, 0)), ((n, k), (n, k + 1)), ((k + 1, n), (k, n)), ((0, k + 1), (0, k))):
            (i0, j0), (i1, j1) = p0, p1
            lo0, lo1 = (i0 * step, j0 * step, 0.0), (i1 * step, j1 * step, 0.0)
            hi0, hi1 = (i0 * step, j0 * step, z(i0, j0)), (i1 * step, j1 * step, z(i1, j1))
            tris += [(lo0, lo1, hi1), (lo0, hi1, hi0)]
    return binary_stl(tris)


def spiky_triangles():
    """Degenerate facets only: every triangle has a repeated corner or lies on a line."""
    tris = [((0, 0, 0), (0, 0, 0), (1, 1, 1)), ((0, 0, 0), (1, 1, 1), (2, 2, 2)),
            ((5, 5, 5), (5, 5, 5), (5, 5, 5))]
    return binary_stl(tris)


MESHES = {
    # Good parts, the baselines of the option and request cases.
    "cube20.stl": lambda: binary_stl(CUBE),
    "cube20_ascii.stl": lambda: ascii_stl(CUBE),
    # Numbers that are not numbers.
    "nan_binary.stl": lambda: binary_stl(with_corner(CUBE, 3, NAN)),
    "inf_binary.stl": lambda: binary_stl(with_corner(CUBE, 5, INF)),
    "nan_normal.stl": lambda: binary_stl(CUBE, normals=[(NAN, 0, 0)] * 12),
    "nan_ascii.stl": lambda: ascii_stl(CUBE[:1], numbers=lambda p: ("nan", "0", "0")),
    "overflow_ascii.stl": lambda: ascii_stl(CUBE[:1], numbers=lambda p: ("1e999", "0", "0")),
    "huge_coordinates.stl": lambda: binary_stl(box(1e30, 1e30, 1e30)),
    "float_max_coordinates.stl": lambda: binary_stl(box(3e38, 3e38, 3e38, -3e38, -3e38, 0)),
    "far_away_part.stl": lambda: binary_stl(box(20, 20, 20, 1e7, 1e7, 1e7)),
    # Counts that lie and files that end early.
    "count_4_billion.stl": lambda: binary_stl(CUBE[:1], count=4000000000),
    "count_too_high.stl": lambda: binary_stl(CUBE[:1], count=3),
    "count_too_low.stl": lambda: binary_stl(CUBE[:2], count=1),
    "count_max_uint32.stl": lambda: binary_stl([], count=0xFFFFFFFF),
    "truncated_header.stl": lambda: b"\x01\x02" * 25,
    "truncated_binary.stl": lambda: binary_stl(CUBE)[:-7],
    "truncated_ascii.stl": lambda: ascii_stl(CUBE)[:300],
    "zero_facets_binary.stl": lambda: binary_stl([]),
    "zero_facets_ascii.stl": lambda: b"solid nothing\nendsolid nothing\n",
    "empty.stl": lambda: b"",
    "whitespace_only.stl": lambda: b" \n\t\n   \n",
    # Text that is not STL.
    "ascii_garbage.stl": lambda: b"solid x\n facet normal 0 0 1\n outer lop\n",
    "ascii_bad_number.stl": lambda: ascii_stl(CUBE[:1], numbers=lambda p: ("1.2.3", "0", "0")),
    "ascii_no_endsolid.stl": lambda: ascii_stl(CUBE).replace(b"endsolid corpus\n", b""),
    "ascii_four_vertices.stl": lambda: ascii_stl(CUBE[:1]).replace(
        b"    endloop", b"      vertex 1 1 1\n    endloop"),
    "text_not_stl.stl": lambda: b"this is no mesh at all, only a sentence that goes on. " * 4,
    "binary_noise_after_solid.stl": lambda: b"solid " + bytes((i * 37 + 11) % 256 for i in range(500)),
    "html_page.stl": lambda: b"<html><body>404 Not Found</body></html>\n" * 5,
    # Shapes without volume or without a usable surface.
    "degenerate_only.stl": spiky_triangles,
    "one_triangle.stl": lambda: binary_stl([((0, 0, 0), (10, 0, 0), (0, 10, 0))]),
    "flat_square.stl": lambda: binary_stl(box(20, 20, 20)[:2]),
    "vertical_wall.stl": lambda: binary_stl([((0, 0, 0), (20, 0, 0), (20, 0, 10)),
                                             ((0, 0, 0), (20, 0, 10), (0, 0, 10))]),
    "thinner_than_a_layer.stl": lambda: binary_stl(box(20, 20, 0.05)),
    "tiny_part.stl": lambda: binary_stl(box(0.01, 0.01, 0.01)),
    # Meshes that need a repair and still print.
    "open_box.stl": lambda: binary_stl(CUBE[:8] + CUBE[10:]),
    "missing_one_facet.stl": lambda: binary_stl(CUBE[:8] + CUBE[9:]),
    "wavy.stl": wavy_part,
    "inside_out.stl": lambda: binary_stl(flip(CUBE)),
    "half_flipped.stl": lambda: binary_stl(CUBE[:9] + flip(CUBE[9:10]) + CUBE[10:]),
    "duplicate_facets.stl": lambda: binary_stl(CUBE + CUBE),
    "some_degenerate.stl": lambda: binary_stl(CUBE + [((1, 1, 1), (1, 1, 1), (2, 2, 2))] * 3),
    "wrong_normals.stl": lambda: binary_stl(CUBE, normals=[(0, 0, -1)] * 12),
    "self_intersecting.stl": overlapping_boxes,
    # Parts that do not fit the machine.
    "wider_than_bed.stl": lambda: binary_stl(box(300, 20, 10)),
    "taller_than_machine.stl": lambda: binary_stl(box(20, 20, 250)),
    "big_ascii.stl": big_ascii_cube,
    # Other formats, broken.
    "obj_garbage.obj": lambda: b"v 1 2\nf 1 2 3 4 99\nthis is not obj\n",
    "obj_vertices_only.obj": lambda: obj([(0, 0, 0), (1, 0, 0), (0, 1, 0)], []),
    "obj_bad_index.obj": lambda: obj([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(1, 2, 99)]),
    "obj_nan.obj": lambda: obj([("nan", "nan", "nan"), (1, 0, 0), (0, 1, 0)], [(1, 2, 3)]),
    "obj_empty.obj": lambda: b"",
    "ply_huge_count.ply": lambda: ply_ascii_cube(vertex_count=4000000000, face_count=4000000000, body=False),
    "ply_count_too_high.ply": lambda: ply_ascii_cube(vertex_count=80),
    "cube_ply.ply": ply_ascii_cube,
    "cube_obj.obj": lambda: obj([(x, y, z) for z in (0, 10) for y in (0, 10) for x in (0, 10)],
                                [(1, 3, 4), (1, 4, 2), (5, 6, 8), (5, 8, 7), (1, 2, 6), (1, 6, 5),
                                 (3, 7, 8), (3, 8, 4), (1, 5, 7), (1, 7, 3), (2, 4, 8), (2, 8, 6)]),
    "ply_garbage.ply": lambda: b"ply\nformat ascii 1.0\nthis is garbage\n",
    "not_a_zip.3mf": lambda: b"PK\x03\x04" + b"\x00" * 60,
    "unknown_format.xyz": lambda: binary_stl(CUBE),
    "no_extension": lambda: binary_stl(CUBE),
}


def write_special(out_dir):
    """Paths that are not plain files: a folder, a pipe, links, a file nobody may read."""
    os.makedirs(os.path.join(out_dir, "directory.stl"), exist_ok=True)
    fifo = os.path.join(out_dir, "fifo.stl")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    links = {"dangling_link.stl": os.path.join(out_dir, "gone.stl"), "link_to_dev_zero.stl": "/dev/zero",
             "link_to_cube.stl": "cube20.stl"}
    for name, target in links.items():
        path = os.path.join(out_dir, name)
        if os.path.lexists(path):
            os.remove(path)
        os.symlink(target, path)
    unreadable = os.path.join(out_dir, "unreadable.stl")
    with open(unreadable, "wb") as f:
        f.write(binary_stl(CUBE))
    os.chmod(unreadable, 0)
    # A profile file that is not YAML at all, for the 'profile' cases.
    with open(os.path.join(out_dir, "binary_profile.yaml"), "wb") as f:
        f.write(bytes(range(256)))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_corpus.py OUT_DIR")
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    for name, make in MESHES.items():
        path = os.path.join(out_dir, name)
        if os.path.exists(path):
            os.chmod(path, 0o644)
        with open(path, "wb") as f:
            f.write(make())
    write_special(out_dir)


if __name__ == "__main__":
    main()
