"""The report's fixed number formats and Markdown tables: every section writes through these, so
the same figures give the same text."""
from __future__ import annotations

import csv
import io
from pathlib import Path

from .paths import write_text_atomically


def s(x) -> str:
    """Seconds (and other times) in one fixed format."""
    return "-" if x is None else f"{x:.4g}"


def pct(x, signed=True) -> str:
    return "-" if x is None else (f"{x:+.1f}%" if signed else f"{x:.1f}%")


def num(x) -> str:
    return "-" if x is None else f"{x:,}"


def md_table(headers: list, rows: list) -> list:
    out = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def write_csv(path: Path, headers: list, rows: list):
    text = io.StringIO()
    w = csv.writer(text, lineterminator="\n")
    w.writerow(headers)
    w.writerows(rows)
    write_text_atomically(path, text.getvalue())
