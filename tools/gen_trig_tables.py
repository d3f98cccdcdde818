#!/usr/bin/env python3
"""Writes crates/scara3d/src/kinematics/trig_tables.rs: the tables of the fast
sin/cos of kinematics/trig.rs, each value as a double-double (hi, lo)
with hi = the double nearest the exact value and lo = the double nearest the rest.

Computed with mpmath at 200 bits. The crate does not run this script: its tests
check every entry against the platform's libm and against double-double series of
their own (trig.rs, `tables_*` tests). Run from the repository root:

    python3 tools/gen_trig_tables.py
"""
import subprocess

import mpmath

mpmath.mp.prec = 200
OUT = "crates/scara3d/src/kinematics/trig_tables.rs"


def split(v):
    if abs(v) < mpmath.mpf(10) ** -50:  # sin(π), cos(π/2), ...: exactly 0
        v = mpmath.mpf(0)
    hi = float(v)
    return hi, float(v - mpmath.mpf(hi))


def lit(v):
    # repr is the shortest decimal that reads back as the same double.
    s = repr(v)
    return s if ("e" in s or "." in s) else s + ".0"


def cody_waite_part(v, bits):
    m, e = mpmath.frexp(v)
    return float(mpmath.ldexp(mpmath.nint(mpmath.ldexp(m, bits)), e - bits))


lines = [
    "//! Tables of the fast sin/cos (`super::trig`), written by",
    "//! `tools/gen_trig_tables.py` (mpmath, 200 bits): do not edit by hand. Each value is",
    "//! a double-double: hi is the double nearest the exact value, lo the double nearest",
    "//! the rest. Checked entry by entry in `trig`'s tests.",
    "",
    "/// [sin hi, cos hi, sin lo, cos lo] of k · 2π/256 for k = 0..256.",
    "#[rustfmt::skip]",
    "#[allow(clippy::approx_constant, reason = \"the table's digits, of 1/√2 among others\")]",
    "pub(super) const SIN_COS: [[f64; 4]; 256] = [",
]
for k in range(256):
    x = mpmath.mpf(k) * 2 * mpmath.pi / 256
    sh, sl = split(mpmath.sin(x))
    ch, cl = split(mpmath.cos(x))
    lines.append("    [%s, %s, %s, %s]," % (lit(sh), lit(ch), lit(sl), lit(cl)))
lines.append("];")
lines.append("")
h = 2 * mpmath.pi / 256
h1 = cody_waite_part(h, 32)
h2 = cody_waite_part(h - h1, 32)
h3 = float(h - h1 - h2)
lines.append("/// 2π/256 in three parts (Cody–Waite): the first two of 32 significant bits, so")
lines.append("/// that k times either is exact for |k| < 2²¹; their sum is 2π/256 to about 2⁻¹²⁰.")
lines.append("#[rustfmt::skip]")
lines.append("pub(super) const STEP: [f64; 3] = [%s, %s, %s];" % (lit(h1), lit(h2), lit(h3)))
lines.append("/// 256/(2π), rounded.")
lines.append("pub(super) const INV_STEP: f64 = %s;" % lit(float(256 / (2 * mpmath.pi))))
open(OUT, "w").write("\n".join(lines) + "\n")
subprocess.run(["rustfmt", "--edition", "2024", OUT], check=True)
