"""``python -m ambush_planner.cli``: the same as the ``ambush-planner`` command."""
import sys

from . import main

sys.exit(main())
