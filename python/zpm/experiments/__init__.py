"""The paper's experiments and the studies beyond it: one protocol, results files, sweeps on Dask, benchmarks.

Needs the ``[experiments]`` extra; importing this package imports none of its modules.
"""
