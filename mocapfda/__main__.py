"""``python -m mocapfda`` is the ``mocapfda`` command."""

import sys

from mocapfda.cli import main

sys.exit(main())
