"""The ensemble engine: local pool / Dask executors, deterministic sampling and the statistics of outcomes."""
