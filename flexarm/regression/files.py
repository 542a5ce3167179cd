"""Files replaced whole: a reader sees the old file or the new one, never a part of it.

Every output of flexarm (NetCDF, SVG, HTML, JSON, CSV) is written to a temporary file in the
target's own folder, flushed to disk and renamed over the target (:func:`os.replace`: atomic
on a POSIX file system, NFS included, because both names are in one folder). So a job of a
cluster run that reads a file another job wrote, a browser that opens the report, or a
rerun after a killed job never finds half a file. The temporary name is unique (two writers
never share one); when writing fails it is removed and the target is left as it was. The
new file gets the mode a plain ``open`` gives (0666 less the umask), not the 0600 of
:func:`tempfile.mkstemp`, so that the members of a group read the results on a shared
file system.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["replacing", "atomic_write"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: Mode of a new file: what ``open(path, "w")`` would give under this process's umask.
FILE_MODE = 0o666 & ~_umask()


@contextlib.contextmanager
def replacing(path):
    """Context manager: a temporary path beside ``path``, renamed to ``path`` on success.

    For writers that take a file name (``Dataset.to_netcdf``, ``Figure.savefig``)::

        with replacing("results/figures/x.nc") as tmp:
            ds.to_netcdf(tmp)

    Parameters
    ----------
    path : str or path-like
        The target. Its folder is created if needed.

    Yields
    ------
    pathlib.Path
        An empty file ``.<name>.<random>.tmp`` in the target's folder. When the block
        raises, it is removed and the target is untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.chmod(tmp, FILE_MODE)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def atomic_write(path, data: str | bytes, encoding: str = "utf-8") -> Path:
    """Write ``data`` to ``path`` through :func:`replacing`; text is encoded with ``encoding``.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    if isinstance(data, str):
        data = data.encode(encoding)
    with replacing(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
