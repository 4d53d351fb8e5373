# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
"""Batches of textures spread over a Dask cluster, one texture per task.

    from dask.distributed import Client
    import mipkit.distributed
    client = Client()                          # a LocalCluster on this machine
    # client = Client("tcp://scheduler:8786")  # or a farm: dask scheduler + dask worker
    results = mipkit.distributed.make_textures(client, inputs, "textures/", filter="lanczos3")

Every host must see the inputs and output_dir at the same paths (shared storage)
and have mipkit installed.
"""

import json as _json
import os as _os
import uuid as _uuid

from . import _core, _path, _takes_texture_options, UsageError


def _convert(input, output, options):
    # On the worker: pure (the same bytes wherever it runs; with update=True an
    # up-to-date output is skipped on whichever worker gets it), never raises
    # for a bad input, and takes over from an attempt killed with its worker.
    return _json.loads(_core.batch_entry(input, output, options))


@_takes_texture_options(["client", "inputs", "output_dir"], before=[("format", "tx"), ("progress", True)])
def make_textures(client, inputs, output_dir, *, options, format, progress):
    """mipkit.make_textures on the cluster `client` is connected to: one task per input.

    The outputs are output_dir/NAME.tx (format="exr": NAME.exr), byte for byte
    what ``mkmip INPUTS -o output_dir/`` writes; output_dir is created if it is
    missing. Every option is checked here first (mipkit.UsageError, nothing
    submitted). Returns one dict per input, in input order: make_texture's
    dict, or {"input", "output", "error"} for an input that failed, which fails
    only its own entry, as does a task Dask gives up on (a worker lost mid-task
    has its task run again elsewhere, up to distributed.scheduler.allowed-failures
    times); the output appears only once complete (written under a temporary
    name, renamed into place), and the new attempt removes the old one's
    temporary (or, when Dask gives up, this call does). progress=True shows dask.distributed.progress while it runs.
    threads is per task (0: all the worker machine's cores); the bytes do not
    depend on it. The other keywords are mipkit.make_texture's.
    """
    inputs = [_path(p, "input") for p in inputs]
    output_dir = _path(output_dir, "output_dir")
    outputs = _core.batch_outputs(inputs, output_dir, format or "", options)
    _core.make_output_directory(output_dir)
    if not inputs:
        return []
    run = _uuid.uuid4().hex[:12]
    keys = [f"mipkit-{_os.path.basename(o)}-{run}-{i}" for i, o in enumerate(outputs)]
    futures = client.map(_convert, inputs, outputs, options=options, key=keys, pure=False)
    try:
        from dask.distributed import progress as _progress, wait as _wait
        if progress:
            _progress(futures)
        _wait(futures)
        # A task Dask gave up on (its workers died more often than
        # distributed.scheduler.allowed-failures allows) fails its own entry.
        return [f.result() if f.status == "finished" else
                _json.loads(_core.lost_task_entry(i, o, f"the cluster lost the task: {f.exception()!r}"))
                for f, i, o in zip(futures, inputs, outputs)]
    finally:
        for f in futures:
            f.release()


__all__ = ["make_textures"]
