"""Hypothesis profiles: by default every property test runs derandomized (the same examples each
run, nothing stored), so CI is reproducible, with half of hypothesis' 100 examples per property
(the same properties, fewer draws; tests that set their own count scale it by the same factor:
see scaled_examples); HYPOTHESIS_PROFILE=explore draws new examples, twice as many as the counts
the tests name.

HGAPLAN_NO_SKIP=1 (set by CI, .ci/run) turns every skip into a failure: CI installs everything
the tests need (OMPL for hga_ompl, chromium, the extras), so a skip there means a test that
silently stopped running. A user's plain pytest still skips what their machine lacks."""

import os

import pytest
from hypothesis import settings

import hgaplan

settings.register_profile("default", derandomize=True, database=None, max_examples=50)
settings.register_profile("explore", derandomize=False, max_examples=200)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# The example scene and its two plans that the plotting, viewer and timing tests draw on.
@pytest.fixture(scope="module")
def scene():
    return hgaplan.load_scenario(hgaplan.example_path("three_obstacles"))


@pytest.fixture(scope="module")
def plan(scene):
    p = hgaplan.plan(scene, seed=1, threads=1)
    assert p.success
    return p


@pytest.fixture(scope="module")
def failed(scene):
    # A failed plan: conventional with a tiny budget stops at an IG it does not reach.
    p = hgaplan.plan(scene, mode="conventional", max_generations=5, backtracks=0, seed=1, threads=1)
    assert not p.success
    return p


def scaled_examples(count: int) -> int:
    """A test's own example count under the loaded profile: count for hypothesis' default of 100
    examples, so half of it by default and twice it when exploring."""
    return max(5, count * settings.default.max_examples // 100)


NO_SKIP = os.environ.get("HGAPLAN_NO_SKIP", "") not in ("", "0")


def _fail_skip(report):
    if NO_SKIP and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = f"skipped, but HGAPLAN_NO_SKIP=1 forbids skips: {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    _fail_skip(outcome.get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    _fail_skip(outcome.get_result())
