#!/usr/bin/env python3
"""Speed of the Python package (run in the venv of scripts/python-test.sh):

  target/python-venv/bin/python scripts/bench-python.py [--quick]

1. hiirs.evaluate on 10,000 HIIRS designs drawn uniformly on the paper's ranges (target ≤ 1 s);
2. the per-call overhead of one design: hiirs.evaluate({...}) minus the engine alone on the
   same design (target ≤ 20 µs);
3. pymoo NSGA-II 100 × 200 on hiirs.pymoo.DesignProblem (target ≤ 10 s);
4. hiirs.distributed.simulate_many on a 2-worker LocalCluster vs the same designs serially on
   one thread (target speed-up ≥ 1.7 on 2 cores).

Wall times depend on what else runs: the CPU time of this process (all threads) is printed
too, and the load average before each figure.
"""

import os
import sys
import time

import numpy as np

import hiirs


def load():
    return os.getloadavg()[0]


def timed(f, repeats=1):
    best_wall, best_cpu = float("inf"), float("inf")
    for _ in range(repeats):
        w, c = time.perf_counter(), time.process_time()
        out = f()
        best_wall = min(best_wall, time.perf_counter() - w)
        best_cpu = min(best_cpu, time.process_time() - c)
    return out, best_wall, best_cpu


def bench_evaluate(n=10_000):
    rng = np.random.default_rng(2023)
    designs = {k: rng.uniform(lo, hi, n) for k, (lo, hi) in hiirs.PAPER_VARIABLES.items()}
    _, wall, cpu = timed(lambda: hiirs.evaluate(designs), repeats=3)
    print(f"evaluate {n} designs: {wall:.3f} s wall, {cpu:.3f} s CPU "
          f"({cpu / n * 1e6:.0f} µs CPU a design; load {load():.1f})  target ≤ 1 s")


def bench_overhead(repeats=1000, rounds=10):
    design = {"hiirs.cylinder_bore": 0.04}
    hiirs.evaluate(design)
    calls, engines, cpu_calls, cpu_engines = [], [], [], []
    for _ in range(rounds):  # interleaved, so that both see the same load
        c = time.process_time()
        engines.append(hiirs._hiirs._engine_seconds_per_design(repeats))
        cpu_engines.append((time.process_time() - c) / repeats)
        start, c = time.perf_counter(), time.process_time()
        for _ in range(repeats):
            hiirs.evaluate(design)
        calls.append((time.perf_counter() - start) / repeats)
        cpu_calls.append((time.process_time() - c) / repeats)
    call, engine = min(calls), min(engines)
    cpu_call, cpu_engine = min(cpu_calls), min(cpu_engines)
    print(f"one design: {call * 1e6:.1f} µs a call, engine alone {engine * 1e6:.1f} µs, "
          f"overhead {(call - engine) * 1e6:.1f} µs wall; CPU {cpu_call * 1e6:.1f} vs "
          f"{cpu_engine * 1e6:.1f} µs, overhead {(cpu_call - cpu_engine) * 1e6:.1f} µs "
          f"(fastest of {rounds} rounds of {repeats}; load {load():.1f})  target ≤ 20 µs")


def bench_pymoo(population=100, generations=200):
    import hiirs.pymoo
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    problem = hiirs.pymoo.DesignProblem()
    result, wall, cpu = timed(lambda: minimize(problem, NSGA2(pop_size=population),
                                               ("n_gen", generations), seed=1))
    print(f"pymoo NSGA-II {population} × {generations}: {wall:.2f} s wall, {cpu:.2f} s CPU, "
          f"hypervolume {hiirs.hypervolume(result.F):.4f} (load {load():.1f})  target ≤ 10 s")
    ours, wall, cpu = timed(lambda: hiirs.pareto(population=population, generations=generations - 1))
    print(f"  (hiirs.pareto, same budget: {wall:.2f} s wall, hypervolume {ours['hypervolume']:.4f})")


def _cpu_seconds():
    import resource

    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def bench_distributed(designs=16, seeds=1, duration=4.0):
    from distributed import Client, LocalCluster

    import hiirs.distributed

    batch = {"hiirs.external_resistance": np.linspace(5.0, 200.0, designs)}
    serial, serial_wall, serial_cpu = timed(
        lambda: hiirs.simulate_designs(batch, seeds=seeds, duration=duration, threads=1))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.run(lambda: hiirs.evaluate())  # import and warm up the workers
        idle = client.run(_cpu_seconds)
        time.sleep(3.0)
        before = client.run(_cpu_seconds)
        # What an idle worker spends (heartbeats, profiler, event loop), CPU s per second.
        background = max(before[w] - idle[w] for w in before) / 3.0
        spread, wall, _ = timed(lambda: hiirs.distributed.simulate_many(
            client, batch, seeds=seeds, duration=duration))
        after = client.run(_cpu_seconds)
    used = [after[w] - before[w] for w in after]
    busiest = max(used)
    # On two free cores a worker's wall time is its work plus its background at 1 s/s.
    work = busiest - background * wall
    estimate = serial_cpu / (work * (1.0 + background))
    same = all(np.array_equal(spread[k], serial[k]) for k in serial)
    # On a shared machine the wall clock measures the other users too: the CPU-time ratio
    # (serial CPU over the busiest worker's CPU) is the speed-up on two free cores.
    print(f"simulate_many {designs} designs × {seeds} roads × {duration} s: serial "
          f"{serial_wall:.2f} s wall ({serial_cpu:.2f} s CPU), 2 workers {wall:.2f} s wall "
          f"(workers {' + '.join(f'{u:.2f}' for u in used)} s CPU); speed-up {serial_wall / wall:.2f} wall, "
          f"{serial_cpu / busiest:.2f} CPU; on two free cores ≈ {estimate:.2f} (idle worker "
          f"background {background * 100:.1f} % of a core); identical {same} "
          f"(load {load():.1f})  target ≥ 1.7")


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    bench_evaluate()
    bench_overhead(300 if quick else 1000)
    bench_pymoo(*((40, 50) if quick else (100, 200)))
    bench_distributed(*((4, 1, 2.0) if quick else (16, 1, 4.0)))
