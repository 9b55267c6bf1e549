"""swarm-dds from Python: the UAV swarm's target search as a PettingZoo-style
parallel environment, and a batched form for training, both stepping the C++
environment that `swarm episode` and the DDS swarm run (docs/python.md).

    import swarm_dds
    env = swarm_dds.parallel_env("scenarios/default.yaml", seed=0)
    observations, infos = env.reset()
"""
import os as _os

_here = _os.path.dirname(_os.path.abspath(__file__))
# torch: policies in a Team load the build's libtorch plugin (beside `swarm`).
_plugin = _os.path.join(_here, "..", "..", "bin", "libswarm_torch.so")
if "SWARM_TORCH_PLUGIN" not in _os.environ and _os.path.exists(_plugin):
    _os.environ["SWARM_TORCH_PLUGIN"] = _os.path.normpath(_plugin)

from . import _core, spaces  # noqa: E402
from .parallel import ParallelEnv, BaselineTeam, parallel_env  # noqa: E402
from .vector import VectorEnv  # noqa: E402

ACTIONS = _core.ACTIONS
ACTION_NAMES = ("stay", "north", "south", "west", "east")


def scenario_keys():
    """Every scenario key with its default and allowed values, as `swarm keys` lists them."""
    return _core.scenario_keys()


def vector_env(scenario, num_envs=16, **options) -> VectorEnv:
    """N environments stepped in C++ in one call; see VectorEnv."""
    return VectorEnv(scenario, num_envs, **options)


__all__ = ["ParallelEnv", "BaselineTeam", "VectorEnv", "parallel_env", "vector_env", "scenario_keys", "spaces",
           "ACTIONS", "ACTION_NAMES"]
