"""``python -m lumbar_fmu``: the command line."""
import sys

from .cli import main

sys.exit(main())
