"""Analysis: ideal-vs-measured diameter deviations (:mod:`.deviations`), anomaly flags
(:mod:`.anomalies`), sweeps serial / local-parallel / Dask (:mod:`.sweep`), evaporation-driven
composition drift (:mod:`.evaporation`), the seed's figure set (:mod:`.figures`) and the
one-screen summary (:mod:`.summary`), and SYNTHETIC grooved footprints made from the forward
model for examples and tests (:mod:`.synthetic`). Submodules are imported on use (heavy dependencies load
lazily)."""
