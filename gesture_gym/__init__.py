"""gesture-gym: steer Gymnasium envs with your hand, and play against a DDPG agent."""

__version__ = "0.1.0"

from gesture_gym import envs as _envs  # noqa: F401  (registers the GestureGym/ env ids on import)
