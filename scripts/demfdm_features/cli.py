"""The command line of scripts/bench_features."""
import argparse
import csv
import os
import sys
import time

from . import coupled_rows, engine_rows

COLUMNS = ("side", "feature", "on_us", "off_us", "cost_on_pct", "spread_pct", "how")


def markdown(rows):
    lines = ["| side | feature | on (us/cycle) | off (us/cycle) | cost when on | ratio spread | measured as |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        bound = r["feature"].startswith("any switched-off")
        if r["cost_on_pct"] != r["cost_on_pct"]:  # NaN: the variant did not run
            lines.append(f"| {r['side']} | {r['feature']} | - | - | - | - | {r['how']} |")
            continue
        cost = f"<= {r['cost_on_pct']:.2f} % of a cycle" if bound else f"{r['cost_on_pct']:+.1f} %"
        lines.append(f"| {r['side']} | {r['feature']} | {r['on_us']:.3g} | {r['off_us']:.4g} | {cost} | "
                     f"+-{r['spread_pct']:.1f} % | {r['how']} |")
    return "\n".join(lines) + "\n"


def main(argv, repo_root):
    p = argparse.ArgumentParser(prog="bench_features", description="The cost of each optional feature per cycle: "
                                "the engines' benchmarks (bench_dem, bench_fdm) and the coupled unit cell, feature "
                                "on against off, interleaved repetitions, medians; and a bound on what a "
                                "switched-off feature costs (the fixed per-cycle cost of a tiny model).",
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="writes DIR/features.csv and DIR/features.md and prints the table.")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--bin-dir", metavar="DIR", help="where bench_dem, bench_fdm and the servers are (build/bin)")
    p.add_argument("--repetitions", type=int, default=5, help="engine benchmark repetitions (default 5)")
    p.add_argument("--coupled-repetitions", type=int, default=3, help="coupled run repetitions (default 3)")
    p.add_argument("--fdm-min-time", type=float, default=1.0, help="bench_fdm --benchmark_min_time (s)")
    p.add_argument("--no-coupled", action="store_true", help="only the engines' benchmarks")
    p.add_argument("--no-engines", action="store_true", help="only the coupled runs")
    args = p.parse_args(argv)
    if args.repetitions < 1 or args.coupled_repetitions < 1:
        p.error("--repetitions and --coupled-repetitions must be at least 1")
    bin_dir = os.path.abspath(args.bin_dir or os.path.join(repo_root, "build", "bin"))
    out_dir = os.path.abspath(args.out)
    os.makedirs(out_dir, exist_ok=True)
    start = time.perf_counter()

    def note(text):
        print(f"[{time.perf_counter() - start:7.1f} s] {text}", file=sys.stderr, flush=True)

    # Rows of a part not measured this time (--no-engines, --no-coupled) are kept from an earlier features.csv.
    kept = [r for r in _read(out_dir) if (r["side"] == "coupled") == args.no_coupled] \
        if (args.no_engines or args.no_coupled) else []
    rows = []
    try:
        if not args.no_engines:
            rows += engine_rows.rows(engine_rows.measure(bin_dir, args.repetitions, note, args.fdm_min_time))
            _write(out_dir, rows + kept)
        if not args.no_coupled:
            rows += coupled_rows.measure(repo_root, bin_dir, out_dir, args.coupled_repetitions, note)
    except (RuntimeError, OSError) as e:
        print(f"bench_features: error: {e}", file=sys.stderr)
        return 1
    rows = (kept + rows) if args.no_engines else (rows + kept)
    table = _write(out_dir, rows)
    print(table)
    return 0


def _read(out_dir):
    path = os.path.join(out_dir, "features.csv")
    if not os.path.exists(path):
        return []
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("on_us", "off_us", "cost_on_pct", "spread_pct"):
            r[k] = float(r[k]) if r[k] else float("nan")
    return rows


def _write(out_dir, rows):
    with open(os.path.join(out_dir, "features.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    table = markdown(rows)
    with open(os.path.join(out_dir, "features.md"), "w", encoding="utf-8") as f:
        f.write(table)
    return table
