"""Shared by the package's tests: the command-line binary they compare with."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _binary() -> pathlib.Path:
    if "TOUCHDOWN_BIN" in os.environ:
        return pathlib.Path(os.environ["TOUCHDOWN_BIN"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "touchdown"


@pytest.fixture(scope="session")
def cli():
    """Run the touchdown command line in the repository; (exit code, stdout, stderr)."""
    binary = _binary()
    if not binary.exists():
        pytest.fail(
            f"no touchdown binary at {binary}: build it with `cargo build --release` "
            "or point TOUCHDOWN_BIN at it"
        )

    def run(*args):
        done = subprocess.run(
            [str(binary), *args], cwd=REPO, capture_output=True, text=True
        )
        return done.returncode, done.stdout, done.stderr

    return run
