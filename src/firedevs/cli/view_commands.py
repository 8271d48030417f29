"""`firedevs view OUT_DIR [--out report.html]`: one self-contained HTML page of a run, a comparison or an
ensemble (docs/viewer.md)."""

from __future__ import annotations

import argparse
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the `view` sub-command."""
    view = subparsers.add_parser(
        "view",
        help="write one self-contained HTML page (report.html) of a run, comparison or ensemble directory",
        description="Write a page that opens offline in any browser, data and script inline: the fire on its "
        "landscape at any time (a slider and a play button), the burned area over time, the summary and the "
        "scenario.  OUT_DIR is an output of `firedevs run` or `firedevs ensemble`, or a comparison: a directory "
        "holding coupled/ and atomic/, each a `firedevs run` output of that form.",
    )
    view.add_argument("out_dir", type=Path, metavar="OUT_DIR", help="the output directory to show")
    view.add_argument("--out", type=Path, metavar="FILE", help="the page to write (default: OUT_DIR/report.html)")
    view.set_defaults(func=_view)


def _view(args: argparse.Namespace) -> int:
    from firedevs.view import write_report

    path = write_report(args.out_dir, args.out)
    print(f"wrote {path} ({path.stat().st_size / 1e6:.2f} MB)")
    return 0
