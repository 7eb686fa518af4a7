#!/usr/bin/env python3
"""Runs `sphereguard-bench --quick --no-plan --json FILE` and checks its `speed` object: every key of
issue 15 point 6 is a positive number, the CPU times sit beside them, the cold-cache rows cover the
scaling sizes from 1000 up (cold_distance_growth their largest over their smallest), and the
brute-force reference agrees with collide_configurations; and that the `machine` object holds the
clock probe at the start and at the end (positive GHz). Timings are never compared with targets
here.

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
    cold = speed.get("cold_distance_ns", {})
    sizes = sorted(int(k) for k in cold)
    if not sizes or sizes[0] != 1000 or len(sizes) < 2:
        out.append(f"cold_distance_ns: expected sizes 1000 and up, got {sizes}")
    elif any(not isinstance(v, (int, float)) or v <= 0 for v in cold.values()):
        out.append("cold_distance_ns: a time is not positive")
    else:
        growth = cold[str(sizes[-1])] / cold[str(sizes[0])]
        if abs(speed.get("cold_distance_growth", -1) - growth) > 1e-9 * growth:
            out.append(f"cold_distance_growth is not {growth}")
        collide = speed.get("cold_collide_ns", {})
        if sorted(int(k) for k in collide) != sizes or any(v <= 0 for v in collide.values()):
            out.append("cold_collide_ns: not one positive time per cold size")
        elif speed.get("cold_collide_largest_ns") != collide[str(sizes[-1])]:
            out.append("cold_collide_largest_ns is not the largest size's")
        cpu = speed.get("cold_cpu_ns", {})
        if sorted(cpu) != ["collide", "distance"]:
            out.append("cold_cpu_ns: expected distance and collide")
    return out


def machine_problems(machine):
    return [f"machine: missing or not positive: {k}" for k in ("clock_ghz_start", "clock_ghz_end")
            if not isinstance(machine.get(k), (int, float)) or machine[k] <= 0]


def main():
    if sys.argv[1:] == ["--self-test"]:
        good = {k: 1.0 for k in KEYS}
        good["cpu_ns"] = {k: 1.0 for k in KEYS}
        good["brute_force_disagreements"] = 0
        good["cold_distance_ns"] = {"1000": 2.0, "10000": 3.0}
        good["cold_distance_growth"] = 1.5
        good["cold_collide_ns"] = {"1000": 1.0, "10000": 1.0}
        good["cold_collide_largest_ns"] = 1.0
        good["cold_cpu_ns"] = {"distance": {}, "collide": {}}
        bad = dict(good)
        del bad["fk_collide_ns"]
        wrong_growth = dict(good, cold_distance_growth=2.0)
        machine = {"clock_ghz_start": 3.5, "clock_ghz_end": 3.4}
        if (problems(good) or not problems(bad) or not problems(wrong_growth)
                or machine_problems(machine)
                or not machine_problems(dict(machine, clock_ghz_end=0.0))):
            print("self-test failed", file=sys.stderr)
            return 1
        print("self-test: a missing key, a wrong cold growth and a missing clock probe are refused")
        return 0
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([sys.argv[1], "--quick", "--no-plan", "--quiet", "--json", f.name],
                       check=True, stdout=subprocess.DEVNULL)
        report = json.load(open(f.name))
    found = problems(report["speed"]) + machine_problems(report["machine"])
    for p in found:
        print(p, file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
