#!/usr/bin/env python3
"""Runs `sphereguard-bench --quick --no-plan --json FILE` and checks its `speed` object: every key of
issue 15 point 6 (but the cold-cache ones, which have no row yet) is a positive number, the CPU
times sit beside them, and the brute-force reference agrees with collide_configurations. Timings
are never compared with targets here.

Usage: bench_speed_check.py SPHEREGUARD_BENCH
       bench_speed_check.py --self-test   a speed object with a key missing must be refused
"""
import json
import subprocess
import sys
import tempfile

KEYS = ["collide_random_ns", "collide_poses_ns", "fk_collide_ns", "fk_collide_covering_ns",
        "distance_ns", "batch_fk_collide_per_s", "brute_force_collide_ns"]


def problems(speed):
    out = [f"missing or not positive: {k}" for k in KEYS
           if not isinstance(speed.get(k), (int, float)) or speed[k] <= 0]
    out += [f"no CPU time for {k}" for k in KEYS if k.endswith("_ns") and k not in
            speed.get("cpu_ns", {})]
    if speed.get("brute_force_disagreements") != 0:
        out.append(f"brute force disagrees: {speed.get('brute_force_disagreements')}")
    if "cold_distance_ns" in speed:
        out.append("cold_distance_ns present without a cold-cache row")
    return out


def main():
    if sys.argv[1:] == ["--self-test"]:
        good = {k: 1.0 for k in KEYS}
        good["cpu_ns"] = {k: 1.0 for k in KEYS}
        good["brute_force_disagreements"] = 0
        bad = dict(good)
        del bad["fk_collide_ns"]
        if problems(good) or not problems(bad):
            print("self-test failed", file=sys.stderr)
            return 1
        print("self-test: a missing key is refused")
        return 0
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([sys.argv[1], "--quick", "--no-plan", "--quiet", "--json", f.name],
                       check=True, stdout=subprocess.DEVNULL)
        report = json.load(open(f.name))
    found = problems(report["speed"])
    for p in found:
        print(p, file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
