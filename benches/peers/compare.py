"""The side-by-side benchmark (issue 9), driven by ./run: usar, krABMaga, Mesa and a raw loop
on the same fields and models. First the three frameworks must agree on the mean steps to
the first victim (Welch's t-test); then each is timed on fixed step budgets, and the table
of agent-steps/s and ratios is printed and written to target/peers/results.md (+ .json)."""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

from scipy import stats

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(ROOT, "target", "peers")
USAR = os.path.join(ROOT, "target", "release", "usar")
PEERS = {
    "usar": [USAR, "bench", "--json"],
    "krabmaga": [os.path.join(OUT, "release", "krabmaga")],
    "mesa": [sys.executable, os.path.join(ROOT, "benches", "peers", "mesa", "peer.py")],
    "raw-loop": [os.path.join(OUT, "release", "raw")],
}
# Fields as the dissertation sizes them (SPEC §3: at most 3 victims on 33x33, 7 on 100x100).
FIELDS = {33: (3, 2), 100: (7, 3), 512: (12, 4)}


def field(size):
    path = os.path.join(OUT, "fields", f"f{size}.map")
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        victims, generators = FIELDS[size]
        subprocess.run([USAR, "generate", "--size", f"{size}x{size}", "--victims", str(victims), "--generators",
                        str(generators), "--seed", "1", "--out", path], check=True, stdout=subprocess.DEVNULL)
    return path


def run(peer, path, model, runs, seed, stop, max_steps, agents=10):
    cmd = PEERS[peer] + ["--map", path, "--model", model, "--agents", str(agents), "--runs", str(runs),
                         "--seed", str(seed), "--stop", stop, "--max-steps", str(max_steps)]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def agreement(args, log):
    """Mean steps to the first victim on the 33x33 field: every pair of frameworks, Welch's t."""
    path, rows = field(33), []
    for model in ("brw", "ant"):
        samples = {}
        for peer, runs in (("usar", args.agree_runs), ("krabmaga", args.agree_runs), ("mesa", args.agree_runs_mesa)):
            # Different seeds for each, so that the Rust peers' streams are not shared either.
            seed = {"usar": 0, "krabmaga": 100_000, "mesa": 200_000}[peer]
            d = run(peer, path, model, runs, seed, "first-victim", 1_000_000)
            samples[peer] = [r["discovery"] for r in d["runs"]]
            log(f"  agreement {model}: {peer} {runs} runs, mean {statistics.mean(samples[peer]):.1f}")
        for a, b in (("usar", "krabmaga"), ("usar", "mesa"), ("krabmaga", "mesa")):
            t, p = stats.ttest_ind(samples[a], samples[b], equal_var=False)
            rows.append({"model": model, "a": a, "b": b, "mean_a": statistics.mean(samples[a]), "sd_a": statistics.stdev(samples[a]),
                         "n_a": len(samples[a]), "mean_b": statistics.mean(samples[b]), "sd_b": statistics.stdev(samples[b]),
                         "n_b": len(samples[b]), "t": float(t), "p": float(p)})
    return rows


def timing(args, log):
    """Median agent-steps/s over repeated fixed-budget runs, per field size, model and peer."""
    rows = []
    for size in args.sizes:
        path = field(size)
        for model in ("brw", "ant"):
            row = {"size": size, "model": model}
            for peer in PEERS:
                repeats = args.repeats_mesa if peer == "mesa" else args.repeats
                d = run(peer, path, model, repeats, 0, "max-steps", args.steps)
                rates = [r["agent_steps"] / r["seconds"] for r in d["runs"]]
                row[peer] = statistics.median(rates)
                log(f"  {size}x{size} {model} {peer}: {row[peer] / 1e6:.3f} M agent-steps/s (median of {repeats})")
            rows.append(row)
    return rows


def setup_share(args, log):
    """usar's set-up (world build, a reset per run, teardown) against a campaign of 33x33 runs with 3 agents."""
    d = run("usar", field(33), "brw", args.setup_runs, 0, "first-victim", 1_000_000, agents=3)
    setup = d["build_seconds"] + d["teardown_seconds"] + sum(r["reset_seconds"] for r in d["runs"])
    stepping = sum(r["seconds"] for r in d["runs"])
    share = setup / (setup + stepping)
    log(f"  set-up {100 * share:.2f} % of {setup + stepping:.3f} s over {args.setup_runs} runs")
    return {"runs": args.setup_runs, "setup_seconds": setup, "stepping_seconds": stepping, "share": share,
            "reset_mean_us": 1e6 * sum(r["reset_seconds"] for r in d["runs"]) / len(d["runs"]), "build_ms": 1e3 * d["build_seconds"]}


def markdown(agree, times, setup, args):
    m = lambda v: f"{v / 1e6:.3f}"
    lines = ["### Agreement: mean steps to the first victim, 33×33, 10 agents", "",
             "| model | A | mean ± sd (n) | B | mean ± sd (n) | Welch t | p |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for r in agree:
        lines.append(f"| {r['model']} | {r['a']} | {r['mean_a']:.1f} ± {r['sd_a']:.1f} ({r['n_a']}) | {r['b']} | "
                     f"{r['mean_b']:.1f} ± {r['sd_b']:.1f} ({r['n_b']}) | {r['t']:.2f} | {r['p']:.3f} |")
    lines += ["", f"### Speed: M agent-steps/s, median of {args.repeats} runs ({args.repeats_mesa} for Mesa) of {args.steps} steps, 10 agents, one core", "",
              "| field | model | usar | krABMaga | Mesa | raw loop | usar / krABMaga | usar / Mesa | raw loop / usar |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in times:
        lines.append(f"| {r['size']}×{r['size']} | {r['model']} | {m(r['usar'])} | {m(r['krabmaga'])} | {m(r['mesa'])} | {m(r['raw-loop'])} | "
                     f"{r['usar'] / r['krabmaga']:.2f} | {r['usar'] / r['mesa']:.0f} | {r['raw-loop'] / r['usar']:.2f} |")
    lines += ["", f"### usar's set-up: {setup['runs']} BRW runs to the first victim, 33×33, 3 agents", "",
              f"World built once in {setup['build_ms']:.2f} ms, reset {setup['reset_mean_us']:.1f} µs a run on average: "
              f"set-up {100 * setup['share']:.2f} % of the campaign's {setup['setup_seconds'] + setup['stepping_seconds']:.3f} s."]
    return "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="fewer runs: a check that everything works, not a measurement")
    p.add_argument("--sizes", type=int, nargs="+", default=[33, 100, 512], choices=sorted(FIELDS))
    p.add_argument("--steps", type=int, default=2000, help="the step budget of each timed run")
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--repeats-mesa", type=int, default=3)
    p.add_argument("--agree-runs", type=int, default=1000)
    p.add_argument("--agree-runs-mesa", type=int, default=300)
    p.add_argument("--setup-runs", type=int, default=5000)
    p.add_argument("--alpha", type=float, default=0.001, help="agreement fails below this p (six tests: about 0.6 %% false alarms)")
    args = p.parse_args()
    if args.quick:
        args.steps, args.repeats, args.repeats_mesa, args.agree_runs, args.agree_runs_mesa, args.setup_runs = 300, 2, 1, 100, 50, 200
    start = time.time()
    log = lambda s: print(s, file=sys.stderr, flush=True)
    log("agreement (first-victim runs):")
    agree = agreement(args, log)
    log("timing (fixed step budgets):")
    times = timing(args, log)
    log("usar's set-up share:")
    setup = setup_share(args, log)
    text = markdown(agree, times, setup, args)
    with open(os.path.join(OUT, "results.md"), "w") as f:
        f.write(text)
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump({"agreement": agree, "timing": times, "setup": setup, "args": vars(args)}, f, indent=1)
    print(text)
    print(f"(written to {os.path.relpath(OUT, ROOT)}/results.md and results.json in {time.time() - start:.0f} s)")
    failed = [r for r in agree if r["p"] < args.alpha]
    if failed:
        for r in failed:
            print(f"DISAGREE: {r['model']} {r['a']} {r['mean_a']:.1f} vs {r['b']} {r['mean_b']:.1f}, p = {r['p']:.2g}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
