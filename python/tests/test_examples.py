"""The runnable example of docs/python.md: the GA against CMA-ES on one creature."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import ROOT

pytest.importorskip("cma")


def test_cma_comparison_runs_and_reports_both(inchworm_path):
    out = subprocess.run(
        [sys.executable, str(ROOT / "python" / "examples" / "cma_vs_ga.py"), inchworm_path,
         "--evaluations", "240"],
        capture_output=True, text=True, check=True,
    ).stdout
    ga = float(re.search(r"sinew GA\s+best walk fitness (-?[\d.]+)", out).group(1))
    es = float(re.search(r"CMA-ES\s+best walk fitness (-?[\d.]+)", out).group(1))
    assert ga > 0 and es == es  # both ran to a number
