"""Where mixwet finds its bundled data.

An installed mixwet carries them inside the package, as ``mixwet/_data`` (``pyproject.toml``
maps the repository's ``data/`` folder there), read through :mod:`importlib.resources`; a
source checkout reads ``data/`` at the top of the repository. The environment variable
``MIXWET_DATA`` names another folder and overrides both.
"""

from __future__ import annotations

import os
from importlib.resources import files
from importlib.resources.abc import Traversable
from pathlib import Path

from .errors import DataFileError

__all__ = ["data_dir", "data_file", "read_data_text"]


def data_dir() -> Traversable:
    """Folder of the bundled data sets (a :class:`pathlib.Path` unless mixwet is imported
    from a zip archive).

    Examples
    --------
    >>> data_dir().joinpath("substrates.csv").is_file()
    True
    """
    env = os.environ.get("MIXWET_DATA")
    if env:
        return Path(env)
    packaged = files(__package__).joinpath("_data")
    if packaged.is_dir():
        return packaged
    checkout = Path(__file__).resolve().parent.parent / "data"
    # neither: name the installed location in the errors, where a wheel puts the files
    return checkout if checkout.is_dir() else packaged


def data_file(*parts: str) -> Traversable:
    """The bundled data file ``data/<parts>``.

    Raises
    ------
    mixwet.errors.DataFileError
        If the file is missing; the message names the path that was looked for.

    Examples
    --------
    >>> data_file("measured", "vazquez1995-methanol-water.csv").name
    'vazquez1995-methanol-water.csv'
    """
    path = data_dir().joinpath(*parts)
    if not path.is_file():
        raise DataFileError(path, "missing file")
    return path


def read_data_text(*parts: str) -> tuple[Traversable, str]:
    """The path and the UTF-8 text of the bundled data file ``data/<parts>``.

    Raises
    ------
    mixwet.errors.DataFileError
        If the file is missing, unreadable or not UTF-8 text; the message names the file.

    Examples
    --------
    >>> path, text = read_data_text("substrates.csv")
    >>> text.startswith("name,")
    True
    """
    path = data_file(*parts)
    try:
        return path, path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise DataFileError(path, f"unreadable ({getattr(e, 'strerror', None) or e})") from None
