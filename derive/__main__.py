"""``python -m derive generate | check [--update]``: regenerate or verify generated/."""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from .emit import render
from .representation import build_all
from .write import differences, write_tree

ROOT = Path(__file__).resolve().parent.parent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derive", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    gen = sub.add_parser("generate", help="regenerate generated/ (atomically)")
    gen.add_argument("--out", type=Path, default=ROOT / "generated")
    chk = sub.add_parser("check", help="regenerate into a temporary folder and diff")
    chk.add_argument("--against", type=Path, default=ROOT / "generated")
    chk.add_argument("--update", action="store_true", help="rewrite the folder on a difference")
    args = parser.parse_args(argv)

    start = time.perf_counter()
    files = render(build_all())
    if args.command == "generate":
        write_tree(files, args.out)
        print(f"generated {len(files)} files in {args.out} ({time.perf_counter() - start:.1f} s)")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        fresh = Path(tmp) / "generated"
        write_tree(files, fresh)
        changed = differences(fresh, args.against) if args.against.exists() else sorted(files)
    if not changed:
        print(f"generated/ is up to date ({len(files)} files)")
        return 0
    if args.update:
        write_tree(files, args.against)
        print("rewrote generated/: " + ", ".join(changed))
        return 0
    print("generated/ differs from its generator: " + ", ".join(changed), file=sys.stderr)
    print("run `make generate` (or `python -m derive check --update`)", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
