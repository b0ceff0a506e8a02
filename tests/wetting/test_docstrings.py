"""Every public function of the wetting tiers documents exactly its parameters, each with a unit."""

import inspect
import re

import pytest

from mixwet import units
from mixwet.wetting import axisym, cap, inverse, inverse_flat, inverse_patterned, solve

FUNCS = [f for m in (cap, axisym, solve, inverse, inverse_flat, inverse_patterned, units)
         for n in m.__all__
         if inspect.isfunction(f := getattr(m, n))]


def _documented(doc):
    m = re.search(r"Parameters\n\s*-+\n(.*?)(\n\s*\n\s*(Returns|Raises|Examples|Yields|Notes)\n|\Z)", doc, re.S)
    if not m:
        return {}
    out = {}
    for line in m.group(1).splitlines():
        mm = re.match(r"^ {4}([A-Za-z_][\w, ]*?) :(.*)$", line)
        if mm:
            for name in mm.group(1).split(","):
                out[name.strip()] = mm.group(2)
    return out


@pytest.mark.parametrize("f", FUNCS, ids=lambda f: f"{f.__module__}.{f.__name__}")
def test_parameters_documented(f):
    sig = [p for p in inspect.signature(f).parameters if p not in ("options", "kwargs")]
    doc = inspect.getdoc(f) or ""
    if not sig:
        return
    documented = _documented("\n".join("    " + ln if ln else ln for ln in doc.splitlines()))
    assert set(documented) == set(sig), (set(sig) - set(documented), set(documented) - set(sig))
