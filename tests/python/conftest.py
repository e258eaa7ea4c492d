"""Hypothesis profiles: by default every property test runs derandomized (the same examples each
run, nothing stored), so CI is reproducible; HYPOTHESIS_PROFILE=explore draws new examples."""

import os

from hypothesis import settings

settings.register_profile("default", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
