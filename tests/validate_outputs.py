#!/usr/bin/python3
"""Validates hopslope result files against docs/schema/ (Debian's python3-jsonschema).

  validate_outputs.py SCHEMA_DIR FILE...   exit 0 when every file is valid, 1 otherwise

Which schema a file follows is decided by its name: run.json (hopslope-run-1), runs.json
(hopslope-runs-1), paper.json (hopslope-paper-1), sweep.json (hopslope-sweep-1, the
manifest), summary.csv (hopslope-summary-1), trajectory.csv and traj_*.csv
(hopslope-trajectory-1), a sweep's results.csv (hopslope-sweep-results-1), trajectory.h5 and
traj_*.h5 (hopslope-trajectory-hdf5-1: read with h5py into {attributes, datasets: {name:
{dtype, unit, rows}}}, every dataset the same number of rows), bench's throughput.csv, machine.csv and accuracy.csv
(hopslope-bench-*-1), tolerance.json (hopslope-tolerance-1) and tolerance.csv
(hopslope-tolerance-results-1), a Monte Carlo sweep's monte_carlo.csv (hopslope-monte-carlo-1).
A CSV must open with its
provenance lines ("# key: value", schema first and naming its schema) and spell every
boolean 0/1. A JSON file that carries a provenance block must name that schema
in it. A CSV row is validated as an object of the header's column names to its text fields.
Prints one line per file: "ok FILE (SCHEMA)" or "INVALID FILE (SCHEMA): reason".
"""
import csv
import json
import os
import sys

import jsonschema


def csv_lines(f):
    """The lines of a hopslope CSV after its leading '# key: value' provenance lines."""
    lead = True
    for line in f:
        if lead and line.startswith("#"):
            continue
        lead = False
        yield line


def schema_of(name):
    if name in ("run.json", "runs.json", "paper.json", "sweep.json"):
        return {"run.json": "hopslope-run-1", "runs.json": "hopslope-runs-1", "paper.json": "hopslope-paper-1",
                "sweep.json": "hopslope-sweep-1"}[name]
    if name == "summary.csv":
        return "hopslope-summary-1"
    if name in ("throughput.csv", "machine.csv", "accuracy.csv"):
        return "hopslope-bench-" + name[:-4] + "-1"
    if name == "monte_carlo.csv":
        return "hopslope-monte-carlo-1"
    if name == "tolerance.json":
        return "hopslope-tolerance-1"
    if name == "tolerance.csv":
        return "hopslope-tolerance-results-1"
    if name == "results.csv":
        return "hopslope-sweep-results-1"
    if name == "trajectory.csv" or (name.startswith("traj_") and name.endswith(".csv")):
        return "hopslope-trajectory-1"
    if name == "trajectory.h5" or (name.startswith("traj_") and name.endswith(".h5")):
        return "hopslope-trajectory-hdf5-1"
    return None


def hdf5_document(path):
    """An HDF5 trajectory as the object its schema describes (h5py, Debian python3-h5py)."""
    import h5py

    def text(v):
        return v.decode() if isinstance(v, bytes) else v
    with h5py.File(path, "r") as f:
        attrs = {}
        for k, v in f.attrs.items():
            attrs[k] = [text(x) for x in v.tolist()] if hasattr(v, "tolist") and not isinstance(v, (str, bytes)) else text(v)
        datasets = {}
        for k, d in f.items():
            if not isinstance(d, h5py.Dataset):
                raise ValueError(f"{k} is not a dataset")
            datasets[k] = {"dtype": str(d.dtype), "unit": text(d.attrs.get("unit", "")), "rows": int(d.shape[0]) if d.ndim == 1 else -1}
    rows = {v["rows"] for v in datasets.values()}
    if len(rows) > 1:
        raise ValueError(f"datasets of different lengths: {sorted(rows)}")
    return {"attributes": attrs, "datasets": datasets}


def main():
    sdir, files = sys.argv[1], sys.argv[2:]
    store = {}
    for n in os.listdir(sdir):
        if n.endswith(".schema.json"):
            with open(os.path.join(sdir, n)) as f:
                s = json.load(f)
            store[s["$id"]] = s
    bad = 0
    for path in files:
        sid = schema_of(os.path.basename(path))
        if sid is None or sid not in store:
            print(f"INVALID {path}: no schema for this file ({sid})")
            bad += 1
            continue
        schema = store[sid]
        resolver = jsonschema.RefResolver(base_uri="", referrer=schema, store=store)
        v = jsonschema.Draft202012Validator(schema, resolver=resolver)
        try:
            if path.endswith(".csv"):
                with open(path, newline="") as f:
                    prov = {}
                    for line in f:
                        if not line.startswith("#"):
                            break
                        k, sep, val = line[1:].rstrip("\r\n").lstrip(" ").partition(": ")
                        if not sep:
                            raise jsonschema.ValidationError(f"provenance line without 'key: value': {line!r}")
                        prov[k] = val
                    f.seek(0)
                    rows = list(csv.DictReader(csv_lines(f)))
                # Every CSV opens with its provenance: the schema id first, the version, the
                # commit; all but a sweep's results.csv also the date, host and command line.
                need = ["schema", "hopslope_version", "commit"]
                if sid not in ("hopslope-sweep-results-1", "hopslope-monte-carlo-1"):
                    need += ["date_utc", "host", "command"]
                for k in need:
                    if k not in prov:
                        raise jsonschema.ValidationError(f"no provenance line '# {k}: ...'")
                if next(iter(prov)) != "schema" or prov["schema"] != sid:
                    raise jsonschema.ValidationError(f"provenance schema {prov.get('schema')!r} first, expected {sid!r}")
                if not rows:
                    raise jsonschema.ValidationError("no rows")
                for i, row in enumerate(rows):
                    # One boolean encoding in every CSV: 0/1, never true/false.
                    for k, val in row.items():
                        if isinstance(val, str) and val.strip().lower() in ("true", "false"):
                            raise jsonschema.ValidationError(f"row {i + 2}: {k} is {val!r} (booleans are 0/1)")
                    err = jsonschema.exceptions.best_match(v.iter_errors(row))
                    if err is not None:
                        raise jsonschema.ValidationError(f"row {i + 2}: {err.message}")
            else:
                if path.endswith(".h5"):
                    doc = hdf5_document(path)
                else:
                    with open(path) as f:
                        doc = json.load(f)
                err = jsonschema.exceptions.best_match(v.iter_errors(doc))
                if err is not None:
                    raise jsonschema.ValidationError(f"{'/'.join(map(str, err.absolute_path))}: {err.message}")
            print(f"ok {path} ({sid})")
        except (jsonschema.ValidationError, ValueError, OSError) as e:
            print(f"INVALID {path} ({sid}): {getattr(e, 'message', e)}")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
