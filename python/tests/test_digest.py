"""The Python env is the world `swarm episode` runs: the same seed and the same
actions give the same digest, and the batched form's episodes are those of the
single env on their seeds, whatever its threads."""
import json
import subprocess

import numpy as np
import pytest

import swarm_dds


def swarm_episode(swarm_bin, scenario, policy, seed, overrides=()):
    sets = [arg for o in overrides for arg in ("--set", o)]
    out = subprocess.run([swarm_bin, "episode", str(scenario), "--policy", policy, "--seed", str(seed), "--json", "-",
                          "--quiet", *sets], check=True, capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[0])


@pytest.mark.parametrize("policy", ["least-visited", "coverage-greedy", "random"])
@pytest.mark.parametrize("scenario,overrides", [
    ("default.yaml", []),
    ("tiny.yaml", ["link.latency.steps=2", "link.latency.jitter=1", "link.burst.enter=0.05"]),
    ("urban_moving.yaml", []),
])
def test_baselines_reproduce_swarm_episode(swarm_bin, scenarios, policy, scenario, overrides):
    for seed in (0, 7):
        expected = swarm_episode(swarm_bin, scenarios / scenario, policy, seed, overrides)
        env = swarm_dds.parallel_env(scenarios / scenario, overrides=overrides)
        env.reset(seed=seed)
        team = env.baseline(policy)
        while env.agents:
            _, _, _, _, infos = env.step(team.actions())
        got = infos["uav_0"]
        assert got["digest"] == expected["digest"], (policy, scenario, seed)
        for key in ("return", "verified", "length", "false_claims", "records_synced", "outage_steps",
                    "records_delayed"):
            assert got[key] == expected[key], key


def test_a_team_follows_the_env_across_episodes(swarm_bin, scenarios):
    """A team reseeds its policies whenever the env begins an episode, as swarm episode does."""
    env = swarm_dds.parallel_env(scenarios / "tiny.yaml", seed=3)
    team = env.baseline("random")
    digests = []
    for _ in range(3):
        env.reset()
        while env.agents:
            _, _, _, _, infos = env.step(team.actions())
        digests.append(infos["uav_0"]["digest"])
    assert digests == [swarm_episode(swarm_bin, scenarios / "tiny.yaml", "random", s)["digest"] for s in (3, 4, 5)]


@pytest.mark.parametrize("observation", ["compact", "planes"])
def test_batched_episodes_are_the_single_env_s(scenarios, observation):
    batch = swarm_dds.VectorEnv(scenarios / "tiny.yaml", num_envs=3, seed=21, observation=observation, threads=2)
    threaded_once = swarm_dds.VectorEnv(scenarios / "tiny.yaml", num_envs=3, seed=21, observation=observation,
                                        threads=1)
    observations, infos = batch.reset()
    single_obs, _ = threaded_once.reset()
    assert np.array_equal(observations, single_obs)
    seeds = infos["seeds"]
    assert len(set(seeds)) == 3
    singles = [swarm_dds.parallel_env(scenarios / "tiny.yaml", observation=observation) for _ in seeds]
    starts = [env.reset(seed=s)[0] for env, s in zip(singles, seeds)]
    for e, start in enumerate(starts):
        assert np.array_equal(observations[e], np.stack([start[a] for a in singles[e].possible_agents]))
    rng = np.random.default_rng(5)
    ended = {}
    for _ in range(200):
        actions = rng.integers(0, 5, (3, 2))
        observations, rewards, terminations, truncations, infos = batch.step(actions)
        other = threaded_once.step(actions)
        assert np.array_equal(observations, other[0]) and np.array_equal(rewards, other[1])
        for e, env in enumerate(singles):
            if e in ended:
                continue
            obs, reward, term, trunc, info = env.step({"uav_0": int(actions[e, 0]), "uav_1": int(actions[e, 1])})
            assert rewards[e, 0] == reward["uav_0"] and terminations[e, 0] == term["uav_0"]
            assert truncations[e, 1] == trunc["uav_1"]
            if env.agents:
                assert np.array_equal(observations[e], np.stack([obs[a] for a in env.possible_agents]))
            else:
                finished = [d for d in infos["episodes"] if d["env"] == e]
                assert len(finished) == 1 and finished[0]["digest"] == info["uav_0"]["digest"]
                assert finished[0]["seed"] == seeds[e]
                final = infos["final_observations"][e]
                assert np.array_equal(final, np.stack([obs[a] for a in env.possible_agents]))
                ended[e] = True
        if len(ended) == 3:
            break
    assert len(ended) == 3
    # Each environment began its next episode on a new seed.
    assert all(s not in seeds for s in batch.seeds())


def test_a_batch_reset_with_a_seed_starts_again(scenarios):
    made = swarm_dds.VectorEnv(scenarios / "tiny.yaml", num_envs=2, seed=8)
    first, infos = made.reset()
    other = swarm_dds.VectorEnv(scenarios / "tiny.yaml", num_envs=2, seed=1)
    other.reset()
    other.step(np.zeros((2, 2), np.int64))
    again, again_infos = other.reset(seed=8)
    assert again_infos["seeds"] == infos["seeds"] and np.array_equal(first, again)
    assert made.reset()[1]["seeds"] != infos["seeds"]  # without a seed: the next episodes


def test_views_and_copies_give_the_same_batch(scenarios):
    copying = swarm_dds.VectorEnv(scenarios / "tiny.yaml", num_envs=3, seed=2, copy=True)
    viewing = swarm_dds.VectorEnv(scenarios / "tiny.yaml", num_envs=3, seed=2, copy=False, threads=2)
    a, _ = copying.reset()
    b, _ = viewing.reset()
    assert np.array_equal(a, b)
    rng = np.random.default_rng(3)
    kept = []
    for _ in range(100):
        actions = rng.integers(0, 5, (3, 2))
        a, ra, ta, tra, ia = copying.step(actions)
        b, rb, tb, trb, ib = viewing.step(actions)
        kept.append(a)
        assert np.array_equal(a, b) and np.array_equal(ra, rb) and np.array_equal(ta, tb)
        if "episodes" in ia:
            assert [e["digest"] for e in ia["episodes"]] == [e["digest"] for e in ib["episodes"]]
            assert np.array_equal(ia["final_observations"], ib["final_observations"])
    # Copies are the caller's: later steps leave them alone.
    assert not all(np.array_equal(kept[0], k) for k in kept[1:])
    assert kept[0] is not kept[1] and not np.shares_memory(kept[0], kept[1])
