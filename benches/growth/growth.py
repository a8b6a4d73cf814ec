#!/usr/bin/env python3
"""Growth with the work (issue 22): agent-steps/s and peak memory of BRW, ANT and TeSLiSMA
over fields 33², 100², 512², 2048² and teams of 1, 10, 100, 1000 agents.

Each configuration is one `usar bench` process (release, headless) on a generated field, a
fixed step budget, its peak resident memory read from the kernel (wait4's ru_maxrss). Writes
target/growth/growth.csv, a Markdown table on stdout and target/growth/growth.svg (no
plotting library: a plain SVG). Run it through benches/growth/run."""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

SIZES = [33, 100, 512, 2048]
TEAMS = [1, 10, 100, 1000]
MODELS = ["brw", "ant", "teslisma"]
# Victims and generator agents per field size (the dissertation's 33² and 100² fields; more
# generators on the large ones so the walks open them up).
FIELD = {33: (1, 2), 100: (7, 3), 512: (7, 8), 2048: (7, 20)}
# Agent-steps each configuration runs: enough to time, short enough for the whole table.
BUDGET = {"brw": 4_000_000, "ant": 2_000_000, "teslisma": 200_000}


def field(usar, out, size):
    path = os.path.join(out, f"f{size}.map")
    if not os.path.exists(path):
        victims, generators = FIELD[size]
        subprocess.run([usar, "generate", "--size", f"{size}x{size}", "--victims", str(victims), "--generators",
                        str(generators), "--seed", "1", "--out", path], check=True, stdout=subprocess.DEVNULL)
    return path


def measure(usar, path, model, agents, steps):
    cmd = [usar, "bench", "--map", path, "--model", model, "--agents", str(agents), "--runs", "1",
           "--stop", "max-steps", "--max-steps", str(steps), "--json"]
    # stderr to a file: a pipe left unread could fill and stall the child.
    with tempfile.TemporaryFile() as log:
        child = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=log)
        out = child.stdout.read()
        _, status, usage = os.wait4(child.pid, 0)
        log.seek(0)
        err = log.read()
    if status != 0:
        return {"note": "refused: " + err.decode().strip().splitlines()[-1].removeprefix("error: ")}
    run = json.loads(out)["runs"][0]
    return {"agent_steps_per_s": run["agent_steps"] / run["seconds"], "peak_mb": usage.ru_maxrss / 1024,
            "steps": run["steps"], "agent_steps": run["agent_steps"]}


def svg(rows, path):
    """Agent-steps/s (top) and peak memory (bottom) against team size, a panel per model, a
    line per field size, both axes logarithmic."""
    w, h, pad = 300, 200, 50
    colours = {33: "#1b9e77", 100: "#d95f02", 512: "#7570b3", 2048: "#e7298a"}
    metrics = [("agent_steps_per_s", "agent-steps/s"), ("peak_mb", "peak MB")]
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{3 * w + 80}" height="{2 * (h + 30) + 20}" '
             'font-family="sans-serif" font-size="11">', f'<rect width="100%" height="100%" fill="white"/>']
    for row, (key, label) in enumerate(metrics):
        values = [r[key] for r in rows if r.get(key)]
        if not values:
            continue
        lo, hi = math.floor(math.log10(min(values))), math.ceil(math.log10(max(values)))
        hi = max(hi, lo + 1)
        y0 = row * (h + 30)
        parts.append(f'<text x="12" y="{y0 + h / 2}" transform="rotate(-90 12 {y0 + h / 2})" text-anchor="middle">{label}</text>')
        for m, model in enumerate(MODELS):
            x0 = m * w
            sx = lambda a: x0 + pad + (w - pad - 10) * math.log10(a) / 3
            sy = lambda v: y0 + 10 + (h - pad) * (hi - math.log10(v)) / (hi - lo)
            parts.append(f'<rect x="{x0 + pad}" y="{y0 + 10}" width="{w - pad - 10}" height="{h - pad}" fill="none" stroke="#888"/>')
            parts.append(f'<text x="{x0 + pad + (w - pad) / 2}" y="{y0 + h - 6}" text-anchor="middle">{model}: agents</text>')
            for a in TEAMS:
                parts.append(f'<text x="{sx(a)}" y="{y0 + h - pad + 24}" text-anchor="middle">{a}</text>')
            for e in range(lo, hi + 1):
                parts.append(f'<text x="{x0 + pad - 4}" y="{sy(10 ** e) + 4}" text-anchor="end">1e{e}</text>')
            for size in SIZES:
                pts = [(sx(r["agents"]), sy(r[key])) for r in rows if r["model"] == model and r["size"] == size and r.get(key)]
                if pts:
                    d = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
                    parts.append(f'<polyline points="{d}" fill="none" stroke="{colours[size]}" stroke-width="2"/>')
                    parts.extend(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3" fill="{colours[size]}"/>' for x, y in pts)
    for i, size in enumerate(SIZES):
        parts.append(f'<text x="{3 * w + 10}" y="{24 + 14 * i}" fill="{colours[size]}">{size}×{size}</text>')
    parts.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(parts) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--usar", default="target/release/usar")
    ap.add_argument("--out", default="target/growth")
    ap.add_argument("--sizes", type=int, nargs="+", default=SIZES)
    ap.add_argument("--teams", type=int, nargs="+", default=TEAMS)
    ap.add_argument("--models", nargs="+", default=MODELS)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for size in args.sizes:
        path = field(args.usar, args.out, size)
        for model in args.models:
            for agents in args.teams:
                steps = max(20, min(100_000, BUDGET[model] // agents))
                row = {"model": model, "size": size, "agents": agents, "steps": steps, "agent_steps_per_s": None, "peak_mb": None}
                print(f"{model} x{agents} on {size}x{size}, {steps} steps", file=sys.stderr, flush=True)
                row.update(measure(args.usar, path, model, agents, steps))
                rows.append(row)
    with open(os.path.join(args.out, "growth.csv"), "w", newline="") as f:
        out = csv.DictWriter(f, ["model", "size", "agents", "steps", "agent_steps", "agent_steps_per_s", "peak_mb", "note"])
        out.writeheader()
        out.writerows(rows)
    svg(rows, os.path.join(args.out, "growth.svg"))
    print("| model | field | agents | steps | M agent-steps/s | peak memory |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in rows:
        if r["agent_steps_per_s"]:
            print(f"| {r['model']} | {r['size']}² | {r['agents']} | {r['steps']} | {r['agent_steps_per_s'] / 1e6:.3g} | {r['peak_mb']:.0f} MB |")
        else:
            print(f"| {r['model']} | {r['size']}² | {r['agents']} | | | {r.get('note', '')} |")


if __name__ == "__main__":
    main()
