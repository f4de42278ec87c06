"""Sub-commands of the ``afsmc-pin`` command line, one module each."""

__all__: list[str] = []
