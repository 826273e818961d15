"""Settings shared by the whole suite.

Hypothesis runs derandomized by default (each property test draws the same examples on every
machine, so a new clone runs exactly what CI runs); ``HYPOTHESIS_PROFILE=explore`` searches new
random examples instead, with the same bounded sizes.
"""

import os

from hypothesis import settings

settings.register_profile("default", derandomize=True, deadline=None, database=None,
                          print_blob=True)
settings.register_profile("explore", derandomize=False, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))
