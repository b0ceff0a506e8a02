"""Loader of the constants cache ``data/constants.json`` (built by ``data/build_constants.py``).

Reading this JSON costs about a millisecond, against about 3 s for thermo's
``ChemicalConstantsPackage.from_IDs`` on a cold process: the defaults (water, methanol,
ethanol) never import thermo or chemicals.
"""

from __future__ import annotations

import json
from functools import lru_cache

from .._paths import read_data_text
from ..errors import DataFileError

__all__ = ["constants", "cached_names", "cached_name"]


@lru_cache(maxsize=1)
def constants() -> dict:
    """The parsed constants cache (a dict; do not mutate)."""
    path, text = read_data_text("constants.json")
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise DataFileError(path, f"not valid JSON at line {e.lineno}: {e.msg} (rebuild it with "
                            "`python data/build_constants.py` in a source checkout)") from None


@lru_cache(maxsize=1)
def _alias_table() -> dict[str, str]:
    table = {}
    for name, entry in constants()["compounds"].items():
        table[name.lower()] = name
        for a in entry.get("aliases", ()):
            table[a.lower()] = name
    return table


def cached_names() -> list[str]:
    """Names of the compounds in the cache, e.g. ``['water', 'methanol', 'ethanol']``."""
    return list(constants()["compounds"])


def cached_name(compound: str) -> str | None:
    """Canonical cached name for a name, alias or CAS number, or None if not cached.

    Examples
    --------
    >>> cached_name("MeOH"), cached_name("64-17-5"), cached_name("toluene")
    ('methanol', 'ethanol', None)
    """
    if not isinstance(compound, str):
        return None
    return _alias_table().get(compound.strip().lower())
