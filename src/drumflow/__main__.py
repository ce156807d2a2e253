"""``python -m drumflow`` is the ``drumflow`` command."""

from drumflow.cli import main

main()
