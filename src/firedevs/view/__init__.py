"""One self-contained HTML page per output directory (a run, a comparison, an ensemble): data and script
inline, no network, opens from file:// in any browser.  See docs/viewer.md."""

from firedevs.view.report import REPORT_FILE, ViewError, write_compare_report, write_report

__all__ = ["REPORT_FILE", "ViewError", "write_compare_report", "write_report"]
