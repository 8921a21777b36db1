"""DDPG: networks, replay buffer, update, training, evaluation, policy files."""
