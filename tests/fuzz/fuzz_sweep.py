#!/usr/bin/python3
"""A mutation fuzzer for sweep files (grasp.sweep.expand: YAML and JSON, aliases, duplicate keys,
grids, every run key checked). Each input is a seed of SEEDS mutated a few times (bytes flipped,
inserted, deleted; YAML and JSON syntax, anchors, aliases, tags and huge numbers inserted; lines
and regions repeated); expand() must return runs or raise SweepError, and nothing else: any
other exception, more than 10 s on one input, or more than the memory limit (an allocation
beyond 1 GiB over the start raises MemoryError) is a finding, saved to WORK/artifacts/.

usage: fuzz_sweep.py SEEDS WORK SECONDS     (SECONDS 0: replay the seeds only)
GRASP_FUZZ_SECONDS in the environment overrides SECONDS. grasp must be importable.
Exit status: 0 when nothing was found, 1 otherwise.
"""
import os
import random
import resource
import signal
import sys
import time
from pathlib import Path

import grasp.sweep as sweep

TOKENS = [b"&a ", b"*a", b"&b ", b"*b", b"[", b"]", b"{", b"}", b": ", b"\n- ", b"<<: *a\n", b"!!binary ", b"!!float ",
          b"!!python/object/apply:os.system ['true']", b"1e30", b"10" * 20, b"-1", b"null", b"~", b"'", b'"', b"\t",
          b"\n  ", b", ", b"? ", b"---\n", b"...\n", b"%YAML 1.1\n", b"\x00", b"\xff", b"views", b"seed", b"grid",
          b"base", b"runs", b"camera.height", b"svm.cs", b"objects", b"mug", b"true", b".inf", b"NaN", b"0x10"]


class Hang(Exception):
    pass


def mutate(data: bytes, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 6)):
        at = rng.randint(0, len(b))
        kind = rng.randrange(6)
        if kind == 0 and b:
            b[min(at, len(b) - 1)] ^= 1 << rng.randrange(8)
        elif kind == 1:
            b[at:at] = rng.choice(TOKENS)
        elif kind == 2 and b:
            del b[at:at + rng.randint(1, 16)]
        elif kind == 3:
            b[at:at] = bytes([rng.randrange(256)])
        elif kind == 4 and b:  # repeat a region (grows lists, anchors, nesting)
            end = min(len(b), at + rng.randint(1, 64))
            b[at:at] = bytes(b[at:end]) * rng.randint(2, 20)
        elif kind == 5:  # repeat a line
            lines = bytes(b).split(b"\n")
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
            b = bytearray(b"\n".join(lines))
    return bytes(b[:sweep.MAX_FILE_BYTES + 1024])


def judge(path: Path) -> str:
    """'' when expand() answered as it must, else what went wrong."""
    signal.alarm(10)
    try:
        sweep.expand(path)
    except sweep.SweepError:
        pass
    except Hang:
        return "more than 10 s"
    except MemoryError:
        return "MemoryError"
    except Exception as e:  # noqa: BLE001  (this is what the fuzzer looks for)
        return f"{type(e).__name__}: {e}"
    finally:
        signal.alarm(0)
    return ""


def main() -> int:
    seeds_dir, work = Path(sys.argv[1]).resolve(), Path(sys.argv[2]).resolve()
    seconds = float(os.environ.get("GRASP_FUZZ_SECONDS", sys.argv[3]))
    (work / "artifacts").mkdir(parents=True, exist_ok=True)

    def on_alarm(signum, frame):
        raise Hang()
    signal.signal(signal.SIGALRM, on_alarm)
    # Memory: 1 GiB more than the interpreter and grasp hold now (RLIMIT_DATA covers mmap).
    start = int(open("/proc/self/statm").read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    limit = start + (1 << 30)
    resource.setrlimit(resource.RLIMIT_DATA, (limit, limit))
    os.chdir(work)  # relative paths a mutated sweep names resolve inside WORK
    seeds = sorted(p for p in seeds_dir.iterdir() if p.is_file())
    findings, runs = 0, 0
    for seed in seeds:  # the seeds themselves: every regression input
        problem = judge(seed)
        runs += 1
        if problem:
            findings += 1
            print(f"fuzz_sweep: {seed.name}: {problem}", flush=True)
    rng = random.Random(int(os.environ.get("GRASP_FUZZ_SEED", "1")))
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        seed = rng.choice(seeds)
        data = mutate(seed.read_bytes(), rng)
        path = work / ("input" + seed.suffix)
        path.write_bytes(data)
        problem = judge(path)
        runs += 1
        if problem:
            findings += 1
            kept = work / "artifacts" / f"finding-{findings}{seed.suffix}"
            kept.write_bytes(data)
            print(f"fuzz_sweep: {problem} (input kept in {kept})", flush=True)
            if findings >= 10:
                break
    print(f"fuzz_sweep: {runs} inputs in {seconds:g} s, {findings} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
