"""How much slower this build runs than the default one, for the system tests that run the
pipeline on the wall clock (COOPERRISK_TEST_SLOWDOWN; the asan test preset sets it).

Such a test runs its world at real_time_factor 1 / SLOWDOWN, so that every node has
SLOWDOWN times the wall time per tick and the deadlines that are in sim time (a planner's
max_input_age_s, fusion's agent_timeout_s) mean what they mean at full speed; its own
wall-time limits (waits, run lengths) are stretched by the same factor with `wall()`.
At 1 (every other build) nothing changes."""
import os
import sys


def _read():
    text = os.environ.get("COOPERRISK_TEST_SLOWDOWN", "1")
    try:
        value = float(text)
    except ValueError:
        sys.exit(f"COOPERRISK_TEST_SLOWDOWN={text!r}: expected a number >= 1")
    if not value >= 1.0:
        sys.exit(f"COOPERRISK_TEST_SLOWDOWN={text!r}: expected a number >= 1")
    return value


SLOWDOWN = _read()
REAL_TIME_FACTOR = 1.0 / SLOWDOWN


def wall(seconds):
    """A wall-time limit of the default build, stretched for this one."""
    return seconds * SLOWDOWN


def announce():
    """Says so in the test's output when the limits are stretched."""
    if SLOWDOWN != 1.0:
        print(f"COOPERRISK_TEST_SLOWDOWN={SLOWDOWN:g}: the world at real_time_factor "
              f"{REAL_TIME_FACTOR:.3g}, wall-time limits x {SLOWDOWN:g}")
