"""The batch's own LocalCluster starts its workers without Dask's MALLOC_TRIM_THRESHOLD_=65536, under which
verification's megabyte arrays are mapped and faulted in afresh for every input (a third more CPU)."""

import os

import pytest

pytest.importorskip("distributed")

from distributed import Client  # noqa: E402

from ptp_tui.batch.dask_executor import local_cluster  # noqa: E402


def trim_setting() -> str | None:
    return os.environ.get("MALLOC_TRIM_THRESHOLD_")


def test_the_local_clusters_workers_keep_glibcs_heap_trimming(monkeypatch):
    # as in a fresh `ptp batch`: a cluster started here before with Dask's defaults put the variable in os.environ
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    with local_cluster(1) as cluster, Client(cluster) as client:
        settings = client.run(trim_setting)
    assert list(settings.values()) == [None]
