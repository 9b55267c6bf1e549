"""The environment as a PettingZoo ParallelEnv (docs/python.md)."""
from __future__ import annotations

import numpy as np

from . import _core
from .spaces import box, discrete

OBSERVATIONS = ("planes", "compact")


def scenario_overrides(overrides) -> list:
    """`overrides` as the "key=value" strings `swarm --set` takes.

    Accepts None, a mapping {key: value} or a sequence of "key=value" strings.
    """
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        out = []
        for key, value in overrides.items():
            if not isinstance(key, str):
                raise TypeError(f"override key {key!r} is not a string; keys are scenario keys such as 'link.latency.steps'")
            if isinstance(value, bool):
                value = "true" if value else "false"
            out.append(f"{key}={value}")
        return out
    if isinstance(overrides, str):
        raise TypeError("overrides must be a dict or a list of 'key=value' strings, not one string")
    out = []
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            raise ValueError(f"override {item!r} is not 'key=value' (e.g. 'comms.downlink=ideal')")
        out.append(item)
    return out


def check_seed(seed, what="seed"):
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) < 2**64:
        raise ValueError(f"{what} {seed!r} is not an integer in 0 .. 2**64 - 1")
    return int(seed)


class ParallelEnv:
    """K UAVs searching for targets: PettingZoo's ParallelEnv protocol.

    Agents are "uav_0" .. "uav_{K-1}". Every agent receives the team reward of
    docs/model.md §5. An episode terminates when the mission is accomplished and
    is truncated at the horizon; after that step `agents` is empty until the
    next reset(). UAVs are never lost mid-episode in this model, so `agents`
    is either every UAV or none.

    Episode seeds follow `swarm episode`: reset(seed=S) draws the world of seed
    S; a reset() without a seed continues with the next seed (S + 1, ...),
    starting from the constructor's `seed`, or else the scenario's seed key.
    """

    metadata = {"name": "swarm_dds_v0", "render_modes": ["rgb_array"], "is_parallelizable": True, "render_fps": 10}

    def __init__(self, scenario, overrides=None, features=None, seed=None, render_mode=None,
                 observation="planes", copy=True, window_radius=5, pooled=8):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r} is not one of: None, 'rgb_array'")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation {observation!r} is not one of: {', '.join(OBSERVATIONS)}")
        if features is not None and not isinstance(features, str):
            raise TypeError("features must be a preset name (aoi_ds, no_aoi, no_belief, vanilla) or None")
        self._core = _core.Env(str(scenario), scenario_overrides(overrides), features or "", int(window_radius),
                               int(pooled))
        self.render_mode = render_mode
        self.observation_kind = observation
        self.copy = bool(copy)
        self.possible_agents = [f"uav_{k}" for k in range(self._core.uav_count)]
        self._index = {agent: k for k, agent in enumerate(self.possible_agents)}
        self.agents = []
        shape = tuple(self._core.observation_shape(observation))
        low = 0.0 if observation == "planes" else -1.0  # the compact window marks beyond-the-grid cells -1
        self.observation_spaces = {a: box(low, 1.0, shape) for a in self.possible_agents}
        self.action_spaces = {a: discrete(_core.ACTIONS) for a in self.possible_agents}
        state_shape = (len(self.possible_agents),) + shape if observation == "planes" else (
            len(self.possible_agents) * shape[0],)
        self.state_space = box(low, 1.0, state_shape)
        self.channel_names = list(self._core.channel_names)
        first = check_seed(seed)
        self._next_seed = first if first is not None else int(self._core.scenario_seed)

    # The protocol's accessors.
    def observation_space(self, agent):
        return self.observation_spaces[self._known(agent)]

    def action_space(self, agent):
        return self.action_spaces[self._known(agent)]

    @property
    def num_agents(self) -> int:
        return len(self.agents)

    @property
    def max_num_agents(self) -> int:
        return len(self.possible_agents)

    @property
    def unwrapped(self):
        return self

    def reset(self, seed=None, options=None):
        """Starts an episode; returns (observations, infos)."""
        if options is not None and not isinstance(options, dict):
            raise TypeError("options must be a dict or None")
        given = check_seed(seed)
        episode_seed = given if given is not None else self._next_seed
        self._core.reset(episode_seed)
        self._next_seed = (episode_seed + 1) % 2**64
        self.agents = list(self.possible_agents)
        infos = {a: {"seed": episode_seed} for a in self.agents}
        return self._observations(), infos

    def step(self, actions):
        """One joint step; returns (observations, rewards, terminations, truncations, infos).

        `actions` maps every active agent to an action in 0..4 (stay, north,
        south, west, east).
        """
        if not self.agents:
            raise ValueError("step() with no active agents: the episode is over (or never began); call reset()")
        if not isinstance(actions, dict):
            raise TypeError("actions must be a dict {agent: action}, e.g. {'uav_0': 1, ...}")
        unknown = [a for a in actions if a not in self._index]
        if unknown:
            raise ValueError(f"unknown agent {unknown[0]!r}; the agents are {', '.join(self.possible_agents)}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for {', '.join(missing)}; every active agent acts each step")
        joint = np.empty(len(self.possible_agents), dtype=np.int64)
        for agent, action in actions.items():
            joint[self._index[agent]] = self._action_value(agent, action)
        reward, done, success = self._core.step(joint)
        agents = self.agents
        observations = self._observations()
        rewards = {a: float(reward) for a in agents}
        terminations = {a: bool(done and success) for a in agents}
        truncations = {a: bool(done and not success) for a in agents}
        if done:
            summary = self._core.metrics()
            infos = {a: dict(summary) for a in agents}
            self.agents = []
        else:
            infos = {a: {} for a in agents}
        return observations, rewards, terminations, truncations, infos

    def render(self):
        """The scene and the ground station's belief (m_T, m_U) as `swarm episode --render` draws them.

        An RGB array [H, W, 3] of uint8 with render_mode "rgb_array"; None
        (with a warning) without a render mode, as gymnasium does.
        """
        if self.render_mode is None:
            import warnings

            warnings.warn("render() called without a render_mode; make the env with render_mode='rgb_array'")
            return None
        return self._core.render()

    def state(self) -> np.ndarray:
        """The global state MAPPO's central critic reads: every UAV's observation in UAV order.

        [K, C, L, L] for planes, K * D floats for the compact input.
        """
        if not self._core.started:
            raise ValueError("state() before reset(): reset the environment first")
        stacked = self._core.observations(self.observation_kind)
        return stacked.reshape(self.state_space.shape)

    def close(self):
        self.agents = []

    # Extras beyond the protocol.
    def digest(self) -> str:
        """The episode's digest so far, as `swarm episode` prints it (hex)."""
        return self._core.digest()

    def metrics(self) -> dict:
        """What `swarm episode --json` reports of the episode so far."""
        return self._core.metrics()

    def baseline(self, spec: str):
        """A team of C++ policies (least-visited, coverage-greedy, lawnmower, random, ...)
        acting on this env: call .actions() each step for a dict of actions.
        Seeded per episode exactly as `swarm episode` seeds them."""
        return BaselineTeam(self, spec)

    def position(self, agent):
        """The agent's cell (x, y)."""
        return self._core.position(self._index[self._known(agent)])

    def linked(self, agent) -> bool:
        """Whether the agent has a link to the ground station this step."""
        return self._core.linked(self._index[self._known(agent)])

    def _known(self, agent):
        if agent not in self._index:
            raise ValueError(f"unknown agent {agent!r}; the agents are {', '.join(self.possible_agents)}")
        return agent

    def _action_value(self, agent, action) -> int:
        if isinstance(action, np.ndarray) and action.shape == ():
            action = action.item()
        if isinstance(action, bool) or not isinstance(action, (int, np.integer)):
            raise ValueError(f"action {action!r} of {agent} is not an integer in 0..4 "
                             "(0 stay, 1 north, 2 south, 3 west, 4 east)")
        if not 0 <= int(action) < _core.ACTIONS:
            raise ValueError(f"action {int(action)} of {agent} is not one of 0 stay, 1 north, 2 south, 3 west, 4 east")
        return int(action)

    def _observations(self):
        if not self.copy and self.observation_kind == "planes":  # the compact input has no buffer to view
            return {a: self._core.planes_view(self._index[a]) for a in self.possible_agents}
        stacked = self._core.observations(self.observation_kind)
        return {a: stacked[self._index[a]] for a in self.possible_agents}


class BaselineTeam:
    """C++ policies for every UAV of a ParallelEnv (see ParallelEnv.baseline)."""

    def __init__(self, env: ParallelEnv, spec: str):
        self._env = env
        self._team = _core.Team(str(spec), env._core)

    def actions(self) -> dict:
        joint = self._team.actions()
        return {a: int(joint[k]) for k, a in enumerate(self._env.possible_agents)}


def parallel_env(scenario, overrides=None, features=None, seed=None, render_mode=None, **options) -> ParallelEnv:
    """The environment of `scenario` (a YAML file, e.g. scenarios/default.yaml) as a ParallelEnv.

    overrides: scenario keys to change, {"link.latency.steps": 2} or ["link.latency.steps=2"].
    features: an ablation preset (aoi_ds, no_aoi, no_belief, vanilla), as `swarm train --features`.
    seed: the first episode's seed (default: the scenario's seed key).
    render_mode: None or "rgb_array".
    options: observation="planes" | "compact" (the shipped networks' input), copy=True
    (False: planes are read-only views valid until the next step), window_radius=5, pooled=8.
    """
    return ParallelEnv(scenario, overrides, features, seed, render_mode, **options)
