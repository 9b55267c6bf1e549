"""Bad input raises a Python exception that names what was wrong and what is allowed; nothing crashes."""
import numpy as np
import pytest

import swarm_dds


@pytest.fixture
def env(scenarios):
    e = swarm_dds.parallel_env(scenarios / "tiny.yaml")
    e.reset(seed=0)
    return e


def test_unknown_agent(env):
    with pytest.raises(ValueError, match=r"unknown agent 'uav_9'; the agents are uav_0, uav_1"):
        env.step({"uav_0": 0, "uav_1": 0, "uav_9": 0})
    with pytest.raises(ValueError, match="unknown agent 'drone'"):
        env.observation_space("drone")


def test_bad_action_values(env):
    with pytest.raises(ValueError, match=r"action 5 of uav_1 is not one of 0 stay, 1 north, 2 south, 3 west, 4 east"):
        env.step({"uav_0": 0, "uav_1": 5})
    with pytest.raises(ValueError, match=r"action -1 of uav_0"):
        env.step({"uav_0": -1, "uav_1": 0})
    with pytest.raises(ValueError, match=r"action 1.5 of uav_0 is not an integer in 0..4"):
        env.step({"uav_0": 1.5, "uav_1": 0})
    with pytest.raises(ValueError, match=r"action True of uav_0 is not an integer"):
        env.step({"uav_0": True, "uav_1": 0})
    with pytest.raises(ValueError, match=r"no action for uav_1; every active agent acts each step"):
        env.step({"uav_0": 0})
    with pytest.raises(TypeError, match=r"actions must be a dict"):
        env.step([0, 0])
    # After all that the env still steps.
    env.step({"uav_0": np.int64(1), "uav_1": np.array(2)})


def test_step_before_reset(scenarios):
    with pytest.raises(ValueError, match=r"no active agents.*call reset\(\)"):
        swarm_dds.parallel_env(scenarios / "tiny.yaml").step({"uav_0": 0, "uav_1": 0})


def test_bad_scenarios(scenarios, tmp_path):
    with pytest.raises(ValueError, match=r"bad scenario: .*missing.yaml"):
        swarm_dds.parallel_env(tmp_path / "missing.yaml")
    broken = tmp_path / "broken.yaml"
    broken.write_text("grid: {size: [1, 2\n")
    with pytest.raises(ValueError, match="bad scenario"):
        swarm_dds.parallel_env(broken)
    with pytest.raises(ValueError, match=r"unknown key 'grid.sise'; did you mean 'grid.size'"):
        swarm_dds.parallel_env(scenarios / "tiny.yaml", overrides={"grid.sise": 10})
    with pytest.raises(ValueError, match=r"sensor.p_hit"):
        swarm_dds.parallel_env(scenarios / "tiny.yaml", overrides=["sensor.p_hit=1.7"])
    with pytest.raises(ValueError, match=r"override 'horizon' is not 'key=value'"):
        swarm_dds.parallel_env(scenarios / "tiny.yaml", overrides=["horizon"])
    with pytest.raises(ValueError, match=r"unknown feature preset 'fancy'; allowed: aoi_ds, no_aoi, no_belief, vanilla"):
        swarm_dds.parallel_env(scenarios / "tiny.yaml", features="fancy")


def test_bad_options(scenarios):
    tiny = scenarios / "tiny.yaml"
    with pytest.raises(ValueError, match=r"render_mode 'human' is not one of: None, 'rgb_array'"):
        swarm_dds.parallel_env(tiny, render_mode="human")
    with pytest.raises(ValueError, match=r"observation 'pixels' is not one of: planes, compact"):
        swarm_dds.parallel_env(tiny, observation="pixels")
    with pytest.raises(ValueError, match=r"seed -1 is not an integer in 0 .. 2\*\*64 - 1"):
        swarm_dds.parallel_env(tiny, seed=-1)
    with pytest.raises(ValueError, match=r"pooled 13 is not in 1..12"):
        swarm_dds.parallel_env(tiny, observation="compact", pooled=13)
    with pytest.raises(ValueError, match=r"policy 'nonsense'|unknown policy 'nonsense'"):
        e = swarm_dds.parallel_env(tiny)
        e.baseline("nonsense")


def test_bad_batches(scenarios):
    tiny = scenarios / "tiny.yaml"
    with pytest.raises(ValueError, match=r"num_envs 0 is not at least 1"):
        swarm_dds.VectorEnv(tiny, num_envs=0)
    with pytest.raises(ValueError, match=r"threads 0 is not at least 1"):
        swarm_dds.VectorEnv(tiny, num_envs=2, threads=0)
    batch = swarm_dds.VectorEnv(tiny, num_envs=2)
    with pytest.raises(ValueError, match=r"step\(\) before reset\(\)"):
        batch.step(np.zeros((2, 2), np.int64))
    batch.reset()
    with pytest.raises(ValueError, match=r"actions have shape \(2, 3\); expected \(2, 2\)"):
        batch.step(np.zeros((2, 3), np.int64))
    with pytest.raises(ValueError, match=r"action 7 of uav_1 in environment 1 is not one of 0 stay"):
        batch.step(np.array([[0, 0], [0, 7]]))
    with pytest.raises(ValueError, match=r"actions must be integers, not float64"):
        batch.step(np.zeros((2, 2)))
    batch.step(np.zeros((2, 2), np.int32))  # still steps
