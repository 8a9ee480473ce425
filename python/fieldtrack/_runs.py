"""Runs as Python structures: Run, read_run, and the samples.csv schema from the C++ table."""

import csv
import io
import json
import os

import numpy as np

from . import _core

#: The columns of samples.csv as (name, unit, meaning, format), from the table the C++ writer uses.
SAMPLE_COLUMNS = tuple(_core.sample_columns())
_FORMATS = {name: fmt for name, _unit, _meaning, fmt in SAMPLE_COLUMNS}


def _column_doc():
    lines = []
    for name, unit, meaning, _fmt in SAMPLE_COLUMNS:
        lines.append("    %s [%s]: %s" % (name, unit if unit else "-", meaning))
    return "\n".join(lines)


def _parse_table(text, formats):
    """A CSV text as {column: NumPy array}; the types follow `formats` (float where unknown)."""
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        raise ValueError("empty CSV: no header")
    header, body = rows[0], rows[1:]
    for number, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise ValueError("line %d: %d fields, the header has %d" % (number, len(row), len(header)))
    columns = list(zip(*body)) if body else [() for _ in header]
    out = {}
    for name, values in zip(header, columns):
        fmt = formats.get(name, "real")
        if fmt == "segment":
            out[name] = np.array(values, dtype=str)
        elif fmt == "int":
            out[name] = np.array([int(v) for v in values], dtype=np.int64)
        else:
            out[name] = np.array([float(v) for v in values], dtype=np.float64)
    return out


class Run:
    """One closed-loop run: what its run directory holds, as Python structures.

    samples: dict of NumPy arrays, one per column of samples.csv, with exactly the values the
        file holds (10 significant digits; integer columns as int64, segment as str):
{columns}
    summary: the summary.json dict.
    timing: dict of NumPy arrays, the wall-clock phase times of timing.csv [us].
    directory: the run directory it was written to or read from, or None.
    """

    def __init__(self, samples, summary, timing, directory=None):
        self.samples = samples
        self.summary = summary
        self.timing = timing
        self.directory = directory

    @classmethod
    def _from_texts(cls, texts, directory=None):
        return cls(
            _parse_table(texts["samples_csv"], _FORMATS),
            json.loads(texts["summary_json"]),
            _parse_table(texts["timing_csv"], {}),
            directory,
        )

    def to_pandas(self):
        """samples as a pandas DataFrame (needs python3-pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Run.to_pandas() needs pandas (Debian: python3-pandas)") from e
        return pandas.DataFrame(self.samples)

    def __repr__(self):
        tracking = self.summary.get("tracking", {}).get("time_error_true_m", {}).get("all", {})
        return "<fieldtrack.Run %s/%s, %d samples, mean true error %s m>" % (
            self.summary.get("estimator"),
            self.summary.get("controller"),
            self.summary.get("samples", 0),
            tracking.get("mean"),
        )


Run.__doc__ = Run.__doc__.format(columns=_column_doc())


def read_run(directory):
    """Loads a run directory (written by fieldtrack.run or by `fieldtrack run`) into a Run."""
    directory = os.fspath(directory)
    texts = {}
    # summary.json first: it is written last, so its presence marks a complete run.
    for key, name in (("summary_json", "summary.json"), ("samples_csv", "samples.csv"),
                      ("timing_csv", "timing.csv")):
        path = os.path.join(directory, name)
        try:
            with open(path, encoding="utf-8") as f:
                texts[key] = f.read()
        except FileNotFoundError:
            raise FileNotFoundError("%s: not a complete run directory (no %s)" % (directory, name)) from None
    try:
        return Run._from_texts(texts, directory)
    except ValueError as e:
        raise ValueError("%s: %s" % (directory, e)) from None
