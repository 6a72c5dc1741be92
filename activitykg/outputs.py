"""Output files: checked before any work, written under temporary names, moved into place only on success.

Every file a command writes (fluent tables, exports and their tf streams, plots, evaluations, the
ontology) goes through :func:`written`: the writer writes to a temporary name beside the output (same
folder, so the move is a rename on one file system; same suffix, so writers that read the format
from it still do), and only when the whole block succeeds is each temporary file renamed onto its
output (``os.replace``: a reader sees the old file or the new one, never a part). If anything fails,
the temporary files are removed and the outputs are as they were: a failed ``export --tf`` leaves
neither a NEEM nor an empty ``.tf.json``.

:func:`checked_output` is the check a command makes before its work, so that a missing folder is one
line at once rather than a traceback after minutes of grounding.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from activitykg.errors import ConfigError


def checked_output(path: Path, option: str, suffixes: tuple[str, ...] = ()) -> Path:
    """``path`` if a file can be written there: not a folder, in an existing folder this process may
    write to, with one of ``suffixes`` (when given); a :class:`ConfigError` naming ``option`` otherwise."""
    path = Path(path)
    if suffixes and path.suffix.lower() not in suffixes:
        raise ConfigError(f"{option}: {path} has suffix {path.suffix!r} (expected {' or '.join(suffixes)})")
    if path.is_dir():
        raise ConfigError(f"{option}: {path} is a folder (give a file name)")
    folder = path.parent
    if not folder.is_dir():
        raise ConfigError(f"{option}: {path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ConfigError(f"{option}: {path}: the folder {folder} is not writable")
    return path


def _temporary(path: Path) -> Path:
    return path.with_name(f".{path.stem}.{os.urandom(4).hex()}.partial{path.suffix}")


@contextmanager
def written(*paths: Path) -> Iterator[tuple[Path, ...]]:
    """Temporary names for ``paths``, renamed onto them when the block ends without an exception.

    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> with written(folder / "a.txt") as (a,):
    ...     _ = a.write_text("new")
    >>> (folder / "a.txt").read_text()
    'new'
    >>> try:
    ...     with written(folder / "a.txt") as (a,):
    ...         _ = a.write_text("half")
    ...         raise OSError("disk full")
    ... except OSError:
    ...     pass
    >>> (folder / "a.txt").read_text(), sorted(p.name for p in folder.iterdir())
    ('new', ['a.txt'])
    """
    temporary = tuple(_temporary(Path(p)) for p in paths)
    try:
        yield temporary
        for done, path in zip(temporary, paths, strict=True):
            os.replace(done, path)
    finally:
        for leftover in temporary:
            with contextlib.suppress(FileNotFoundError):
                leftover.unlink()


__all__ = ["checked_output", "written"]
