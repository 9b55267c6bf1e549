"""Scripts two small TorchScript policies for the tests (python3-torch 1.13).

good: forward([B, C, L, L]) -> [B, 5] logits (the channel means, first five).
bad:  forward([B, C, L, L]) -> [B, 3], which breaks the contract.
Usage: make_torchscript.py GOOD.pt BAD.pt
"""
import sys

import torch


class ChannelMeans(torch.nn.Module):
    def forward(self, x):
        return 4.0 * x.mean(dim=(2, 3))[:, :5]


class WrongShape(torch.nn.Module):
    def forward(self, x):
        return x.mean(dim=(2, 3))[:, :3]


torch.jit.script(ChannelMeans()).save(sys.argv[1])
torch.jit.script(WrongShape()).save(sys.argv[2])
