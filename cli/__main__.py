"""``python -m tririse``: the same as the ``tririse`` command."""
import sys

from tririse.cli import main

sys.exit(main())
