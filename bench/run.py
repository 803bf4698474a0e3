"""Run every benchmark module in bench/ and write one flat JSON of figures.

Each ``bench/bench_*.py`` defines ``run() -> dict[str, float | int | str]``; the figures of all
modules are merged into one flat dict with the machine noted, and written to ``--out``.
Benchmarks measure speed; tests never do.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _machine() -> dict[str, str | int]:
    return {
        "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
        "machine_cores": os.cpu_count() or 0,
        "python": platform.python_version(),
        "date_utc": datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=HERE / "latest.json")
    parser.add_argument("--only", nargs="*", help="names of bench modules to run (e.g. foil)")
    args = parser.parse_args(argv)

    figures: dict[str, object] = {}
    if args.out.exists():  # keep figures of modules not re-run this time
        figures.update(json.loads(args.out.read_text()))
    for path in sorted(HERE.glob("bench_*.py")):
        name = path.stem.removeprefix("bench_")
        if args.only and name not in args.only:
            continue
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        t0 = time.perf_counter()
        print(f"bench {name} ...", file=sys.stderr, flush=True)
        result = module.run()
        print(f"bench {name}: {time.perf_counter() - t0:.1f} s {result}", file=sys.stderr)
        figures.update(result)
    figures.update(_machine())
    tmp = args.out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(figures, indent=2, sort_keys=True) + "\n")
    tmp.replace(args.out)
    print(json.dumps(figures, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
