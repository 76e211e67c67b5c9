"""Shared fixtures: the repository's examples and the `sinew` binary to compare with."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def sinew_binary() -> str:
    """The `sinew` binary: $SINEW_BIN, else target/release or target/debug, else PATH."""
    env = os.environ.get("SINEW_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "sinew"
        if p.exists():
            return str(p)
    found = shutil.which("sinew")
    if found:
        return found
    pytest.skip("no sinew binary: run `cargo build` first or set SINEW_BIN")
    raise AssertionError("unreachable")


@pytest.fixture(scope="session")
def sinew_bin() -> str:
    return sinew_binary()


@pytest.fixture(scope="session")
def cli(sinew_bin: str):
    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        return subprocess.run([sinew_bin, *args], capture_output=True, text=True, check=check)

    return run


@pytest.fixture(scope="session")
def inchworm_path() -> str:
    return str(EXAMPLES / "creatures" / "inchworm.toml")


@pytest.fixture(scope="session")
def inchworm_program_path() -> str:
    return str(EXAMPLES / "programs" / "inchworm.json")


def without_wall_time(history: list[dict]) -> list[dict]:
    """A history without its wall-clock times, the only field that differs between runs."""
    return [{k: v for k, v in g.items() if k != "wall_seconds"} for g in history]
