"""swarm run --record: one frame a step, agreeing with the run's own figures.

Runs two lockstep episodes over DDS with a recording and --json, then checks
that the recording has exactly one frame per step of each episode (t = 1 ..
length), that each episode's last frame has the run's return, verified count
and false claims, that every claim event is counted (claims verified = the
verified count, false claims = the false-claim count), that the maps decode to
one byte per cell, and that recording changed nothing: the digest equals the
in-process `swarm episode`'s.
Usage: /usr/bin/python3 view_record_test.py <swarm> <scenario> <domain> <out-dir>
"""
import base64
import json
import os
import subprocess
import sys

swarm, scenario, domain, out = sys.argv[1:5]
os.makedirs(out, exist_ok=True)
recording = os.path.join(out, "run.jsonl")
episodes_json = os.path.join(out, "run.json")
for f in (recording, episodes_json):
    if os.path.exists(f):
        os.remove(f)


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


common = [scenario, "--episodes", "2", "--seed", "11", "--quiet"]
run = subprocess.run([swarm, "run", *common, "--domain", domain, "--record", recording, "--json", episodes_json],
                     capture_output=True, text=True, timeout=240)
if run.returncode != 0:
    fail("swarm run --record failed (%d): %s" % (run.returncode, run.stderr[-2000:]))
in_process = subprocess.run([swarm, "episode", *common], capture_output=True, text=True, timeout=240)
digest_of = lambda text: [l for l in text.splitlines() if l.startswith("digest")]
if digest_of(run.stdout) != digest_of(in_process.stdout) or not digest_of(run.stdout):
    fail("recording changed the run: %s against %s" % (digest_of(run.stdout), digest_of(in_process.stdout)))

episodes = [json.loads(line) for line in open(episodes_json)]
frames = [json.loads(line) for line in open(recording)]
if len(frames) != sum(e["length"] for e in episodes):
    fail("%d frames for episodes of lengths %s" % (len(frames), [e["length"] for e in episodes]))
at = 0
for number, episode in enumerate(episodes):
    mine = frames[at:at + episode["length"]]
    at += episode["length"]
    if [f["t"] for f in mine] != list(range(1, episode["length"] + 1)) or {f["episode"] for f in mine} != {number}:
        fail("episode %d: frames are not t = 1..%d" % (number, episode["length"]))
    last = mine[-1]
    if not last["done"] or abs(last["return"] - episode["return"]) > 1e-3 * max(1, abs(episode["return"])):
        fail("episode %d: last frame return %s, run %s" % (number, last["return"], episode["return"]))
    if last["verified"] != episode["verified"] or last["false_claims"] != episode["false_claims"]:
        fail("episode %d: last frame %d verified / %d false, run %d / %d" % (
            number, last["verified"], last["false_claims"], episode["verified"], episode["false_claims"]))
    if last["synced"] != episode["records_synced"]:
        fail("episode %d: last frame %d records synchronised, run %d" % (number, last["synced"], episode["records_synced"]))
    texts = [e["text"] for f in mine for e in f["events"]]
    if sum(": target verified" in t for t in texts) != episode["verified"]:
        fail("episode %d: claim events do not match %d verified: %s" % (number, episode["verified"], texts))
    if sum("false claim at" in t for t in texts) != episode["false_claims"]:
        fail("episode %d: false-claim events do not match %d" % (number, episode["false_claims"]))
    if not texts or not texts[0].startswith("episode %d (seed %d) starts" % (number, 11 + number)):
        fail("episode %d: its first event is %r" % (number, texts[:1]))
    cells = last["grid"] ** 2
    if len(base64.b64decode(last["m_t"])) != cells or len(base64.b64decode(last["m_u"])) != cells:
        fail("the maps do not decode to %d bytes" % cells)
    if len(last["uavs"]) != 3 or sum(t["verified"] for t in last["targets"]) != episode["verified"]:
        fail("episode %d: %d UAVs, %d targets marked verified" % (
            number, len(last["uavs"]), sum(t["verified"] for t in last["targets"])))
    blocked_steps = sum(u["state"] == "blocked" for f in mine for u in f["uavs"])
    if blocked_steps != episode["blocked_steps"]:
        fail("episode %d: %d blocked UAV-steps drawn, the run counted %d" % (number, blocked_steps, episode["blocked_steps"]))
print("%d frames for %d episodes agree with the run" % (len(frames), len(episodes)))
