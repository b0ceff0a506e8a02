"""The numerical-stability grid (:mod:`mixwet.bench.stability`): every solver tier over
contact angle, Bond number, volume and substrate parameters, and its summary table.

The benchmark runner and its report (``mixwet bench``) live in the repository's
``benchmarks/`` folder, beside the benchmark scripts they run; an installed mixwet without
a source checkout says so.
"""
