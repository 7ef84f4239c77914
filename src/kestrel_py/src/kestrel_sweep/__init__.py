"""kestrel_sweep: many flights of one scenario over a design of its fields, on Dask.

    scripts/sweep config/sweeps/latency_mass.yaml --out out/sweep      # a local cluster, every core
    scripts/sweep SPEC.yaml --out DIR --scheduler tcp://HOST:8786      # an existing Dask cluster

A spec names a scenario, the fields to vary (dotted paths into the scenario file,
as `scenario.latency.mocap_delay_s`), a design (grid or random), the metrics to keep
and a heat map. Every flight is one kestrel_sim run in a Dask worker; finished
flights are appended to DIR/results.jsonl as they come, so an interrupted sweep
restarted with the same --out runs only the rest. The table (DIR/table.csv, and
DIR/table.parquet where pyarrow is installed) has a row per flight: its inputs,
its status (ok, failed, diverged, refused) with the reason, and its metrics.
Reference: docs/python.md ("Sweeps").
"""
from .spec import Spec, SpecError, load_spec
from .design import Flight, expand

__all__ = ['Flight', 'Spec', 'SpecError', 'expand', 'load_spec']
