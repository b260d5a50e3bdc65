#!/usr/bin/env python3
"""Read a tclvm model file (.tclvm) with numpy alone.

    import tclvm_model
    m = tclvm_model.load("model.tclvm")
    X = m["latent.X"]            # N x q latent positions
    Z = m["mapping.Z"]           # M x q inducing inputs
    m["data.bias"], m["data.scale"]  # normalisation: raw = Y / scale + bias

Every record becomes a dict entry: float64/int64 arrays (2-D records as N x M arrays,
vectors and scalars as 1-element arrays kept 2-D as stored; see `squeeze`), strings as str.
The format is specified in docs/model-format.md. Errors (truncated, corrupt, newer
version) raise ValueError with the reason.

Command line: python3 tools/tclvm_model.py model.tclvm   (lists the records)
"""
import argparse
import struct
import sys
import zlib

if __name__ == "__main__":  # as a library, numpy must import in the caller's interpreter
    import numpy_python
    numpy_python.require("numpy")

import numpy as np

MAGIC = b"TCLVMMDL"
SUPPORTED_VERSION = 1
_HEADER = struct.Struct("<8sIIQQ")  # magic, version, crc32, record count, payload bytes


def load(path):
    with open(path, "rb") as f:
        buf = f.read()
    if len(buf) < 8 or buf[:8] != MAGIC:
        raise ValueError(f"{path}: not a tclvm model file (no TCLVMMDL magic)")
    if len(buf) < _HEADER.size:
        raise ValueError(f"{path}: truncated model file ({len(buf)} bytes, header is {_HEADER.size})")
    _, version, crc, count, nbytes = _HEADER.unpack_from(buf, 0)
    if version > SUPPORTED_VERSION:
        raise ValueError(f"{path}: model format version {version} is newer than this reader ({SUPPORTED_VERSION})")
    payload = buf[_HEADER.size:]
    if len(payload) < nbytes:
        raise ValueError(f"{path}: truncated model file: {nbytes} payload bytes announced, {len(payload)} present")
    if len(payload) > nbytes:
        raise ValueError(f"{path}: corrupt model file: {len(payload) - nbytes} bytes after the payload")
    if zlib.crc32(payload) & 0xFFFFFFFF != crc:
        raise ValueError(f"{path}: corrupt model file: checksum mismatch")
    out = {}
    pos = 0
    for _ in range(count):
        (nlen,) = struct.unpack_from("<I", payload, pos)
        pos += 4
        name = payload[pos:pos + nlen].decode("utf-8")
        pos += nlen
        rtype, rows, cols = struct.unpack_from("<Bqq", payload, pos)
        pos += 17
        n = rows * cols
        if rtype == 1 or rtype == 2:
            dtype = "<f8" if rtype == 1 else "<i8"
            a = np.frombuffer(payload, dtype=dtype, count=n, offset=pos).copy()
            pos += 8 * n
            out[name] = a.reshape((rows, cols), order="F")  # stored column-major
        elif rtype == 3:
            out[name] = payload[pos:pos + n].decode("utf-8")
            pos += n
        else:
            raise ValueError(f"{path}: record {name!r} has unknown type {rtype}")
    if pos != len(payload):
        raise ValueError(f"{path}: corrupt model file: bytes after the last record")
    return out


def squeeze(value):
    """A 1x1 record as a Python number, an n x 1 record as a 1-D array, others unchanged."""
    if isinstance(value, np.ndarray):
        if value.size == 1:
            return value.item()
        if value.ndim == 2 and value.shape[1] == 1:
            return value[:, 0]
    return value


def main(argv):
    p = argparse.ArgumentParser(prog="tclvm_model.py", description="Lists the records of a tclvm model file.",
                                epilog="As a library: import tclvm_model; tclvm_model.load(PATH) -> dict of records.")
    p.add_argument("model", help="a .tclvm file (tclvm train --out)")
    args = p.parse_args(argv[1:])
    try:
        m = load(args.model)
    except (OSError, ValueError, struct.error) as e:
        print(f"tclvm_model.py: {e}", file=sys.stderr)
        return 1
    for k in sorted(m):
        v = m[k]
        if isinstance(v, str):
            lines = v.split("\n")
            more = " ..." if len(lines) > 1 else ""
            print(f"{k:32s} string  {lines[0]!r}{more}")
        else:
            print(f"{k:32s} {v.dtype.name:7s} {v.shape[0]}x{v.shape[1]}" + (f"  = {v.item()!r}" if v.size == 1 else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
