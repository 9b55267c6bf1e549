"""Every rule of PettingZoo's ParallelEnv protocol that applies to swarm_dds.parallel_env
(pettingzoo.test.parallel_api_test's checks, written out: pettingzoo is not packaged)."""
import warnings

import numpy as np
import pytest

import swarm_dds


def random_actions(env, rng):
    return {a: int(rng.integers(env.action_space(a).n)) for a in env.agents}


@pytest.fixture(params=["planes", "compact"])
def env(request, scenarios):
    return swarm_dds.parallel_env(scenarios / "tiny.yaml", seed=3, observation=request.param)


def test_agents_and_spaces(env):
    assert env.possible_agents == ["uav_0", "uav_1"]
    assert env.agents == [] and env.num_agents == 0 and env.max_num_agents == 2
    for agent in env.possible_agents:
        # The same space object on every call, as the protocol's caching expects.
        assert env.observation_space(agent) is env.observation_space(agent)
        assert env.action_space(agent) is env.action_space(agent)
        assert env.observation_spaces[agent] is env.observation_space(agent)
        assert env.action_space(agent).n == 5
        assert env.observation_space(agent).dtype == np.float32
    assert env.metadata["render_modes"] == ["rgb_array"] and env.metadata["is_parallelizable"]
    assert env.unwrapped is env


def test_observation_shapes(scenarios):
    planes = swarm_dds.parallel_env(scenarios / "tiny.yaml")
    assert planes.observation_space("uav_0").shape == (6, 12, 12)
    assert planes.channel_names == ["m_T", "m_N", "m_U", "blockage", "position", "freshness"]
    compact = swarm_dds.parallel_env(scenarios / "tiny.yaml", observation="compact")
    # window 11 x 11 x 3 + pooled 8 x 8 x 3 + 4 scalars (docs/learning.md)
    assert compact.observation_space("uav_0").shape == (11 * 11 * 3 + 8 * 8 * 3 + 4,)
    vanilla = swarm_dds.parallel_env(scenarios / "tiny.yaml", features="vanilla")
    assert vanilla.channel_names == ["blockage", "position"]


def test_a_whole_episode_keeps_the_protocol(env):
    observations, infos = env.reset(seed=11)
    assert env.agents == env.possible_agents
    assert set(observations) == set(infos) == set(env.agents)
    assert all(infos[a]["seed"] == 11 for a in env.agents)
    rng = np.random.default_rng(0)
    steps = 0
    while env.agents:
        for agent, obs in observations.items():
            assert env.observation_space(agent).contains(obs), agent
        active = list(env.agents)
        observations, rewards, terminations, truncations, infos = env.step(random_actions(env, rng))
        steps += 1
        for result in (observations, rewards, terminations, truncations, infos):
            assert set(result) == set(active)
        assert all(isinstance(r, float) for r in rewards.values())
        assert len(set(rewards.values())) == 1  # the team reward
        assert all(isinstance(t, bool) for t in list(terminations.values()) + list(truncations.values()))
        ended = [a for a in active if terminations[a] or truncations[a]]
        assert env.agents == [a for a in active if a not in ended]
        assert ended in ([], active)  # no UAV leaves alone in this model
    last = infos["uav_0"]
    assert last["length"] == steps
    for key in ("verified", "false_claims", "blocked_steps", "records_buffered", "records_synced", "peak_aoi",
                "mean_aoi", "digest", "seed", "success", "return"):
        assert key in last
    assert terminations["uav_0"] == last["success"] and truncations["uav_0"] == (not last["success"])
    with pytest.raises(ValueError, match="episode is over"):
        env.step({"uav_0": 0, "uav_1": 0})


def test_truncation_at_the_horizon(scenarios):
    env = swarm_dds.parallel_env(scenarios / "tiny.yaml", overrides={"horizon": 5}, seed=0)
    env.reset()
    for t in range(5):
        _, _, terminations, truncations, infos = env.step({"uav_0": 0, "uav_1": 0})
    assert truncations == {"uav_0": True, "uav_1": True} and terminations == {"uav_0": False, "uav_1": False}
    assert infos["uav_0"]["length"] == 5 and env.agents == []


def test_termination_on_the_mission(scenarios):
    env = swarm_dds.parallel_env(scenarios / "tiny.yaml", seed=4)
    env.reset()
    team = env.baseline("coverage-greedy")
    while env.agents:
        _, _, terminations, truncations, infos = env.step(team.actions())
    assert infos["uav_0"]["success"] and infos["uav_0"]["length"] < 80
    assert terminations == {"uav_0": True, "uav_1": True} and truncations == {"uav_0": False, "uav_1": False}


def rollout(env, seed, actions_seed=0, steps=30):
    observations, _ = env.reset(seed=seed)
    rng = np.random.default_rng(actions_seed)
    trace = [np.stack([observations[a] for a in env.possible_agents])]
    for _ in range(steps):
        if not env.agents:
            break
        observations, rewards, *_ = env.step(random_actions(env, rng))
        trace.append(np.stack([observations[a] for a in env.possible_agents]))
        trace.append(np.array([rewards["uav_0"]]))
    return trace, env.digest()


def test_seeding_reproduces(env):
    first, digest = rollout(env, 5)
    again, digest_again = rollout(env, 5)
    assert digest == digest_again and all(np.array_equal(a, b) for a, b in zip(first, again))
    _, other = rollout(env, 6)
    assert other != digest


def test_reset_without_a_seed_continues_from_the_given_one(scenarios):
    env = swarm_dds.parallel_env(scenarios / "tiny.yaml", seed=40)
    assert [env.reset()[1]["uav_0"]["seed"] for _ in range(3)] == [40, 41, 42]
    assert env.reset(seed=7)[1]["uav_0"]["seed"] == 7 and env.reset()[1]["uav_0"]["seed"] == 8
    default = swarm_dds.parallel_env(scenarios / "tiny.yaml")  # the scenario's seed key, 0
    assert default.reset()[1]["uav_0"]["seed"] == 0


def test_action_space_sampling_is_seeded(env):
    space = env.action_space("uav_0")
    space.seed(123)
    first = [int(space.sample()) for _ in range(20)]
    space.seed(123)
    assert [int(space.sample()) for _ in range(20)] == first
    assert all(space.contains(a) for a in first) and not space.contains(5) and not space.contains(-1)
    box = env.observation_space("uav_0")
    box.seed(1)
    sample = box.sample()
    assert box.contains(sample) and sample.dtype == np.float32
    assert not box.contains(np.full(box.shape, 2.0, np.float32)) and not box.contains(np.zeros(3, np.float32))


def test_state_is_the_stacked_observations(env):
    with pytest.raises(ValueError, match="before reset"):
        env.state()
    observations, _ = env.reset(seed=2)
    state = env.state()
    assert state.shape == env.state_space.shape and env.state_space.contains(state)
    stacked = np.stack([observations[a] for a in env.possible_agents])
    assert np.array_equal(state.reshape(stacked.shape), stacked)


def test_render(scenarios):
    env = swarm_dds.parallel_env(scenarios / "tiny.yaml", render_mode="rgb_array", seed=1)
    env.reset()
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3 and frame.shape[0] > 100
    assert frame.min() < 50 and frame.max() == 255  # text on white
    quiet = swarm_dds.parallel_env(scenarios / "tiny.yaml")
    quiet.reset()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert quiet.render() is None
    assert caught and "render_mode" in str(caught[0].message)


def test_views_without_copies(scenarios):
    copying = swarm_dds.parallel_env(scenarios / "tiny.yaml", seed=9)
    viewing = swarm_dds.parallel_env(scenarios / "tiny.yaml", seed=9, copy=False)
    a, _ = copying.reset()
    b, _ = viewing.reset()
    for agent in copying.possible_agents:
        assert np.array_equal(a[agent], b[agent])
        assert not b[agent].flags.writeable
        with pytest.raises(ValueError):
            b[agent][0, 0, 0] = 1.0
    actions = {"uav_0": 4, "uav_1": 2}
    a, *_ = copying.step(actions)
    b, *_ = viewing.step(actions)
    assert all(np.array_equal(a[x], b[x]) for x in a)


def test_close_ends_the_episode(env):
    env.reset()
    env.close()
    assert env.agents == []
