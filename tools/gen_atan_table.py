#!/usr/bin/python3
"""Prints the table of core/src/leg_atan2.cpp: atan(k/64) for k = 0..64 as double-double
(hi = the double nearest the value, lo = the double nearest the rest), and pi/2 and pi
in the same form, from Python's decimal module at 90 significant digits.

    /usr/bin/python3 tools/gen_atan_table.py
"""
from decimal import Decimal, getcontext

getcontext().prec = 90


def atan(x):
    # Halve the argument four times, atan(x) = 2 atan(x / (1 + sqrt(1 + x^2))), then sum
    # the Taylor series until a term is below 1e-85.
    m = 1
    for _ in range(4):
        x = x / (1 + (1 + x * x).sqrt())
        m *= 2
    s, term, k, x2 = Decimal(0), x, 0, x * x
    while True:
        t = term / (2 * k + 1)
        if abs(t) < Decimal(10) ** -85:
            break
        s += t if k % 2 == 0 else -t
        term *= x2
        k += 1
    return m * s


def dd(v):
    hi = float(v)  # Decimal -> float rounds to nearest
    return hi, float(v - Decimal(hi))


for k in range(65):
    hi, lo = dd(atan(Decimal(k) / 64))
    print(f"    {{{hi.hex()}, {lo.hex()}}},  // atan({k}/64)")
pi = 4 * atan(Decimal(1))
for name, v in (("pi/2", pi / 2), ("pi", pi)):
    hi, lo = dd(v)
    print(f"// {name}: {hi.hex()} + {lo.hex()}")
