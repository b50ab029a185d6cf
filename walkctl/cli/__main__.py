"""``python -m walkctl.cli``: the same as the ``walkctl`` command."""

from .main import main

main()
