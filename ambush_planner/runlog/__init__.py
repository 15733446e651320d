"""Run logs: what the node did, in MCAP files in rosbag2's layout, and their replay.

Pure Python (``mcap``, ``mcap_ros2``, PyYAML; no rclpy): the node writes through
:mod:`ambush_planner.ros.run_log`; ``ambush-planner replay`` and ``log-info`` read. See
:mod:`~ambush_planner.runlog.layout` for what is logged and where.
"""
from .definitions import MessageDefinitions
from .errors import DefinitionNotFoundError, RunLogError, UnreadableLogError
from .layout import Topics
from .bag_metadata import FileSummary
from .mcap_file import LogMessage
from .qos import LATCHED, RELIABLE, Qos
from .reader import DispatchEntry, ExchangeEntry, LogFile, PlanEntry, RunLog, read_file, read_log
from .session import SessionWriter, new_session_directory, reindex, software_versions

__all__ = [
    'DefinitionNotFoundError', 'DispatchEntry', 'ExchangeEntry', 'FileSummary', 'LATCHED',
    'LogFile', 'LogMessage', 'MessageDefinitions', 'PlanEntry', 'Qos', 'RELIABLE', 'RunLog',
    'RunLogError', 'SessionWriter', 'Topics', 'UnreadableLogError', 'new_session_directory',
    'read_file', 'read_log', 'reindex', 'software_versions',
]
