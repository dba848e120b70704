"""``python -m ppbook``: the command line (:mod:`ppbook.cli`)."""

from .cli import main

raise SystemExit(main())
