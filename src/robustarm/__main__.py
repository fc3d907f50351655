"""``python -m robustarm`` is the ``robustarm`` command."""

from robustarm.cli import command

command()
