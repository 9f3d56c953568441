"""The ``cosim`` command: a thin layer, one module per subcommand.

Library code raises :class:`cosim.errors.CosimError`; only :func:`cosim.cli.main.main`
turns errors into the contract's exit codes.
"""
