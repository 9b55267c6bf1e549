#!/usr/bin/python3
"""Train a small policy in Python on the batched environment, export it as
TorchScript, and fly it in the DDS swarm (docs/python.md, "Training in Python").

    PYTHONPATH=build/python /usr/bin/python3 python/examples/train_policy.py \
        --scenario scenarios/default.yaml --minutes 5 --out model.pt
    build/bin/swarm run scenarios/default.yaml --policy torch:model.pt

The learner is PPO with one network shared by every UAV (each UAV an
independent learner on the team reward), over the observation planes the
TorchScript contract reads ([B, C, L, L] -> [B, 5] logits, docs/policies.md).
The networks cut what they read from the planes themselves (a window around
the UAV and a coarse pooled map, like the compact input of `swarm train`), so
a policy trained on one grid size runs on any other. Uses Debian's python3-torch; nothing else.
"""
import argparse
import pathlib
import sys
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "build" / "python"))
import swarm_dds  # noqa: E402


class Features(nn.Module):
    """What the networks read, cut from the planes inside the module (so the exported
    file needs nothing but the planes): an egocentric window of every plane around
    the UAV's own cell (zero beyond the grid) and the planes pooled to a coarse map,
    the two parts of the compact input `swarm train` builds in C++ (docs/learning.md)."""

    def __init__(self, position_channel: int, radius: int = 5, pooled: int = 8):
        super().__init__()
        self.position_channel = position_channel
        self.radius = radius
        self.pooled = pooled

    def forward(self, planes: torch.Tensor) -> torch.Tensor:
        batch, channels, side = planes.shape[0], planes.shape[1], planes.shape[2]
        r = self.radius
        cell = planes[:, self.position_channel].reshape(batch, -1).argmax(1)
        rows = (cell // side).unsqueeze(1) + torch.arange(2 * r + 1)  # in the padded planes' coordinates
        cols = (cell % side).unsqueeze(1) + torch.arange(2 * r + 1)
        padded = F.pad(planes, [r, r, r, r])
        window = padded[torch.arange(batch).reshape(batch, 1, 1, 1), torch.arange(channels).reshape(1, channels, 1, 1),
                        rows.reshape(batch, 1, 2 * r + 1, 1), cols.reshape(batch, 1, 1, 2 * r + 1)]
        coarse = F.adaptive_avg_pool2d(planes, self.pooled)
        return torch.cat([window.flatten(1), coarse.flatten(1)], 1)

    def size(self, channels: int) -> int:
        return channels * ((2 * self.radius + 1) ** 2 + self.pooled ** 2)


def mlp(inputs: int, width: int, outputs: int) -> nn.Sequential:
    return nn.Sequential(nn.Linear(inputs, width), nn.Tanh(), nn.Linear(width, width), nn.Tanh(),
                         nn.Linear(width, outputs))


class Actor(nn.Module):
    """Planes [B, C, L, L] -> logits [B, 5]: what `swarm run --policy torch:` runs."""

    def __init__(self, channels: int, position_channel: int, width: int = 128):
        super().__init__()
        self.features = Features(position_channel)
        self.net = mlp(self.features.size(channels), width, 5)
        nn.init.orthogonal_(self.net[-1].weight, 0.01)
        nn.init.zeros_(self.net[-1].bias)

    def forward(self, planes: torch.Tensor) -> torch.Tensor:
        return self.net(self.features(planes))


class Critic(nn.Module):
    def __init__(self, channels: int, position_channel: int, width: int = 128):
        super().__init__()
        self.features = Features(position_channel)
        self.net = mlp(self.features.size(channels), width, 1)

    def forward(self, planes: torch.Tensor) -> torch.Tensor:
        return self.net(self.features(planes)).squeeze(-1)


def evaluate(actor, scenario, seeds, policy_name):
    """Mean return and success over `seeds` with the single env, actions drawn from the actor."""
    env = swarm_dds.parallel_env(scenario)
    returns, successes = [], []
    generator = torch.Generator().manual_seed(12345)
    for seed in seeds:
        observations, _ = env.reset(seed=seed)
        while env.agents:
            if actor is None:
                actions = {a: int(torch.randint(5, (1,), generator=generator)) for a in env.agents}
            else:
                with torch.no_grad():
                    batch = torch.from_numpy(np.stack([observations[a] for a in env.agents]))
                    probabilities = torch.softmax(actor(batch), -1)
                    drawn = torch.multinomial(probabilities, 1, generator=generator).squeeze(-1)
                actions = {a: int(drawn[k]) for k, a in enumerate(env.agents)}
            observations, _, _, _, infos = env.step(actions)
        returns.append(infos[env.possible_agents[0]]["return"])
        successes.append(infos[env.possible_agents[0]]["success"])
    print(f"{policy_name:>8}: mean return {np.mean(returns):9.1f}, success {np.mean(successes):.2f} "
          f"on {len(seeds)} validation seeds")
    return float(np.mean(returns))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="scenarios/default.yaml")
    parser.add_argument("--out", default="model.pt", help="the TorchScript file to write")
    parser.add_argument("--minutes", type=float, default=5.0, help="training time (default 5)")
    parser.add_argument("--steps", type=int, default=0, help="stop after this many env steps instead")
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--rollout", type=int, default=64, help="steps per environment per update")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2, help="torch's threads (and the batch's)")
    parser.add_argument("--eval-episodes", type=int, default=10)
    args = parser.parse_args()

    torch.manual_seed(args.seed)
    torch.set_num_threads(args.threads)
    batch = swarm_dds.VectorEnv(args.scenario, num_envs=args.envs, seed=args.seed, observation="planes",
                                threads=args.threads, copy=True)
    channels = batch.single_observation_space.shape[0]
    position = swarm_dds.parallel_env(args.scenario).channel_names.index("position")
    actor, critic = Actor(channels, position), Critic(channels, position)
    optimiser = torch.optim.Adam(list(actor.parameters()) + list(critic.parameters()), lr=3e-4)
    gamma, lam, clip = 0.99, 0.95, 0.2
    n, k = batch.num_envs, batch.uav_count

    observations, _ = batch.reset()
    started, env_steps, updates, finished = time.time(), 0, 0, []
    while True:
        if args.steps and env_steps >= args.steps:
            break
        if not args.steps and time.time() - started >= 60 * args.minutes:
            break
        obs_buf, act_buf, logp_buf, val_buf, rew_buf, done_buf = [], [], [], [], [], []
        for _ in range(args.rollout):
            x = torch.from_numpy(observations).reshape(n * k, *observations.shape[2:])
            with torch.no_grad():
                logits, values = actor(x), critic(x)
                dist = torch.distributions.Categorical(logits=logits)
                actions = dist.sample()
            observations, rewards, terminations, truncations, infos = batch.step(actions.reshape(n, k).numpy())
            obs_buf.append(x)
            act_buf.append(actions)
            logp_buf.append(dist.log_prob(actions))
            val_buf.append(values)
            # Rewards scaled to O(1); an episode's end (mission or horizon) ends the return.
            rew_buf.append(torch.from_numpy(rewards.reshape(-1) / 100.0).float())
            done_buf.append(torch.from_numpy((terminations | truncations).reshape(-1)).float())
            finished += infos.get("episodes", [])
            env_steps += n
        with torch.no_grad():
            last = critic(torch.from_numpy(observations).reshape(n * k, *observations.shape[2:]))
        advantages, gae = [], torch.zeros(n * k)
        for t in reversed(range(args.rollout)):
            next_value = last if t == args.rollout - 1 else val_buf[t + 1]
            delta = rew_buf[t] + gamma * next_value * (1 - done_buf[t]) - val_buf[t]
            gae = delta + gamma * lam * (1 - done_buf[t]) * gae
            advantages.insert(0, gae)
        advantages = torch.cat(advantages)
        returns = advantages + torch.cat(val_buf)
        advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        data = torch.cat(obs_buf), torch.cat(act_buf), torch.cat(logp_buf), advantages, returns
        for _ in range(4):  # epochs
            order = torch.randperm(len(data[0]))
            for chunk in order.split(1024):
                obs, act, old_logp, adv, ret = (d[chunk] for d in data)
                dist = torch.distributions.Categorical(logits=actor(obs))
                ratio = torch.exp(dist.log_prob(act) - old_logp)
                policy_loss = -torch.min(ratio * adv, ratio.clamp(1 - clip, 1 + clip) * adv).mean()
                value_loss = 0.5 * (critic(obs) - ret).pow(2).mean()
                loss = policy_loss + value_loss - 0.01 * dist.entropy().mean()
                optimiser.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(list(actor.parameters()) + list(critic.parameters()), 0.5)
                optimiser.step()
        updates += 1
        if updates % 10 == 0 and finished:
            recent = finished[-20:]
            print(f"{env_steps:>8} env steps, {time.time() - started:6.0f} s: "
                  f"return {np.mean([e['return'] for e in recent]):8.1f}, "
                  f"success {np.mean([e['success'] for e in recent]):.2f} (last {len(recent)} episodes)",
                  flush=True)

    scripted = torch.jit.script(actor.eval())
    scripted.save(args.out)
    print(f"trained {env_steps} env steps in {time.time() - started:.0f} s; wrote {args.out}")
    if args.eval_episodes > 0:
        seeds = range(10000, 10000 + args.eval_episodes)  # validation seeds, never 0..199
        evaluate(None, args.scenario, seeds, "random")
        evaluate(scripted, args.scenario, seeds, "trained")


if __name__ == "__main__":
    main()
