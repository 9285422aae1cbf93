"""Studies at scale: the batch runner (``batch.run_cases``), their execution serially or on Dask
with incremental Parquet (``execution.execute``), the sensitivity analysis and sweeps. Needs the
``studies`` extra (dask, distributed, pandas, pyarrow, tqdm, pyyaml)."""
