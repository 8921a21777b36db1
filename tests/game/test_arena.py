import numpy as np

from gesture_gym.game.arena import Arena


def test_pendulum_steps_at_its_dt_and_seeds_each_episode():
    a, b = Arena("pendulum", seed=7), Arena("pendulum", seed=7)
    assert a.dt == 0.05
    np.testing.assert_array_equal(a.obs, b.obs)
    assert not np.array_equal(a.obs, Arena("pendulum", seed=8).obs)


def test_episodes_that_end_are_reset_and_counted():
    arena = Arena("cartpole", seed=0, render_mode=None)
    assert arena.dt == 0.02
    ends = 0
    for _ in range(300):
        _, ended = arena.step(np.array([1.0], dtype=np.float32))  # full push: falls fast
        ends += ended
    finished = arena.episodes[:-1]
    assert ends == len(finished) >= 3
    assert all(e.terminated for e in finished)
    assert [e.seed for e in arena.episodes] == list(range(len(arena.episodes)))
    assert sum(e.steps for e in arena.episodes) == 300


def test_render_gives_an_image():
    img = Arena("pendulum").render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.std() > 0


def test_panels_still_draw_after_an_env_closes_pygame():
    import pygame

    from gesture_gym.ui import theme

    pygame.init()
    theme.font(30).render("before", True, theme.TEXT)
    arena = Arena("pendulum")
    arena.render()
    arena.close()  # Gymnasium's close() calls pygame.quit()
    pygame.init()  # and something initialises pygame again before the next frame is drawn
    assert theme.font(30).render("after", True, theme.TEXT).get_width() > 0
    again = Arena("pendulum")
    again.render()
    again.close()  # a second quit is noticed too
    pygame.init()
    assert theme.font(30).render("again", True, theme.TEXT).get_width() > 0
