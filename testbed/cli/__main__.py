"""`python -m testbed.cli` runs the command line."""

import sys

from testbed.cli import main

sys.exit(main())
