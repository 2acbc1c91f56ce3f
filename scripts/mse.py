"""The mean squared error between two PFM images of the same size, over pixels and the
three channels: `python3 scripts/mse.py A.pfm B.pfm` prints it. (The path tracer writes
linear radiance to .pfm; the efficiency scripts divide by the render's CPU-seconds.)"""
import struct
import sys


def read(path):
    header, size, scale, data = open(path, 'rb').read().split(b'\n', 3)
    if header != b'PF':
        sys.exit(f"{path}: not a colour PFM")
    w, h = map(int, size.split())
    n = 3 * w * h
    if len(data) < 4 * n:
        sys.exit(f"{path}: {len(data)} bytes of pixels, {4 * n} expected")
    return (w, h), struct.unpack(('<' if float(scale) < 0 else '>') + 'f' * n, data[:4 * n])


(sa, a), (sb, b) = read(sys.argv[1]), read(sys.argv[2])
if sa != sb:
    sys.exit(f"the images differ in size: {sa} and {sb}")
print(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))
