"""Hypothesis profiles: by default every property test runs derandomized (the same examples each
run, nothing stored), so CI is reproducible, with a bounded number of examples (the same
properties, fewer draws); HYPOTHESIS_PROFILE=explore draws new examples, and more of them.

HGAPLAN_NO_SKIP=1 (set by CI, .ci/run) turns every skip into a failure: CI installs everything
the tests need (OMPL for hga_ompl, chromium, the extras), so a skip there means a test that
silently stopped running. A user's plain pytest still skips what their machine lacks."""

import os

import pytest
from hypothesis import settings

settings.register_profile("default", derandomize=True, database=None, max_examples=25)
settings.register_profile("explore", derandomize=False, max_examples=200)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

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
