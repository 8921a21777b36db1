"""A mapped value in [-1, 1] -> a two-way or three-way choice: the choosers live with the envs
(gesture_gym/envs/choosers.py), whose Acrobot picks its torque with one; a hand's controller uses them too."""

from gesture_gym.envs.choosers import Hysteresis, ThreeWay, chooser

__all__ = ["Hysteresis", "ThreeWay", "chooser"]
