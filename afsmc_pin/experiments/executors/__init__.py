"""Where a study's tasks run: in this process, a pool of local processes, or on dask.

One interface (``executor``), in this process (``serial``), a pool of local processes
(``process_pool``) or dask.distributed (``dask_cluster``).

An executor knows tasks and results only, nothing of experiments: the studies hand it
picklable functions and arguments.
"""
