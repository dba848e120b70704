"""Atomic file writing, shared by every writer of ppbook (maps, parameters, animations)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def atomic_write(path, write, *, suffix: str = ".tmp") -> Path:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then rename it into place.

    A reader never sees a half-written file, and a failure leaves any old file untouched.
    ``suffix`` is the temporary file's ending (writers that infer the format from it, such as
    Pillow's, need the real one). Parent folders are created. Returns ``path``.

    Parameters
    ----------
    path : str or path-like
        Destination file.
    write : callable
        ``write(tmp_path)`` writes the content to a temporary file in the same folder.
    suffix : str
        Suffix of the temporary file (some writers choose the format from it).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        write(Path(tmp))
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the usual file mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
