"""A 1000-run campaign from Python against the same campaign from the `vs` command.

The campaign is the Ray example's (`python/examples/campaign.json`, here with 1000 runs of
a 3 s loop at a 1 ms step). Both sides run the same library function (vs-cli's `run_shard`) on the
same document; the command's time includes its process start and reading the file, which
are small next to the runs. Rounds alternate between the two so that both see the same load.
Prints one line of JSON with the minimum and median wall time of each, and the minimum and
median CPU time (user + system, all threads; for the command, of the child process), which
the other tenants of a shared machine disturb less than the wall time.

    python python/benches/campaign_speed.py --cli target/release/vs [--rounds 5] [--threads 2]
"""

import argparse
import json
import os
import pathlib
import resource
import statistics
import subprocess
import tempfile
import time

import vs

CAMPAIGN = pathlib.Path(__file__).resolve().parents[1] / "examples" / "campaign.json"


def description(runs):
    doc = json.loads(CAMPAIGN.read_text())
    doc["runs"] = runs
    return doc


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True, help="the vs binary (cargo build --release -p vs-cli)")
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    doc = description(args.runs)
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SLURM_", "JOB_COMPLETION"))}
    python_times, cli_times = [], []
    python_cpu, cli_cpu = [], []
    with tempfile.TemporaryDirectory() as directory:
        path = os.path.join(directory, "campaign.json")
        with open(path, "w") as f:
            json.dump(doc, f)
        command = [args.cli, "campaign", path, "--threads", str(args.threads), "--json"]
        # One warm-up of each (page cache, thread pools).
        summary = vs.campaign(doc, threads=args.threads).summary()
        cli_out = json.loads(subprocess.run(command, check=True, capture_output=True, env=env).stdout)
        for _ in range(args.rounds):
            start, cpu = time.perf_counter(), time.process_time()
            vs.campaign(doc, threads=args.threads)
            python_times.append(time.perf_counter() - start)
            python_cpu.append(time.process_time() - cpu)
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True, env=env)
            cli_times.append(time.perf_counter() - start)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cli_cpu.append(
                after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
            )
    print(
        json.dumps(
            {
                "runs": args.runs,
                "threads": args.threads,
                "python_min_s": min(python_times),
                "python_median_s": statistics.median(python_times),
                "cli_min_s": min(cli_times),
                "cli_median_s": statistics.median(cli_times),
                "ratio_min": min(python_times) / min(cli_times),
                "python_cpu_min_s": min(python_cpu),
                "python_cpu_median_s": statistics.median(python_cpu),
                "cli_cpu_min_s": min(cli_cpu),
                "cli_cpu_median_s": statistics.median(cli_cpu),
                "cpu_ratio_min": min(python_cpu) / min(cli_cpu),
                "failed": summary["failed"],
                "cli_keys": sorted(cli_out)[:5],
            }
        )
    )


if __name__ == "__main__":
    main()
