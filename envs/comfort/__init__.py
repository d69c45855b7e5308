"""ISO 2631-1:1997 whole-body vibration toolkit: frequency weightings, streaming filters and metrics."""

from kinetosis.envs.comfort.meters import ComfortMeter as ComfortMeter
from kinetosis.envs.comfort.meters import MSDVMeter as MSDVMeter
from kinetosis.envs.comfort.meters import RunningRMSMeter as RunningRMSMeter
from kinetosis.envs.comfort.metrics import TOTAL_VALUE_PRESETS as TOTAL_VALUE_PRESETS
from kinetosis.envs.comfort.metrics import AxisFactor as AxisFactor
from kinetosis.envs.comfort.metrics import comfort_band as comfort_band
from kinetosis.envs.comfort.metrics import comfort_index as comfort_index
from kinetosis.envs.comfort.metrics import msdv as msdv
from kinetosis.envs.comfort.metrics import mtvv as mtvv
from kinetosis.envs.comfort.metrics import rms as rms
from kinetosis.envs.comfort.metrics import running_rms as running_rms
from kinetosis.envs.comfort.metrics import total_value as total_value
from kinetosis.envs.comfort.metrics import vdv as vdv
from kinetosis.envs.comfort.metrics import vomiting_incidence as vomiting_incidence
from kinetosis.envs.comfort.weighting import WEIGHTING_NAMES as WEIGHTING_NAMES
from kinetosis.envs.comfort.weighting import WEIGHTING_PARAMETERS as WEIGHTING_PARAMETERS
from kinetosis.envs.comfort.weighting import WeightingFilter as WeightingFilter
from kinetosis.envs.comfort.weighting import accuracy_table as accuracy_table
from kinetosis.envs.comfort.weighting import design_weighting as design_weighting
from kinetosis.envs.comfort.weighting import weight as weight
from kinetosis.envs.comfort.weighting import weighting_response as weighting_response
