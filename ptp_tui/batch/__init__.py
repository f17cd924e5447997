"""`ptp batch`: many waypoint files planned into one parquet dataset, safe to run unattended.

A job (a TOML file, or waypoint files named on the command line) plans every input with every
method and writes a flat output folder whose layout is dataset.py's: each input in one of 256
parts by a hash of its source, each part one file per table (`segments-<part>.parquet`, and
samples and verify beside it), and runs.parquet. Every file appears atomically; a part is
rewritten with its other inputs' rows carried over, so a run killed at any moment loses at most
the inputs it was planning, and a rerun skips every input each table of which holds it from the
same content hash.

The package: `job` (the job file, its inputs and fingerprint), `resume` (what is done, runs.parquet,
the rows of sources not in the job), `parts` (a part rewritten, and what its metadata says), `work`
(a task's inputs planned and written), `workers` (worker processes and signals), `local` (the lock
and the local executors), `dask_executor` (the tasks on a Dask cluster), `outcome` and `report`
(what a run gives back and prints).
"""
