"""gesture-gym: steer Gymnasium envs with your hand, and play against a DDPG agent."""

__version__ = "0.1.0"
