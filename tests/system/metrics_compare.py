"""Shared by the system tests that compare two metrics.json rows (a live run and its
recording, a run in one process and the same run across processes)."""
import math


def compare_rows(a, b, where, skip, problems):
    """Appends to `problems` every key of row `a` (but `skip`) whose value in `b` differs:
    numbers beyond 1e-9 relative, anything else at all; nested objects key by key."""
    for key, value in a.items():
        if key in skip:
            continue
        other = b.get(key, "<missing>")
        if isinstance(value, float) and isinstance(other, (int, float)):
            if not math.isclose(value, other, rel_tol=1e-9, abs_tol=1e-12):
                problems.append(f"{where}: {key} = {other}, expected {value}")
        elif isinstance(value, dict) and isinstance(other, dict):
            compare_rows(value, other, f"{where}.{key}", set(), problems)
        elif value != other:
            problems.append(f"{where}: {key} = {other!r}, expected {value!r}")
