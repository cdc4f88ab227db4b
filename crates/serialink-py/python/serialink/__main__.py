"""``python -m serialink [DEMO OPTIONS]``: runs the command line's demo, ``serialink demo``.

The demo (the seed's experiments, their figures, CSV files and report.md) belongs to the
``serialink`` command-line tool; the wheel does not carry a copy of it. This entry point runs
the tool: the program named by the environment variable ``SERIALINK_CLI``, else ``serialink``
on ``PATH`` (``cargo install --path crates/serialink`` puts it there). Arguments are passed to
``serialink demo`` unchanged (``--out DIR``, ``--force``, ``--format png|svg|both``); its exit
code is this command's. Without the tool it says how to get it and exits with 2.
"""

import os
import shutil
import subprocess
import sys
from typing import List, Optional


def find_cli() -> Optional[str]:
    """The path of the serialink command-line tool, or None."""
    named = os.environ.get("SERIALINK_CLI")
    if named:
        return named if os.path.isfile(named) and os.access(named, os.X_OK) else None
    return shutil.which("serialink")


def main(argv: Optional[List[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    cli = find_cli()
    if cli is None:
        sys.stderr.write(
            "python -m serialink runs the demo of the serialink command-line tool, which was not found "
            "(looked at $SERIALINK_CLI, then for `serialink` on PATH).\n"
            "Install it from the serialink repository with `cargo install --path crates/serialink`, "
            "or set SERIALINK_CLI to the binary.\n"
        )
        return 2
    return subprocess.call([cli, "demo", *argv])


if __name__ == "__main__":
    sys.exit(main())
