"""Long calls release the GIL: two threads simulate at the same time."""
import threading
import time

import auvform


def test_two_threads_simulate_concurrently(short_scenario):
    short_scenario.update({"integrator.t_final": 120})
    windows = {}

    def run(name):
        stamps = []
        auvform.simulate(short_scenario, callback=lambda t: stamps.append(time.perf_counter()))
        windows[name] = (stamps[0], stamps[-1])

    start = time.perf_counter()
    run("alone")
    alone = time.perf_counter() - start
    threads = [threading.Thread(target=run, args=(n,)) for n in ("a", "b")]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    both = time.perf_counter() - start
    (a0, a1), (b0, b1) = windows["a"], windows["b"]
    # Each thread's run started before the other's ended: they ran at once (with the GIL
    # held throughout, the second would start only after the first ended).
    assert a0 < b1 and b0 < a1
    print(f"one simulation {alone:.3f} s, two threads {both:.3f} s ({both / alone:.2f} x)")
