#!/usr/bin/python3
"""Reader of fc_node's controller log (controller_log.csv, columns in docs/flight-log.md),
and its merge with the plant's truth by sample time.

  tools/controller_log.py LOG.csv                 prints rows, time span, counters at the end
  tools/controller_log.py --merge SIL_DIR         rewrites SIL_DIR's run CSV (see merge())

As a module: read(path) -> (columns, rows) with every value a float (counters included).
"""
import csv
import json
import os
import sys

NAME = "controller_log.csv"
# Columns of sil::FlightLog the plant process cannot produce: it does not know the
# controller's attitude command or disturbance estimate. The merge takes them from the
# controller log or leaves them out, never writes them as zeros.
PLANT_UNKNOWN = ("phi_ref_rad", "theta_ref_rad", "psi_ref_rad", "fdx_est_N", "fdy_est_N", "fdz_est_N")
# Controller-log column -> run-CSV column with the in-process run's meaning (sil::FlightLog:
# *_ref_rad is the attitude command after the command filter, fd*_est_N the HDO estimate).
SAME_MEANING = {"phi_cmd_rad": "phi_ref_rad", "theta_cmd_rad": "theta_ref_rad", "psi_cmd_rad": "psi_ref_rad",
                "fdx_est_N": "fdx_est_N", "fdy_est_N": "fdy_est_N", "fdz_est_N": "fdz_est_N"}
KEYS = ("sample_time_us", "flight_tick", "t_s")


def read(path):
    """(column names, list of rows as tuples of float). Raises ValueError on a malformed file."""
    columns, rows = read_text(path)
    return columns, [tuple(float(v) for v in row) for row in rows]


def read_text(path):
    """(column names, list of rows as lists of the file's strings), checked like read()."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        try:
            columns = next(r)
        except StopIteration:
            raise ValueError(f"{path}: empty (no header)")
        if tuple(columns[:3]) != KEYS:
            raise ValueError(f"{path}: not a controller log (first columns {columns[:3]})")
        rows = []
        for n, row in enumerate(r, start=2):
            if len(row) != len(columns):
                raise ValueError(f"{path}:{n}: {len(row)} fields, header has {len(columns)}")
            float(row[0])  # a non-number raises ValueError
            rows.append(row)
    return columns, rows


def by_sample_time(path):
    """(columns, {sample_time_us (int): {column: the file's text}})."""
    columns, rows = read_text(path)
    return columns, {int(row[0]): dict(zip(columns, row)) for row in rows}


def merge(sil_dir):
    """Rewrites the run CSV of SIL_DIR (named in plant_summary.json) with the controller's
    columns joined on the state's sample time: the plant's flight tick k was the sample sent
    at plant tick hold_ticks + k (plant_node.json), i.e. sample time (hold_ticks + k) x 1 ms.
    Columns the plant cannot produce come from the controller log or are dropped. Returns
    (rows of the run CSV, rows matched with a controller record, columns added)."""
    summary = json.load(open(os.path.join(sil_dir, "plant_summary.json")))
    csv_name = summary["runs"][0].get("csv")
    if not csv_name:
        return 0, 0, []
    path = os.path.join(sil_dir, csv_name)
    hold_ticks = int(json.load(open(os.path.join(sil_dir, "plant_node.json")))["hold_ticks"])
    log_path = os.path.join(sil_dir, NAME)
    log_columns, records = by_sample_time(log_path) if os.path.isfile(log_path) else ([], {})
    added = [SAME_MEANING.get(c, "fc_" + c) for c in log_columns if c not in KEYS]
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        plant_columns = [c for c in reader.fieldnames if c not in PLANT_UNKNOWN]
        rows = list(reader)
    matched = 0
    out_columns = plant_columns + (["sample_time_us"] + added if records else [])
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(out_columns)
        for row in rows:
            out = [row[c] for c in plant_columns]
            if records:
                sample_time_us = (hold_ticks + round(float(row["t_s"]) * 1000)) * 1000
                rec = records.get(sample_time_us)
                out.append(str(sample_time_us))
                if rec is not None:
                    matched += 1
                    out += [rec[c] for c in log_columns if c not in KEYS]
                else:
                    out += [""] * len(added)  # no record for this tick: a gap, not a value
            w.writerow(out)
    os.replace(tmp, path)
    return len(rows), matched, added


def main(argv):
    if len(argv) == 3 and argv[1] == "--merge":
        n, matched, added = merge(argv[2])
        print(f"controller_log: {matched} of {n} rows joined, {len(added)} columns added")
        return 0 if n == 0 or matched > 0 else 1
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    columns, rows = read(argv[1])
    if not rows:
        print(f"{argv[1]}: header only, no records")
        return 1
    last = dict(zip(columns, rows[-1]))
    print(f"{argv[1]}: {len(rows)} records, t = {rows[0][2]:.3f} .. {rows[-1][2]:.3f} s, sample time "
          f"{int(rows[0][0])} .. {int(rows[-1][0])} us")
    print("counters at the end: " + ", ".join(f"{c}={int(last[c])}" for c in columns[-9:]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
