#!/usr/bin/env python3
"""Ingestion benchmark: `hydrotwin rainflow` on a 10-million-row CSV against
pandas.read_csv (its C reader) on the same file, in the same run.

    python3 services/benches/rainflow_ingest.py --hydrotwin target/release/hydrotwin

Needs numpy and pandas in the Python that runs it (`pip install pandas`).
It writes two files of ROWS rows each (`time_s,stress_hs_lug_mpa,p_lift_a_bar`,
about 40 bytes a row) into --dir:
- `few-cycles.csv`: a slow sine with small noise, counted with a 1 MPa
  hysteresis gate that drops the noise, so the output is a few hundred cycles;
- `many-cycles.csv`: white noise, so nearly every sample is a reversal and
  the output is millions of cycles (hundreds of MB of JSON).
Each command runs --repeats times in its own process; the script prints the
median wall time of each and their ratio, and the peak resident memory of
each process (getrusage of the child), which for `hydrotwin rainflow` must
not grow with the output: the cycles are written as they close.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time

PANDAS_READ = (
    "import sys, pandas\n"
    "frame = pandas.read_csv(sys.argv[1], engine='c', dtype='float64')\n"
    "assert len(frame) == int(sys.argv[2]), len(frame)\n"
)


def write_csv(path, rows, many_cycles):
    import numpy

    if os.path.exists(path) and os.path.getsize(path) > 0:
        return
    rng = numpy.random.default_rng(19)
    block = 1_000_000
    partial = path + ".partial"
    with open(partial, "w") as f:
        f.write("time_s,stress_hs_lug_mpa,p_lift_a_bar\n")
        for start in range(0, rows, block):
            n = min(block, rows - start)
            t = (numpy.arange(start, start + n) * 1e-3).round(3)
            if many_cycles:
                stress = rng.normal(80.0, 30.0, n)
            else:
                stress = 80.0 + 60.0 * numpy.sin(2 * numpy.pi * t / 40.0) + rng.normal(0.0, 0.05, n)
            pressure = 120.0 + 20.0 * numpy.sin(t) + rng.normal(0.0, 0.5, n)
            table = numpy.column_stack([t, stress, pressure])
            numpy.savetxt(f, table, fmt=["%.3f", "%.4f", "%.3f"], delimiter=",")
    os.replace(partial, path)


def timed_wait4(command, stdout):
    """Wall time, s, and this process's own peak RSS, MiB (wait4)."""
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=stdout, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        sys.exit(f"{' '.join(command)} failed with {process.returncode}")
    return wall, usage.ru_maxrss / 1024.0


def rainflow_command(hydrotwin, name, path):
    """`hydrotwin rainflow` on one of the files; the few-cycles file with a
    1 MPa hysteresis gate that drops its noise."""
    gate = ["--hysteresis", "1"] if name == "few-cycles" else []
    return [hydrotwin, "rainflow", "--input", path, "--column", "stress_hs_lug_mpa", *gate]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hydrotwin", required=True, help="path of the hydrotwin binary")
    parser.add_argument("--rows", type=int, default=10_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--dir", default=os.path.join(os.path.expanduser("~"), ".cache", "hydrotwin", "bench-data"))
    args = parser.parse_args()
    os.makedirs(args.dir, exist_ok=True)
    files = {}
    for name, many in [("few-cycles", False), ("many-cycles", True)]:
        path = os.path.join(args.dir, f"{name}-{args.rows}.csv")
        write_csv(path, args.rows, many)
        files[name] = path
    results = {}
    for name, path in files.items():
        for tool in ["pandas.read_csv", "hydrotwin rainflow"]:
            if tool == "pandas.read_csv":
                command = [sys.executable, "-c", PANDAS_READ, path, str(args.rows)]
            else:
                command = rainflow_command(args.hydrotwin, name, path)
            runs = [timed_wait4(command, subprocess.DEVNULL) for _ in range(args.repeats)]
            walls = [w for w, _ in runs]
            results[(name, tool)] = (statistics.median(walls), max(m for _, m in runs), walls)
    size = {name: os.path.getsize(path) / 2**20 for name, path in files.items()}
    output_bytes = {}
    for name, path in files.items():
        with subprocess.Popen(rainflow_command(args.hydrotwin, name, path), stdout=subprocess.PIPE) as p:
            total = 0
            while chunk := p.stdout.read(1 << 20):
                total += len(chunk)
            output_bytes[name] = total / 2**20
    print(f"{args.rows} rows, medians of {args.repeats} runs")
    print(f"{'file':<12} {'MiB in':>7} {'MiB out':>8} {'tool':<19} {'median s':>9} {'peak MiB':>9}  runs")
    for (name, tool), (median, peak, walls) in results.items():
        out = output_bytes[name] if tool.startswith("hydrotwin") else 0.0
        runs = " ".join(f"{w:.2f}" for w in walls)
        print(f"{name:<12} {size[name]:>7.0f} {out:>8.1f} {tool:<19} {median:>9.2f} {peak:>9.0f}  {runs}")
    for name in files:
        ratio = results[(name, "hydrotwin rainflow")][0] / results[(name, "pandas.read_csv")][0]
        print(f"{name}: hydrotwin rainflow / pandas.read_csv = {ratio:.2f}")


if __name__ == "__main__":
    main()
