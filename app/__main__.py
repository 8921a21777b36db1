"""`python -m app` is the `gesture-gym` command."""

from app.cli import main

raise SystemExit(main())
