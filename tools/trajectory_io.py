"""Reads a trajectory file of a hopslope result folder: CSV (traj_*.csv, trajectory.csv) or
HDF5 (traj_*.h5, trajectory.h5, written with --trajectory-format hdf5: one dataset per CSV
column, same names and values). HDF5 needs h5py (Debian python3-h5py); without it a clear
SystemExit names the package, so the plot step fails with a note and the data stay published.
"""
import csv


def csv_lines(f):
    """The lines of a hopslope CSV after its leading '# key: value' provenance lines."""
    lead = True
    for line in f:
        if lead and line.startswith("#"):
            continue
        lead = False
        yield line

TRAJECTORY_GLOBS = ("traj_*.csv", "traj_*.h5")


def is_hdf5(path):
    return str(path).endswith(".h5")


def columns(path):
    """(column names in file order, {name: list of floats})."""
    if not is_hdf5(path):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(csv_lines(f)))
        if not rows:
            return [], {}
        names = list(rows[0].keys())
        return names, {k: [float(r[k]) for r in rows] for k in names}
    try:
        import h5py  # noqa: PLC0415 (only for HDF5 folders)
    except ImportError:
        raise SystemExit(f"{path}: reading HDF5 trajectories needs h5py (Debian python3-h5py; ./setup.sh installs it)")
    with h5py.File(path, "r") as f:
        names = [n for n in f.keys()]
        # The CSV's column order: the datasets are listed by name, so take the order of
        # the CSV header the writer documents; any other dataset follows.
        order = ["t_s", "body_x_m", "body_z_m", "foot_x_m", "foot_z_m", "body_vx_m_s", "body_vz_m_s",
                 "leg_angle_deg", "stance", "force_x_N", "force_z_N", "normal_force_N", "drift_m", "body_y_m",
                 "foot_y_m", "body_vy_m_s", "force_y_N", "drift_across_m"]
        names = [n for n in order if n in names] + sorted(n for n in names if n not in order)
        data = {n: [float(v) for v in f[n][()]] for n in names}
    return names, data


def rows(path):
    """(header, rows as lists of floats or strings) in the CSV's column order."""
    if not is_hdf5(path):
        with open(path, newline="") as f:
            r = csv.reader(csv_lines(f))
            head = next(r)
            return head, [row for row in r if row]
    names, data = columns(path)
    n = len(data[names[0]]) if names else 0
    return names, [[data[k][i] for k in names] for i in range(n)]
