"""mixwet: wetting of volatile liquid mixtures.

Properties (pure and mixture surface tension, density, vapour pressure, solid-liquid
tension, contact angle) -> scene -> solver (spherical cap, axisymmetric Young-Laplace,
triangulated mesh) -> result -> analysis (ideal-vs-measured deviations).

Public names are imported lazily so that ``import mixwet`` and the CLI start fast;
``from mixwet import *`` resolves all of them.
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

# public name -> module that defines it
_API = {
    # errors
    "MixwetError": "mixwet.errors",
    "InputError": "mixwet.errors",
    "DataError": "mixwet.errors",
    "DataFileError": "mixwet.errors",
    "ConvergenceError": "mixwet.errors",
    "MixwetWarning": "mixwet.errors",
    # properties
    "mixture_properties": "mixwet.properties.query",
    "bubble_point": "mixwet.properties.volatility",
    "relative_volatility": "mixwet.properties.volatility",
    "fit_sigma": "mixwet.properties.fit",
    "wetting_inputs": "mixwet.properties.wetting_inputs",
    "mixture_sigma": "mixwet.properties.mixing",
    "pure_properties": "mixwet.properties.pure",
    "convert_composition": "mixwet.properties.composition",
    "load_measured": "mixwet.io.measured",
    "young_contact_angle": "mixwet.properties.interfacial",
    "gamma_sl": "mixwet.properties.interfacial",
    "load_substrate": "mixwet.properties.substrates",
    # wetting
    "Scene": "mixwet.wetting.scene",
    "Flat": "mixwet.wetting.substrate",
    "Striped": "mixwet.wetting.substrate",
    "Grooved": "mixwet.wetting.substrate",
    "DropResult": "mixwet.wetting.result",
    # scenes from the property layer (the builder above both)
    "scene_from_mixture": "mixwet.scenes",
    "substrate_geometry": "mixwet.scenes",
    "solve": "mixwet.wetting.solve",
    "solve_many": "mixwet.wetting.solve",
    "contact_angle_from_footprint": "mixwet.wetting.inverse",
    "solve_mesh": "mixwet.wetting.mesh",
    "write_fe": "mixwet.io.evolver",
    "export_mesh": "mixwet.io.meshexport",
    "render_drop": "mixwet.io.render",
    "FootprintResult": "mixwet.wetting.inverse",
    "PatternedFootprintResult": "mixwet.wetting.inverse",
    "cap_geometry": "mixwet.wetting.cap",
    "solve_cap": "mixwet.wetting.cap",
    "solve_axisym": "mixwet.wetting.axisym",
    # analysis
    "deviations": "mixwet.analysis.deviations",
    "run_deviations": "mixwet.analysis.deviations",
    "flag_anomalies": "mixwet.analysis.anomalies",
    "sweep": "mixwet.analysis.sweep",
    "rayleigh_drift": "mixwet.analysis.evaporation",
    "evaporating_drop": "mixwet.analysis.evaporation",
}

__all__ = ["__version__", *_API]


def __getattr__(name: str):
    mod = _API.get(name)
    if mod is None:
        raise AttributeError(f"module 'mixwet' has no attribute {name!r}")
    value = getattr(importlib.import_module(mod), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(__all__)
