"""Complete message definitions (MCAP schemas) and type hashes, read from the ament index.

:meth:`MessageDefinitions.full_text` follows rosbag2's ``LocalMessageDefinitionSource``
(``rosbag2_cpp/message_definitions/local_message_definition_source.cpp``), encoding ``ros2msg``:
the type's ``.msg`` text, then for every dependency not yet written, in sorted order and
depth first, a line of 80 ``=``, a line ``MSG: <name as written in the field>`` and that
dependency's text (recursively). Dependencies are the first word of each line that is not a
primitive type; a name without a package gets the package of the file it appears in.

Service types (``pkg/srv/Name_Request``, ``_Response``, ``_Event``) have no ``.msg`` file:
their texts come from ``pkg/srv/Name.srv`` split at its ``---`` line, and ``Name_Event`` is
rosidl's implicit ``service_msgs/ServiceEventInfo info``, ``Name_Request[<=1] request``,
``Name_Response[<=1] response``. (rosbag2 stores the raw ``.srv`` there, which MCAP decoders
cannot parse: ros2/rosbag2#2365.)

Type hashes (``RIHS01_...``) are read from the ``.json`` type descriptions rosidl installs
next to each interface. Pure Python: no rclpy.
"""
from __future__ import annotations

import json
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from .errors import DefinitionNotFoundError

DELIMITER = '=' * 80 + '\n'
#: rosbag2's ``MSG_FIELD_TYPE_REGEX``: the type word at the start of a line.
FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
PRIMITIVE_TYPES = frozenset({'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8',
                             'int16', 'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string'})
SERVICE_PARTS = ('_Request', '_Response', '_Event')
#: rosbag2's ``ROSBAG2_CPP_LOCAL_MESSAGE_DEFINITION_SOURCE_MAX_RECURSION_DEPTH``.
MAX_DEPTH = 50


def split_type_name(type_name: str) -> tuple[str, str, str]:
    """``(package, namespace, name)`` of ``pkg/Name`` (namespace ``msg``) or ``pkg/ns/Name``."""
    parts = type_name.split('/')
    if len(parts) == 2 and all(parts):
        return parts[0], 'msg', parts[1]
    if len(parts) == 3 and all(parts):
        return parts[0], parts[1], parts[2]
    raise DefinitionNotFoundError(f'{type_name!r} is not a ROS type name (pkg/Name or '
                                  'pkg/msg/Name)')


def service_of(name: str) -> tuple[str, str] | None:
    """``('Name', '_Request')`` for ``Name_Request`` (likewise ``_Response``, ``_Event``)."""
    for part in SERVICE_PARTS:
        if name.endswith(part) and len(name) > len(part):
            return name[:-len(part)], part
    return None


def dependencies(text: str, package: str) -> list[str]:
    """The non-primitive field types of a ``.msg`` text, as rosbag2 finds them (sorted)."""
    found = set()
    for match in FIELD_TYPE.finditer(text):
        type_name = match.group(1)
        if type_name in PRIMITIVE_TYPES:
            continue
        found.add(type_name if '/' in type_name else f'{package}/{type_name}')
    return sorted(found)


def split_service(text: str) -> tuple[str, str]:
    """The request and response texts of a ``.srv`` file (split at its ``---`` line)."""
    lines = text.split('\n')
    for i, line in enumerate(lines):
        if line.strip() == '---':
            return '\n'.join(lines[:i]) + '\n', '\n'.join(lines[i + 1:])
    raise DefinitionNotFoundError('a .srv file without a "---" line')


class MessageDefinitions:
    """Reads interface files from the share directories of the ament index.

    ``prefixes``: install prefixes searched in order (default: ``AMENT_PREFIX_PATH``, or the
    running interpreter's ``sys.prefix`` when it is unset, as in a venv of ROS wheels).
    Results are cached per instance.
    """

    def __init__(self, prefixes: Sequence[str | Path] | None = None) -> None:
        if prefixes is None:
            env = os.environ.get('AMENT_PREFIX_PATH', '')
            prefixes = [p for p in env.split(os.pathsep) if p] or [sys.prefix]
        self._prefixes = [Path(p) for p in prefixes]
        self._texts: dict[str, tuple[str, str]] = {}       # type name -> (package, text)
        self._full: dict[str, str] = {}
        self._hashes: dict[str, str] = {}

    def share_dir(self, package: str) -> Path:
        """``<prefix>/share/<package>`` of the first prefix whose ament index lists it."""
        for prefix in self._prefixes:
            index = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
            if (index / package).exists():
                return prefix / 'share' / package
        raise DefinitionNotFoundError(
            f'package {package!r} is not in the ament index of {[str(p) for p in self._prefixes]} '
            '(source the ROS 2 workspace that provides it, or set AMENT_PREFIX_PATH)')

    def text(self, type_name: str) -> str:
        """The definition text of one type (no dependencies)."""
        return self._load(type_name)[1]

    def full_text(self, type_name: str) -> str:
        """The complete ``ros2msg`` definition of ``type_name`` (see the module docstring)."""
        if type_name not in self._full:
            seen: set[str] = set()

            def append(name: str, depth: int) -> str:
                if depth <= 0:
                    raise DefinitionNotFoundError(f'reached the maximum depth resolving '
                                                  f'{type_name}')
                package, text = self._load(name)
                result = text
                for dependency in dependencies(text, package):
                    if dependency not in seen:
                        seen.add(dependency)
                        result += (f'\n{DELIMITER}MSG: {dependency}\n'
                                   + append(dependency, depth - 1))
                return result

            self._full[type_name] = append(type_name, MAX_DEPTH)
        return self._full[type_name]

    def type_hash(self, type_name: str) -> str:
        """The ``RIHS01_...`` hash of ``type_name`` (``pkg/ns/Name``) from rosidl's ``.json``, or
        '' if there is none."""
        if type_name not in self._hashes:
            self._hashes[type_name] = self._read_hash(type_name)
        return self._hashes[type_name]

    # --- internals ----------------------------------------------------------------------------
    def _read_hash(self, type_name: str) -> str:
        package, namespace, name = split_type_name(type_name)
        service = service_of(name) if namespace == 'srv' else None
        interface = service[0] if service else name
        try:
            path = self.share_dir(package) / namespace / f'{interface}.json'
            hashes = json.loads(path.read_text())['type_hashes']
        except (DefinitionNotFoundError, OSError, ValueError, KeyError, TypeError):
            return ''
        wanted = f'{package}/{namespace}/{name}'
        return next((h['hash_string'] for h in hashes if h.get('type_name') == wanted), '')

    def _load(self, type_name: str) -> tuple[str, str]:
        if type_name not in self._texts:
            self._texts[type_name] = self._read(type_name)
        return self._texts[type_name]

    def _read(self, type_name: str) -> tuple[str, str]:
        package, namespace, name = split_type_name(type_name)
        share = self.share_dir(package)
        path = share / namespace / f'{name}.msg'
        if path.is_file():
            return package, path.read_text()
        service = service_of(name) if namespace in ('msg', 'srv') else None
        if service is not None:
            return package, self._service_part(share, package, *service)
        raise DefinitionNotFoundError(f'no definition of {type_name} ({path} does not exist)')

    @staticmethod
    def _service_part(share: Path, package: str, service: str, part: str) -> str:
        path = share / 'srv' / f'{service}.srv'
        try:
            request, response = split_service(path.read_text())
        except OSError:
            raise DefinitionNotFoundError(f'no definition of {package}/srv/{service}{part} '
                                          f'({path} does not exist)') from None
        if part == '_Request':
            return request
        if part == '_Response':
            return response
        return (f'service_msgs/ServiceEventInfo info\n'
                f'{package}/{service}_Request[<=1] request\n'
                f'{package}/{service}_Response[<=1] response\n')
