"""Output paths checked before the work that fills them starts.

A command that plans for a minute and then finds it cannot write its figure has wasted the
minute; these checks run first and fail with one line naming the flag. Writability is tested by
creating (and removing) a file where the output will go, which is what the later write will do:
permission bits alone do not say whether root may write, nor whether the file system is read-only.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from .exceptions import ConfigError
from .validation import one_line, shown_path


def writable_file(path: str | os.PathLike, flag: str) -> Path:
    """The path of an output file that can be written (created, or replaced if it exists).

    Args:
        path: Where the file will be written.
        flag: How messages name it, e.g. ``"--plot"``.

    Raises:
        ConfigError: the path is a folder, its folder is missing or not a folder, or nothing can be
            written there.
    """
    p = Path(path)
    shown = shown_path(p)
    if str(path) == "" or p.is_dir():
        raise ConfigError(f"{flag} {shown}: is a folder, not a file name")
    parent = p.parent
    if not parent.exists():
        raise ConfigError(f"{flag} {shown}: the folder {shown_path(parent)} does not exist")
    if not parent.is_dir():
        raise ConfigError(f"{flag} {shown}: {shown_path(parent)} is not a folder")
    _probe(parent, flag, shown)
    if p.exists():
        try:
            with open(p, "r+b"):
                pass
        except OSError as exc:
            raise ConfigError(f"{flag} {shown}: cannot be overwritten ({one_line(exc.strerror or exc, 60)})") from None
    return p


def writable_folder(path: str | os.PathLike, flag: str) -> Path:
    """An output folder, created if missing, in which files can be written.

    Raises:
        ConfigError: the path is a file, the folder cannot be created, or nothing can be written in it.
    """
    p = Path(path)
    shown = shown_path(p)
    if p.exists() and not p.is_dir():
        raise ConfigError(f"{flag} {shown}: is a file, not a folder")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ConfigError(f"{flag} {shown}: the folder cannot be created ({one_line(exc.strerror or exc, 60)})") from None
    _probe(p, flag, shown)
    return p


def _probe(folder: Path, flag: str, shown: str) -> None:
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".mcwcm-write-check-"):
            pass
    except OSError as exc:
        raise ConfigError(f"{flag} {shown}: cannot write there ({one_line(exc.strerror or exc, 60)})") from None
