"""Channels between master and slave: what each side sends and what the other receives.

Importing this package registers the built-in channels (:mod:`.delay`: ``ideal`` and
``delay``; :mod:`.network`: ``network``; :mod:`.wave`: ``wave``; :mod:`.tdpa`: ``tdpa``); :mod:`.registry` describes the interface of a
channel.
"""

from . import delay  # noqa: F401  (registers "delay" and "ideal")
from . import network  # noqa: F401  (registers "network")
from . import wave  # noqa: F401  (registers "wave")
from . import tdpa  # noqa: F401  (registers "tdpa")
from .registry import (
    CHANNELS,
    Channel,
    ChannelSetup,
    ChannelSpec,
    DirectionSetup,
    build_channel,
    register_channel,
)

__all__ = ["CHANNELS", "Channel", "ChannelSetup", "ChannelSpec", "DirectionSetup",
           "build_channel", "register_channel"]
