"""Tables of the reports: number formats, Markdown tables, CSV files."""
import csv
import math
import os

import numpy as np


def fmt(x):
    """A number for a CSV file: 6 significant figures, integers as such, nan."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "nan"
    if isinstance(x, (int, np.integer)) or (isinstance(x, float) and x.is_integer() and abs(x) >= 1000):
        return "%d" % x
    return "%.6g" % x


def short(x):
    """A number for a page: 3 significant figures; – for none or nan."""
    if x is None or math.isnan(x):
        return "–"
    if abs(x) >= 1000:
        return "%d" % round(x)
    return "%.3g" % x


def signed(x):
    """A difference for a page: short() with its sign."""
    if x is None or math.isnan(x):
        return "–"
    return ("+" if x >= 0 else "") + (("%d" % round(x)) if abs(x) >= 1000 else "%.3g" % x)


def markdown_table(header, rows):
    """The lines of a Markdown table: a header row, the rule, one line a row
    (cells are written as given, str() of each)."""
    lines = ["| " + " | ".join(str(h) for h in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def read_csv(path):
    """A CSV file with a header as a list of dicts (strings); lines starting
    with # are comments."""
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def write_csv(path, rows, header=None, lineterminator="\r\n"):
    """Rows to a CSV file, atomically (written beside it, then renamed).
    rows: dicts (header: their keys, or `header`) or sequences (then
    `header` is required)."""
    rows = list(rows)
    tmp = path + ".part"
    with open(tmp, "w", newline="") as f:
        if rows and isinstance(rows[0], dict):
            w = csv.DictWriter(f, fieldnames=list(header or rows[0]), lineterminator=lineterminator)
            w.writeheader()
            w.writerows(rows)
        else:
            w = csv.writer(f, lineterminator=lineterminator)
            w.writerow(header)
            w.writerows(rows)
    os.replace(tmp, path)
