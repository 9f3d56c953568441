"""The MCAP log of a run, for Foxglove: the recorder the sim loop calls and its reader.

Topics (see :mod:`cosim.record.topics`): ``/tf``, ``/scene``, ``/plan``, ``/uavs``, ``/map``,
``/uav/<id>/fix``, ``/uav/<id>/state`` and ``/events``; the scenario YAML, the run's Foxglove
layout (:mod:`cosim.record.layout`, also written beside the log), every plan and the run's
summary are attachments, the run's identity and end status metadata records. When a pose is
recorded is decided by :mod:`cosim.record.cadence`, and the poses are written in batches by
:mod:`cosim.record.poses`.
"""

from cosim.record.null import NullRecorder
from cosim.record.reader import DecodedMessage, RunLog, TopicInfo, iter_messages, read_log
from cosim.record.writer import Recorder, UavSample

__all__ = ["DecodedMessage", "NullRecorder", "Recorder", "RunLog", "TopicInfo", "UavSample",
           "iter_messages", "read_log"]
