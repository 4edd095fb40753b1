"""Shared fixtures: the workspace's `glm` binary and the real logs of ../shared/data."""

import os
import pathlib

import pytest

import glm_lines

ROOT = pathlib.Path(__file__).resolve().parents[3]
DATA = pathlib.Path(os.environ.get("GLM_DATA", ROOT.parent / "shared" / "data"))
CSAIL = DATA / "carmen" / "csail-corrected.log.gz"


def _glm_binary():
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("release", "debug"):
        p = target / profile / "glm"
        if p.exists():
            return p
    return None


@pytest.fixture(scope="session")
def glm_bin():
    p = _glm_binary()
    if p is None:
        pytest.skip("no glm binary in the workspace target dir (run cargo build --release -p glm)")
    return p


@pytest.fixture(scope="session")
def csail():
    if not CSAIL.exists():
        pytest.skip(f"{CSAIL} absent: real-log tests skipped")
    return CSAIL


@pytest.fixture(scope="session")
def sim():
    return glm_lines.simulate()
