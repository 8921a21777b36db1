"""`python -m gesture_gym` is the `gesture-gym` command."""

from gesture_gym.cli import main

raise SystemExit(main())
