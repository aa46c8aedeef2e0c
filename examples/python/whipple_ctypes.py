#!/usr/bin/env python3
"""Calling the generated C from Python with ctypes (no compiler at run time,
no extension module): build the shared library once,

    cc -O2 -shared -fPIC -o libwhipple.so generated/c/whipple.c -lm

then

    python3 examples/python/whipple_ctypes.py path/to/libwhipple.so

prints M, C1, K0 and K2 of the benchmark bicycle and checks them against
(6.1)-(6.4) of Meijaard et al. (2007) to 1e-13; it exits 1 if they differ.
"""

import ctypes
import sys

# The fields of whipple_parameters, in the header's order (Table 1).
FIELDS = [
    "w", "c", "lambda", "g", "r_r", "m_r", "i_rxx", "i_ryy", "x_b", "z_b", "m_b",
    "i_bxx", "i_byy", "i_bzz", "i_bxz", "x_h", "z_h", "m_h", "i_hxx", "i_hyy",
    "i_hzz", "i_hxz", "r_f", "m_f", "i_fxx", "i_fyy",
]


class Parameters(ctypes.Structure):
    _fields_ = [(name, ctypes.c_double) for name in FIELDS]


Matrix = ctypes.c_double * 4  # row-major: phi-phi, phi-delta, delta-phi, delta-delta

# (6.1)-(6.4): the benchmark's matrices as the paper prints them (row-major).
PAPER = {
    "M": [80.81722, 2.31941332208709, 2.31941332208709, 0.29784188199686],
    "C1": [0.0, 33.86641391492494, -0.85035641456978, 1.68540397397560],
    "K0": [-80.95, -2.59951685249872, -2.59951685249872, -0.80329488458618],
    "K2": [0.0, 76.59734589573222, 0.0, 2.65431523794604],
}


def load(path):
    lib = ctypes.CDLL(path)
    lib.whipple_version.restype = ctypes.c_char_p
    lib.whipple_benchmark_parameters.argtypes = [ctypes.POINTER(Parameters)]
    lib.whipple_validate.argtypes = [ctypes.POINTER(Parameters), ctypes.c_char_p, ctypes.c_size_t]
    lib.whipple_validate.restype = ctypes.c_int
    lib.whipple_canonical.argtypes = [ctypes.POINTER(Parameters)] + [Matrix] * 4
    return lib


def canonical(lib, p):
    """M, C1, K0, K2 of p, each a row-major list of four."""
    m, c1, k0, k2 = Matrix(), Matrix(), Matrix(), Matrix()
    lib.whipple_canonical(ctypes.byref(p), m, c1, k0, k2)
    return {"M": list(m), "C1": list(c1), "K0": list(k0), "K2": list(k2)}


def validate(lib, p):
    """(status, message): 0 valid, 1 valid with a warning, 2 invalid."""
    message = ctypes.create_string_buffer(512)
    status = lib.whipple_validate(ctypes.byref(p), message, len(message))
    return status, message.value.decode("utf-8")


def main():
    lib = load(sys.argv[1] if len(sys.argv) > 1 else "./libwhipple.so")
    print("whipple", lib.whipple_version().decode())
    p = Parameters()
    lib.whipple_benchmark_parameters(ctypes.byref(p))
    status, message = validate(lib, p)
    assert status == 0 and message == "", (status, message)
    worst = 0.0
    for name, values in canonical(lib, p).items():
        print(name, values)
        for got, want in zip(values, PAPER[name]):
            worst = max(worst, abs(got - want) / max(abs(want), 1.0))
    print("largest difference from (6.1)-(6.4): %.2e" % worst)
    bad = Parameters()
    lib.whipple_benchmark_parameters(ctypes.byref(bad))
    bad.w = 0.0
    status, message = validate(lib, bad)
    print("w = 0:", status, message)
    if worst > 1e-13 or status != 2 or not message.startswith("w: "):
        sys.exit(1)


if __name__ == "__main__":
    main()
