"""Wall time, runs per second and memory of one sweep run end to end (local backend: every
core through rayon), measured in-process: the resident set (VmRSS) and its peak (VmHWM) of
this process after every chunk file, from /proc/self/status (Linux).

    PYTHONPATH=python python bench/sweep_cost.py SPEC --out DIR [--chunk-size 50]

Prints one line per chunk (runs done, elapsed s, VmRSS, VmHWM in MiB) and a summary with the
1-minute load average before and after (the machine may be shared). A DIR holding finished
chunks resumes: only the runs executed here are timed.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from arcbiped.sweep.runner import run_sweep


def memory_mib() -> tuple[float, float]:
    """(VmRSS, VmHWM) of this process, MiB."""
    fields = {}
    for line in Path("/proc/self/status").read_text().splitlines():
        key, _, value = line.partition(":")
        if key in ("VmRSS", "VmHWM"):
            fields[key] = int(value.split()[0]) / 1024.0
    return fields["VmRSS"], fields["VmHWM"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("spec")
    parser.add_argument("--out", required=True)
    parser.add_argument("--chunk-size", type=int, default=50)
    args = parser.parse_args()
    load_before = os.getloadavg()
    start = time.perf_counter()
    samples: list[tuple[int, float, float, float]] = []  # (runs done, s, VmRSS, VmHWM)

    def after_chunk(begin: int, stop: int) -> None:
        rss, hwm = memory_mib()
        done = (samples[-1][0] if samples else 0) + stop - begin
        samples.append((done, time.perf_counter() - start, rss, hwm))
        print(f"runs {done}: {samples[-1][1]:.1f} s, VmRSS {rss:.1f} MiB, VmHWM {hwm:.1f} MiB")

    result = run_sweep(
        args.spec,
        args.out,
        chunk_size=args.chunk_size,
        progress=False,
        after_chunk=after_chunk,
        figures=False,
    )
    wall = time.perf_counter() - start
    load_after = os.getloadavg()
    runs = result.runs_executed
    at_100 = next((s for s in samples if s[0] >= 100), None)
    print()
    print(f"spec {args.spec}: {runs} runs executed ({result.runs_resumed} already on disk)")
    print(f"wall {wall:.1f} s, {runs / wall:.2f} runs/s on {os.cpu_count()} cores")
    if at_100 is not None:
        print(f"at run {at_100[0]}: VmRSS {at_100[2]:.1f} MiB, VmHWM {at_100[3]:.1f} MiB")
    if samples:
        print(f"at the end: VmRSS {samples[-1][2]:.1f} MiB, VmHWM {samples[-1][3]:.1f} MiB")
    print(f"load average (1, 5, 15 min) before {load_before}, after {load_after}")


if __name__ == "__main__":
    main()
