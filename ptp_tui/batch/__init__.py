"""`ptp batch`: many waypoint files planned into one parquet dataset, safe to run unattended.

A job (a TOML file, or waypoint files named on the command line) plans every input with
every method and writes a flat output folder, each table under its own prefix so that one
glob reads it (`segments*.parquet`, also the name `ptp plan --out` writes):

    segments-<part>.parquet   one per input: the segments of every method (results.SEGMENT_SCHEMA)
    samples-<part>.parquet    one per input at the job's rate (none at rate 0)
    verify-<part>.parquet     one per input when the job verifies (results.VERIFY_SCHEMA)
    runs.parquet              one row per input and method of the latest run (results.RUNS_SCHEMA)
    .lock                     held with flock while a run is going

Every file appears atomically. An input's parts are written together, its segments part
renamed into place last; it carries, in its parquet metadata, the content hash the input was
planned from: it is the mark that the input is done, so a run killed at any moment loses at
most the inputs it was working on.

The package: `job` (the job file, its inputs and fingerprint), `resume` (what is done, runs.parquet),
`work` (a chunk of inputs planned and written), `workers` (worker processes and signals), `local`
(the lock and the local executors), `dask_executor` (the chunks on a Dask cluster), `outcome` and
`report` (what a run gives back and prints). The file names are dataset.py's.
"""
