#!/usr/bin/env python3
"""The whipple analysis from Python through ctypes (no extension module, no
compiler at run time): build the shared library once,

    cargo build --release -p whipple-capi

then

    python3 examples/python/whipple_analysis.py target/release/libwhipple_capi.so [FILE]

prints the benchmark bicycle's eigenvalues at 0-10 m/s, its weave and
capsize speeds and its self-stable range, then the same for FILE (a
BicycleParameters text or YAML file, or a leaning-rider set) if one is
given. A bad file prints the reader's message (file, line, rule) and exits 1.
"""

import ctypes
import math
import sys

OK, NONE, UNSUPPORTED = 0, 1, 5


class SpeedRange(ctypes.Structure):
    _fields_ = [("low", ctypes.c_double), ("high", ctypes.c_double), ("bounded", ctypes.c_int)]


class Whipple:
    """The C interface's functions this example uses, with their types."""

    def __init__(self, path):
        lib = ctypes.CDLL(path)
        bike = ctypes.c_void_p
        double_p = ctypes.POINTER(ctypes.c_double)
        size_p = ctypes.POINTER(ctypes.c_size_t)
        signatures = {
            "whipple_bike_version": (ctypes.c_char_p, []),
            "whipple_bike_last_error": (ctypes.c_size_t, [ctypes.c_char_p, ctypes.c_size_t]),
            "whipple_bike_benchmark": (ctypes.c_int, [ctypes.POINTER(bike)]),
            "whipple_bike_read": (ctypes.c_int, [ctypes.c_char_p, ctypes.c_int, ctypes.POINTER(bike),
                                                 ctypes.c_char_p, ctypes.c_size_t]),
            "whipple_bike_free": (None, [bike]),
            "whipple_bike_model": (ctypes.c_int, [bike, ctypes.POINTER(ctypes.c_int), size_p, size_p]),
            "whipple_bike_eigenvalues": (ctypes.c_int, [bike, double_p, ctypes.c_size_t, double_p,
                                                        double_p, ctypes.c_size_t]),
            "whipple_bike_weave_speed": (ctypes.c_int, [bike, double_p]),
            "whipple_bike_capsize_speed": (ctypes.c_int, [bike, double_p]),
            "whipple_bike_stable_speeds": (ctypes.c_int, [bike, ctypes.c_double,
                                                          ctypes.POINTER(SpeedRange),
                                                          ctypes.c_size_t, size_p]),
        }
        for name, (restype, argtypes) in signatures.items():
            function = getattr(lib, name)
            function.restype, function.argtypes = restype, argtypes
        self.lib = lib

    def check(self, status, what):
        if status != OK:
            message = ctypes.create_string_buffer(1024)
            self.lib.whipple_bike_last_error(message, len(message))
            raise RuntimeError(f"{what}: {message.value.decode()}")

    def report(self, bike):
        lib = self.lib
        n = ctypes.c_size_t()
        self.check(lib.whipple_bike_model(bike, None, ctypes.byref(n), None), "model")
        width = 2 * n.value
        speeds = (ctypes.c_double * 11)(*range(11))
        re, im = (ctypes.c_double * (11 * width))(), (ctypes.c_double * (11 * width))()
        self.check(lib.whipple_bike_eigenvalues(bike, speeds, 11, re, im, 11 * width), "eigenvalues")
        print("  v [m/s]  eigenvalues [1/s]")
        for k, v in enumerate(speeds):
            roots = "  ".join(f"{re[k * width + j]:+10.6f}{im[k * width + j]:+10.6f}i" for j in range(width))
            print(f"{v:9.3f}  {roots}")
        for name, function in (("weave", lib.whipple_bike_weave_speed),
                               ("capsize", lib.whipple_bike_capsize_speed)):
            v = ctypes.c_double()
            status = function(bike, ctypes.byref(v))
            if status == OK:
                print(f"{name} speed".ljust(15) + f"{v.value:.12f} m/s")
            elif status == NONE:
                print(f"{name} speed".ljust(15) + "none")
            elif status != UNSUPPORTED:
                self.check(status, f"{name} speed")
        ranges, count = (SpeedRange * 8)(), ctypes.c_size_t()
        self.check(lib.whipple_bike_stable_speeds(bike, math.inf, ranges, 8, ctypes.byref(count)),
                   "stable speeds")
        for r in ranges[:count.value]:
            upper = f" < v < {r.high:.12f}" if r.bounded else ""
            print(f"self-stable    {r.low:.12f}{upper} m/s" if upper else f"self-stable    v > {r.low:.12f} m/s")
        if count.value == 0:
            print("self-stable    at no speed")


def main(argv):
    if len(argv) not in (2, 3):
        print(f"usage: {argv[0]} path/to/libwhipple_capi.so [FILE]", file=sys.stderr)
        return 2
    try:
        whipple = Whipple(argv[1])
    except OSError as e:
        print(f"{argv[0]}: cannot load {argv[1]}: {e}", file=sys.stderr)
        return 2
    print("whipple", whipple.lib.whipple_bike_version().decode())
    bike = ctypes.c_void_p()
    whipple.check(whipple.lib.whipple_bike_benchmark(ctypes.byref(bike)), "benchmark")
    print("benchmark")
    try:
        whipple.report(bike)
    finally:
        whipple.lib.whipple_bike_free(bike)
    if len(argv) == 3:
        message = ctypes.create_string_buffer(1024)
        status = whipple.lib.whipple_bike_read(argv[2].encode(), 0, ctypes.byref(bike), message, len(message))
        if status != OK:
            print(message.value.decode(), file=sys.stderr)
            return 1
        print(f"\n{argv[2]}")
        try:
            whipple.report(bike)
        finally:
            whipple.lib.whipple_bike_free(bike)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
