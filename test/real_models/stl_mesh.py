"""Reads binary and ASCII STL, scales it uniformly and writes binary STL, for scripts/fetch_real_models.

Nothing here repairs a mesh: facets are kept as they come (degenerate, open or doubled ones too),
so the slicer faces the raw model. The edge report only counts, for the index.
"""
import struct


class Mesh:
    """Facets as (normal, a, b, c), each a tuple of three floats."""

    def __init__(self, facets):
        self.facets = facets

    def extent(self):
        """Returns the size of the bounding box along x, y and z."""
        lo = [float("inf")] * 3
        hi = [float("-inf")] * 3
        for f in self.facets:
            for p in f[1:]:
                for i in range(3):
                    if p[i] < lo[i]:
                        lo[i] = p[i]
                    if p[i] > hi[i]:
                        hi[i] = p[i]
        return [hi[i] - lo[i] for i in range(3)]

    def scale(self, s):
        """Scales every corner by 's' about the origin; normals keep their direction."""
        if s == 1.0:
            return
        self.facets = [(f[0],) + tuple((p[0] * s, p[1] * s, p[2] * s) for p in f[1:]) for f in self.facets]


def read_stl(path):
    """Reads a binary or ASCII STL; raises ValueError naming the problem for anything else."""
    with open(path, "rb") as fh:
        data = fh.read()
    if len(data) >= 84:
        count = struct.unpack_from("<I", data, 80)[0]
        if len(data) == 84 + 50 * count:
            return Mesh(_binary_facets(data, count))
    head = data[:512].lstrip().lower()
    if head.startswith(b"solid"):
        return Mesh(_ascii_facets(data.decode("latin-1"), path))
    raise ValueError(f"{path}: neither binary STL (size {len(data)} does not match its facet count) nor ASCII STL")


def _binary_facets(data, count):
    facets = []
    unpack = struct.Struct("<12f").unpack_from
    for i in range(count):
        v = unpack(data, 84 + 50 * i)
        facets.append((v[0:3], v[3:6], v[6:9], v[9:12]))
    return facets


def _ascii_facets(text, path):
    facets = []
    normal = (0.0, 0.0, 0.0)
    corners = []
    for n, line in enumerate(text.splitlines(), 1):
        words = line.split()
        if not words:
            continue
        word = words[0].lower()
        try:
            if word == "facet":
                normal = tuple(float(x) for x in words[2:5]) if len(words) >= 5 else (0.0, 0.0, 0.0)
                corners = []
            elif word == "vertex":
                corners.append(tuple(float(x) for x in words[1:4]))
            elif word == "endfacet":
                if len(corners) != 3:
                    raise ValueError(f"{path}:{n}: a facet with {len(corners)} corners")
                facets.append((normal, corners[0], corners[1], corners[2]))
        except (IndexError, ValueError) as e:
            raise ValueError(f"{path}:{n}: bad ASCII STL line ({e})") from None
    return facets


def fit_scale(extent, tiny_below, tiny_to, fit):
    """The uniform factor: a part smaller than 'tiny_below' grows to 'tiny_to', one larger than
    'fit' shrinks to 'fit' (largest extent), any other keeps its size."""
    largest = max(extent)
    if not largest > 0:
        return 1.0
    if largest < tiny_below:
        return tiny_to / largest
    if largest > fit:
        return fit / largest
    return 1.0


def write_binary_stl(path, mesh, header):
    pack = struct.Struct("<12fH").pack
    with open(path, "wb") as fh:
        fh.write(header.encode("ascii", "replace")[:80].ljust(80, b" "))
        fh.write(struct.pack("<I", len(mesh.facets)))
        for f in mesh.facets:
            fh.write(pack(*f[0], *f[1], *f[2], *f[3], 0))


def edge_report(mesh):
    """Counts (open edges, edges of more than two facets), corners matched exactly as written."""
    uses = {}
    for f in mesh.facets:
        a, b, c = (struct.pack("<3f", *p) for p in f[1:])
        for e in ((a, b), (b, c), (c, a)):
            if e[0] == e[1]:
                continue
            k = e if e[0] < e[1] else (e[1], e[0])
            uses[k] = uses.get(k, 0) + 1
    return sum(1 for v in uses.values() if v == 1), sum(1 for v in uses.values() if v > 2)
