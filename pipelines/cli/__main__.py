"""`python -m pipelines.cli`: the `wig` command line."""

import sys

from . import main

sys.exit(main())
