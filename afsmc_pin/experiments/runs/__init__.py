"""One run: build an experiment from its config, simulate it, its metrics and task verdict.

``build`` (the plant, the true environment, the simulator) and ``controller_build`` (the
controller from its own sections alone, as it goes to a real robot), ``run`` (simulate and
write log, metrics, config, plots), ``metrics`` and ``verdict`` (from the log), ``benchmark``
(where a run's time goes). The public names are re-exported by :mod:`afsmc_pin.experiments`.
"""
