"""Studies: many runs of one or more experiments, as data (configs in, metric rows out).

``sweep`` (a grid of config changes; its cases, table and runner), ``compare`` (several
controllers on one bench), ``montecarlo`` (draws of uncertain parameters, ``distributions``,
``criteria``, ``study_summary``, ``study_report``), ``acceptance`` and ``friction_study``
(arms × controllers), ``plant_comparison`` (one run on several plants), ``journal`` (finished
tasks kept across an interruption). They run their tasks on an executor
(:mod:`afsmc_pin.experiments.executors`).
"""
