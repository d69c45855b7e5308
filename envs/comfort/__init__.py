"""ISO 2631-1:1997 whole-body vibration toolkit: frequency weightings, streaming filters and metrics."""

from kinetosis.envs.comfort.weighting import WEIGHTING_NAMES as WEIGHTING_NAMES
from kinetosis.envs.comfort.weighting import WEIGHTING_PARAMETERS as WEIGHTING_PARAMETERS
from kinetosis.envs.comfort.weighting import WeightingFilter as WeightingFilter
from kinetosis.envs.comfort.weighting import accuracy_table as accuracy_table
from kinetosis.envs.comfort.weighting import design_weighting as design_weighting
from kinetosis.envs.comfort.weighting import weight as weight
from kinetosis.envs.comfort.weighting import weighting_response as weighting_response
