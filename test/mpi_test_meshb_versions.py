#!/usr/bin/env python3
# Rewrites a version-2 little-endian .meshb (as ar3 convert writes it) as binary
# Medit version V (1: float32 reals; 3: int64 positions; 4: int64 integers and
# positions) in either byte order, for checking the read by offset of ar3-mpi
# (doc/parallel.md, "Distributed input") on every version:
#   python3 test/mpi_test_meshb_versions.py IN.meshb OUT.meshb V little|big
import struct, sys
src, dst, V, order = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
b = open(src, "rb").read()
E = ">" if order == "big" else "<"
ib, rb, pb = (8 if V == 4 else 4), (4 if V == 1 else 8), (8 if V >= 3 else 4)
I = {4: "i", 8: "q"}; R = {4: "f", 8: "d"}
arity = {5: 2, 6: 3, 8: 4, 9: 6}
lists = {13, 14, 15, 16, 17}
out = bytearray(struct.pack(E + "ii", 1, V))
at = 8
while True:
    code, = struct.unpack_from("<i", b, at)
    if code == 54:
        out += struct.pack(E + "i", 54) + struct.pack(E + I[pb], 0); break
    nxt, = struct.unpack_from("<i", b, at + 4)
    c = at + 8
    body = bytearray()
    if code == 3:
        body += struct.pack(E + "i", struct.unpack_from("<i", b, c)[0])
    elif code == 4:
        n, = struct.unpack_from("<i", b, c); c += 4; body += struct.pack(E + I[ib], n)
        for k in range(n):
            x = struct.unpack_from("<dddi", b, c); c += 28
            body += struct.pack(E + R[rb] * 3 + I[ib], *x)
    elif code in arity or code in lists:
        w = arity.get(code, 0) + (1 if code in arity else 1)
        n, = struct.unpack_from("<i", b, c); c += 4; body += struct.pack(E + I[ib], n)
        vals = struct.unpack_from("<" + "i" * (w * n), b, c)
        body += struct.pack(E + I[ib] * (w * n), *vals)
    else:
        raise SystemExit(f"code {code}")
    head = struct.pack(E + "i", code)
    pos = len(out) + 4 + pb + len(body)
    out += head + struct.pack(E + I[pb], pos) + body
    at = nxt
open(dst, "wb").write(out)
