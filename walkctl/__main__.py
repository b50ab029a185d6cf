"""``python -m walkctl``: the command line (:mod:`walkctl.cli`)."""

from .cli.main import main

main()
