"""``python -m bearing_sim_ros.cli``: the bearing-sim command."""

import sys

from . import main

sys.exit(main())
