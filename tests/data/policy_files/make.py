"""Remakes the hostile policy files of tests/test_policy_file.cpp from the fuzz
seeds (fuzz/corpus/policy_file/): each a valid file with a few bytes changed,
the way a fuzzer finding (or a review) had it. directory_member.pt is a
fuzzer artifact as found, not made here.
Usage: python3 tests/data/policy_files/make.py   (from the repository root)
"""
import pickletools
import struct
import zipfile

SEEDS = "fuzz/corpus/policy_file/"
OUT = "tests/data/policy_files/"


def rewrite(src, out, change=None, drop=(), rename=None):
    """A copy of zip `src` (stored), change(name, bytes) -> bytes per member,
    rename(name) -> name."""
    zin = zipfile.ZipFile(SEEDS + src)
    with zipfile.ZipFile(OUT + out, "w", zipfile.ZIP_STORED) as zout:
        for info in zin.infolist():
            if any(info.filename.endswith(d) for d in drop):
                continue
            data = zin.read(info.filename)
            if change:
                data = change(info.filename, data)
            name = rename(info.filename) if rename else info.filename
            zout.writestr(zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0)), data)


def replace(member, old, new):
    def change(name, data):
        if not name.endswith(member):
            return data
        assert old in data, (member, old)
        return data.replace(old, new, 1)
    return change


def pickle_patch(member, patch):
    """patch(ops, data) -> data, ops from pickletools.genops."""
    def change(name, data):
        if not name.endswith(member):
            return data
        return patch(list(pickletools.genops(data)), bytearray(data))
    return change


def first_binunicode_length(ops, data):
    pos = next(p for op, arg, p in ops if op.name == "BINUNICODE")
    data[pos + 1:pos + 5] = struct.pack("<I", 1476395012)  # the fuzzer's length
    return bytes(data)


def int_after(key, value):
    """The BININT1 right after the string `key` (and its BINPUT) set to value."""
    def patch(ops, data):
        i = next(i for i, (op, arg, p) in enumerate(ops) if op.name == "BINUNICODE" and arg == key)
        op, arg, pos = next(o for o in ops[i + 1:i + 3] if o[0].name == "BININT1")
        data[pos + 1] = value
        return bytes(data)
    return patch


def wide_int_after(key, value):
    """The BININT1 right after the string `key` made a 4-byte BININT of value."""
    def patch(ops, data):
        i = next(i for i, (op, arg, p) in enumerate(ops) if op.name == "BINUNICODE" and arg == key)
        op, arg, pos = next(o for o in ops[i + 1:i + 3] if o[0].name == "BININT1")
        return bytes(data[:pos]) + b"J" + struct.pack("<i", value) + bytes(data[pos + 2:])
    return patch


def head_weight(shape=None, strides=None):
    """The first tensor of shape (5, 4) (an actor's head weight) reshaped."""
    def patch(ops, data):
        for i, (op, arg, pos) in enumerate(ops):
            names = [o[0].name for o in ops[i:i + 9]]
            args = [o[1] for o in ops[i:i + 9]]
            # MARK BININT1 5 BININT1 4 TUPLE MARK BININT1 4 BININT1 1 TUPLE
            if names == ["MARK", "BININT1", "BININT1", "TUPLE", "MARK", "BININT1", "BININT1", "TUPLE", "NEWTRUE"] \
                    and args[1:3] == [5, 4] and args[5:7] == [4, 1]:
                if shape:
                    data[ops[i + 1][2] + 1], data[ops[i + 2][2] + 1] = shape
                if strides:
                    data[ops[i + 5][2] + 1], data[ops[i + 6][2] + 1] = strides
                return bytes(data)
        raise AssertionError("no (5, 4) tensor")
    return patch


# Fuzzer findings (scripts/fuzz.sh policy_file), remade small:
rewrite("torchscript_means.pt", "bad_torchscript.pt",
        replace("code/__torch__.py", b"return torch.mul(_0, 4.)", b"return torch.mul(_0, 4.) +"))
rewrite("torchscript_means.pt", "no_version.pt", drop=("/version",))
rewrite("mappo_policy.pt", "huge_string.pt", pickle_patch("data.pkl", first_binunicode_length))
rewrite("mappo_policy.pt", "huge_string_case.pt", pickle_patch("data.pkl", first_binunicode_length),
        rename=lambda name: name.replace("data.pkl", "data.pkL"))
rewrite("torchscript_means.pt", "class_constant.pt", replace("code/__torch__.py", b"__buffers__ = []", b"x = 1"))
rewrite("torchscript_means.pt", "typed_buffers.pt",
        replace("code/__torch__.py", b"__buffers__ = []", b"__buffers__ : Tensor"))
# Found by hand while seeding: an attribute the record's class lacks.
rewrite("mappo_policy.pt", "renamed_key.pt", replace("data.pkl", b"\x04\x00\x00\x00uavs", b"\x04\x00\x00\x00vavs"))
# Found by review of the loader, then checked:
rewrite("mappo_policy.pt", "wrong_shape.pt", pickle_patch("data.pkl", head_weight(shape=(4, 5), strides=(5, 1))))
rewrite("mappo_policy.pt", "tensor_overrun.pt", pickle_patch("data.pkl", head_weight(strides=(40, 1))))
rewrite("mappo_policy.pt", "huge_hidden.pt", pickle_patch("data.pkl", wide_int_after("hidden", 1 << 20)))
rewrite("mappo_policy.pt", "wide_hidden.pt", pickle_patch("data.pkl", int_after("hidden", 255)))
