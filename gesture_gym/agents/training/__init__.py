"""The training service (#24): `TrainRun(config, env, callbacks)` trains, selects, polishes,
evaluates and writes a policy; callbacks in Stable-Baselines3's style do the rest (progress,
checkpoints, keep-best, snapshots, competence, the watch window). The `train` command, T in the
window, `--until-competent` and each sweep run all go through it."""
