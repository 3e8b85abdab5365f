"""``python -m asdtrrt_ompl`` runs the command line (see :mod:`asdtrrt_ompl.cli.main`)."""

from asdtrrt_ompl.cli.main import entry_point

entry_point()
