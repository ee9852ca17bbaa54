"""Makes the hostile and extreme inputs of .ci/memory: `python3 hostile_inputs.py CASE OUT` writes
one input file (`-` streams it to stdout). Needs numpy for the NPZ cases."""
import struct
import math
import sys
import zipfile


def long_curve(out, points=1_000_000):
    """One curve of a million points: its output at 64 samples is 0.5 GB."""
    import numpy as np
    t = np.linspace(0, 1000, points, dtype=np.float32)
    np.savez(out, points=np.stack([t, np.sin(t)], 1).astype(np.float32), offsets=np.array([0, points]))


def tiny_curves(out, curves=10_000_000):
    """Ten million curves of two points each."""
    import numpy as np
    pts = np.zeros((2 * curves, 2), np.float32)
    pts[1::2, 0] = 1
    np.savez(out, points=pts, offsets=np.arange(0, 2 * curves + 1, 2, dtype=np.int64))


def gapped_ids_csv(out, curves=10_000_000):
    """Curves of two points whose ids leave gaps (0, 2, 4, ..): one id run per curve."""
    with open(out, "w") as f:
        f.write("curve,x,y\n")
        for start in range(0, curves, 100_000):
            f.write("".join(f"{2 * c},0,0\n{2 * c},1,0\n" for c in range(start, min(curves, start + 100_000))))


def point_bomb(out, points=20_000_000):
    """A deflated NPZ of a few hundred KB holding one curve of twenty million zero points."""
    import io
    import numpy as np
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f4", "fortran_order": False, "shape": (points, 2)})
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        with z.open("points.npy", "w", force_zip64=True) as f:
            f.write(header.getvalue())
            zeros = bytes(1 << 20)
            left = points * 8
            while left:
                n = min(left, len(zeros))
                f.write(zeros[:n])
                left -= n
        z.writestr("offsets.npy", _npy_int64([0, points]))


def wavy_csv(out, points=1001):
    """One wavy curve of a thousand segments: at a tolerance of 1e-30 every segment clamps to
    65536 samples, 65 million points from a 20 KB input."""
    with open(out, "w") as f:
        f.write("curve,x,y\n")
        for i in range(points):
            f.write(f"0,{i * 0.01},{math.sin(i * 0.7)}\n")


def walks_csv(out, curves=10_000, points=64):
    """Random walks like examples/make_curves.rs (a start within 50 of the origin, steps of up to 2
    each way plus a drift of 1 along x), seeded: what `render` drew in 518 MiB before its draws
    were bounded."""
    import random
    rng = random.Random(13)
    with open(out, "w") as f:
        f.write("curve,x,y\n")
        for c in range(curves):
            x, y = 100 * (rng.random() - 0.5), 100 * (rng.random() - 0.5)
            for _ in range(points):
                f.write(f"{c},{x:.6g},{y:.6g}\n")
                x += 4 * (rng.random() - 0.5) + 1
                y += 4 * (rng.random() - 0.5)


def _npy_int64(values):
    import io
    import numpy as np
    buf = io.BytesIO()
    np.save(buf, np.array(values, np.int64))
    return buf.getvalue()


def many_entries(out, entries=2_000_000):
    """A stored zip of two million empty entries (and no arrays), written record by record."""
    with open(out, "wb") as f:
        central = []
        offset = 0
        for e in range(entries):
            name = b"e%07d" % e
            local = struct.pack("<IHHHHHIIIHH", 0x04034B50, 20, 0, 0, 0, 0, 0, 0, 0, len(name), 0) + name
            central.append(struct.pack("<IHHHHHHIIIHHHHHII", 0x02014B50, 20, 20, 0, 0, 0, 0, 0, 0, 0,
                                       len(name), 0, 0, 0, 0, 0, offset) + name)
            f.write(local)
            offset += len(local)
        directory = b"".join(central)
        f.write(directory)
        # Past 65 535 entries the count is in the ZIP64 end record, which a locator points to.
        zip64_at = offset + len(directory)
        f.write(struct.pack("<IQHHIIQQQQ", 0x06064B50, 44, 45, 45, 0, 0, entries, entries, len(directory), offset))
        f.write(struct.pack("<IIQI", 0x07064B50, 0, zip64_at, 1))
        f.write(struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, 0xFFFF, 0xFFFF, len(directory), offset, 0))


def deep_json(out, depth=700_000_000):
    """Nesting 700 million deep inside an ignored key, streamed: a byte per level of memory in a
    parser that skips the key without a limit."""
    f = sys.stdout.buffer if out == "-" else open(out, "wb")
    try:
        f.write(b'[{"x":')
        block = b"[" * (1 << 20)
        for _ in range(depth // len(block)):
            f.write(block)
        f.write(b"]")
    except BrokenPipeError:
        pass  # the tool refused the input and stopped reading: what it should do


def many_features(out, features=1_000_000):
    """A GeoJSON FeatureCollection of a million LineStrings near longitude 100 (176 MB)."""
    import random
    random.seed(1)
    with open(out, "w") as f:
        f.write('{"type":"FeatureCollection","features":[\n')
        for i in range(features):
            x, y = random.uniform(-180, 180), random.uniform(-80, 80)
            f.write('%s{"type":"Feature","id":%d,"properties":{"n":%d},"geometry":{"type":"LineString",'
                    '"coordinates":[[%.6f,%.6f],[%.6f,%.6f],[%.6f,%.6f]]}}\n'
                    % ("," if i else "", i, i, x, y, x + 0.01, y + 0.02, x + 0.03, y + 0.01))
        f.write("]}\n")


if __name__ == "__main__":
    globals()[sys.argv[1]](sys.argv[2])
