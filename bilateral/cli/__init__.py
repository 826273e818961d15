"""The ``bilateral`` command line (see ``bilateral --help``)."""
