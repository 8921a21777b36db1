"""DDPG: networks, replay buffer, update, training, evaluation, policy files.

mlp (numpy MLP + Adam, hand-written gradients), buffer, ddpg (the update), networks (the torch
actor), policy (files: load_policy, shipped_policy), evaluate, train (Trainer), threads.
"""
