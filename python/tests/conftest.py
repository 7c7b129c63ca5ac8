"""Shared helpers of the Python tests: the command line beside the module, and a bitwise
comparison of JSON values (floats by their bits, never approximately)."""

import json
import math
import os
import struct
import subprocess

import pytest

CLI = os.environ.get("HOPSLOPE_CLI", "")
SOURCE_DIR = os.environ.get("HOPSLOPE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def cli(*args, check=True):
    """Runs the command line (an argument vector, no shell); returns the CompletedProcess."""
    if not CLI:
        pytest.skip("HOPSLOPE_CLI is not set (ctest sets it)")
    p = subprocess.run([CLI, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"hopslope {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def cli_json(*args):
    return json.loads(cli(*args).stdout)


def bits(x):
    return struct.pack("<d", x).hex()


def assert_same_bits(a, b, path="$"):
    """Equal JSON values: the same types, the same keys in the same order, floats with the
    same bits (NaN included), integers and strings equal."""
    assert type(a) is type(b), f"{path}: {type(a).__name__} != {type(b).__name__} ({a!r} vs {b!r})"
    if isinstance(a, dict):
        assert list(a.keys()) == list(b.keys()), f"{path}: keys differ: {sorted(set(a) ^ set(b))}"
        for k in a:
            assert_same_bits(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{path}: lengths {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same_bits(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert bits(a) == bits(b), f"{path}: {a!r} ({bits(a)}) != {b!r} ({bits(b)})"
        assert repr(a) == repr(b) or (math.isnan(a) and math.isnan(b))
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


def without(d, keys):
    return {k: v for k, v in d.items() if k not in keys}
