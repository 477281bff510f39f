"""A progress bar on stderr for long runs, and the step counter that reports to it."""

from __future__ import annotations

import sys


def print_progress(label: str):
    """A progress callback drawing a bar on stderr."""
    def show(fraction: float) -> None:
        n = int(30 * fraction)
        sys.stderr.write(f"\r  {label} [{'#' * n}{'.' * (30 - n)}] {100 * fraction:5.1f} %")
        if fraction >= 0.999:
            sys.stderr.write("\n")
        sys.stderr.flush()
    return show


#: A simulation reports its progress every this many steps.
PROGRESS_EVERY = 100


def steps_with_progress(steps: int, progress=None):
    """The step indices 0 .. steps - 1, reporting to `progress` (None: silent) as they go.

    `progress` gets the fraction done every `PROGRESS_EVERY` steps and 1.0 once the loop ends
    (also when the caller's loop breaks early).
    """
    try:
        for i in range(steps):
            yield i
            if progress is not None and i % PROGRESS_EVERY == 0:
                progress(i / steps)
    finally:
        if progress is not None:
            progress(1.0)
