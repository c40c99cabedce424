"""Wall-clock benchmark: drops started from several Python threads run in parallel (the GIL is
released while a drop runs). Runs N short drops of the thesis rig one after another, then on N
threads at once, and prints both wall times and their ratio.

    python crates/bbsim-py/benchmarks/threads.py [N] [END_TIME]
"""

import os
import sys
import threading
import time

import bbsim


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    end = sys.argv[2] if len(sys.argv) > 2 else "2 s"
    m = bbsim.Model.thesis_rig().with_set({"event.end_time": end})
    load = os.getloadavg()[0]
    bbsim.run(m.with_set({"event.end_time": "1.01 s"}))  # warm-up
    t0, c0 = time.perf_counter(), time.process_time()
    serial = [bbsim.run(m) for _ in range(n)]
    t_serial, c_serial = time.perf_counter() - t0, time.process_time() - c0
    results = [None] * n

    def one(i: int) -> None:
        results[i] = bbsim.run(m)

    threads = [threading.Thread(target=one, args=(i,)) for i in range(n)]
    t0, c0 = time.perf_counter(), time.process_time()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    t_threads, c_threads = time.perf_counter() - t0, time.process_time() - c0
    same = all(r.summary["bearings"] == serial[0].summary["bearings"] for r in results)
    print(f"bbsim {bbsim.__version__}, {n} drops of the thesis rig to {end}, {os.cpu_count()} cores")
    # CPU time over wall time: how many cores the process kept busy at once (1 while the GIL
    # serialises the drops)
    print(f"  one after another  {t_serial:7.2f} s wall, {c_serial:6.2f} s CPU ({c_serial / t_serial:.2f} cores busy)")
    print(f"  on {n} threads       {t_threads:7.2f} s wall, {c_threads:6.2f} s CPU ({c_threads / t_threads:.2f} cores busy)")
    print(f"  speed-up {t_serial / t_threads:.2f}x; load average before: {load:.1f}")
    print(f"  the same results: {same}")


if __name__ == "__main__":
    main()
