"""What the opponent and contest tests share: an observation, a probe opponent, a refusal's words."""

from __future__ import annotations

import numpy as np
import pytest

from gesture_gym.errors import UserError
from gesture_gym.game.opponents import Opponent

OBS = np.array([0.3, 0.95, 0.1], np.float32)


def message(call, *args, **kwargs) -> str:
    with pytest.raises(UserError) as info:
        call(*args, **kwargs)
    return str(info.value)


def probe() -> tuple[Opponent, list[np.ndarray]]:
    seen: list[np.ndarray] = []
    return Opponent("probe", lambda o: seen.append(np.array(o)) or np.zeros(1, np.float32), "a note"), seen
