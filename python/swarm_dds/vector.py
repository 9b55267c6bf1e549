"""N environments x K UAVs stepped in C++ in one call (docs/python.md, "The batched form")."""
from __future__ import annotations

import numpy as np

from . import _core
from .parallel import check_seed, scenario_overrides
from .spaces import box, discrete

BATCH_OBSERVATIONS = ("compact", "planes", "none")


class VectorEnv:
    """A batch of independent episodes, each reset as soon as it ends.

    step(actions [N, K] integers in 0..4) returns
      observations [N, K, ...] float32 (the first of the next episode where one ended),
      rewards [N, K] float64 (the team reward, the same for every UAV of an env),
      terminations [N, K] bool (the mission accomplished),
      truncations [N, K] bool (the horizon reached),
      infos: {"episodes": [dict, ...]} for the episodes that ended this step
             (what `swarm episode --json` reports, with "env" and "seed"),
             and "final_observations" [N, K, ...] (valid where an episode ended).

    Episode j of the batch, counted in the order episodes begin, is drawn from
    a seed derived from `seed` (as `swarm train` draws its own); each episode's
    seed is in its info, so ParallelEnv.reset(seed=...) or `swarm episode
    --seed` replays it alone. Stepping releases the GIL and, with threads > 1,
    runs the environments on that many threads; results do not depend on it.

    copy=True returns fresh arrays each step; copy=False returns views of the
    batch's own buffers, rewritten by the next step (fastest).
    """

    def __init__(self, scenario, num_envs=16, overrides=None, features=None, seed=0, observation="compact",
                 threads=1, copy=True, window_radius=5, pooled=8):
        if observation not in BATCH_OBSERVATIONS:
            raise ValueError(f"observation {observation!r} is not one of: {', '.join(BATCH_OBSERVATIONS)}")
        if features is not None and not isinstance(features, str):
            raise TypeError("features must be a preset name (aoi_ds, no_aoi, no_belief, vanilla) or None")
        seed = check_seed(seed)
        self._core = _core.BatchEnv(str(scenario), scenario_overrides(overrides), features or "", int(num_envs),
                                    0 if seed is None else seed, observation, int(window_radius), int(pooled),
                                    int(threads))
        self.num_envs = self._core.num_envs
        self.uav_count = self._core.uav_count
        self.observation_kind = observation
        self.copy = bool(copy)
        shape = tuple(self._core.observation_shape)
        low = 0.0 if observation == "planes" else -1.0
        self.single_observation_space = box(low, 1.0, shape) if observation != "none" else None
        self.single_action_space = discrete(_core.ACTIONS)
        self._started = False

    def reset(self, seed=None, options=None):
        """Begins the next episode in every environment; returns (observations, infos).

        With a seed the batch starts again as if made with it: reset(seed=S) gives the
        episodes VectorEnv(..., seed=S).reset() gives."""
        fresh = self._fresh()
        self._core.reset(check_seed(seed), fresh)
        self._started = True
        return self._observations(fresh), {"seeds": self.seeds()}

    def step(self, actions):
        actions = np.asarray(actions)
        fresh = self._fresh()
        episodes = self._core.step(actions, fresh)
        infos = {}
        if episodes:
            infos["episodes"] = episodes
            if self.observation_kind != "none":
                infos["final_observations"] = self._out(self._core.final_observations())
        return (self._observations(fresh), self._out(self._core.rewards()),
                self._out(self._core.terminated()), self._out(self._core.truncated()), infos)

    def seeds(self) -> list:
        """Each environment's current episode seed."""
        return list(self._core.seeds())

    def digest(self, env: int) -> str:
        """Environment `env`'s episode digest so far (hex), as `swarm episode` prints it."""
        return self._core.digest(int(env))

    def close(self):
        pass

    def _fresh(self):
        """With copy=True, the new array this call's observations are written into."""
        if not self.copy or self.observation_kind == "none":
            return None
        return np.empty((self.num_envs, self.uav_count) + tuple(self._core.observation_shape), np.float32)

    def _observations(self, fresh):
        return fresh if fresh is not None else self._out(self._core.observations())

    def _out(self, array):
        if array is None:
            return None
        return array.copy() if self.copy else array
