"""A progress bar on stderr for long runs."""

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
