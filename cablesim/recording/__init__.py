"""Trajectory logs in MCAP: writing (:class:`Recorder`), reading (:func:`read_mcap`), salvaging a
cut file (:func:`recover`) and summarising one (:func:`describe`).

The file contract
-----------------
Users and tools rely on the following; it changes only with a new schema title.

* **Chunks**: zstd-compressed, with chunk, message, attachment and metadata indexes and
  statistics in the summary. Each finished chunk reaches the OS at once, so a killed writer loses
  only the chunk in progress (``DEFAULT_CHUNK_SIZE`` = 256 kB of JSON, ~250 steps of a 4-cable
  robot) and the last few queued records.
* **Channels**: ``/cablesim/state`` (the simulated robot) and, optionally,
  ``/cablesim/analytic/state`` (the analytic plant, same record). Message encoding ``json``;
  schema ``cablesim.RobotRecord``, encoding ``jsonschema``: a JSON Schema (draft 2020-12) of the
  record (:func:`cablesim.recording.schema.record_schema`). Or, with ``Recorder(...,
  encoding="protobuf")`` (``[recording] encoding``), message and schema encoding ``protobuf``:
  the schema record a ``FileDescriptorSet`` of the proto3 message ``cablesim.RobotRecord``, one
  field per record field (:mod:`cablesim.recording.protobuf`). Every reader decodes both
  (:mod:`cablesim.recording.decode`). Chunks are compressed with zstd at parameters chosen
  per encoding (:data:`~cablesim.recording.recorder.CHUNK_ZSTD`); any zstd decoder reads them.
* **Messages**: one per recorded step. log_time = publish_time = round(t·1e9), simulation time in
  integer nanoseconds; ``sequence`` counts the channel's messages from 0. The payload is a JSON
  object written by orjson with sorted keys, so the same record gives the same bytes.
* **Record fields** (``m`` cables; arrays are JSON arrays of floats):

  ==========================  =======  =====================================================
  field                       shape    meaning
  ==========================  =======  =====================================================
  ``t``                       scalar   simulation time [s]
  ``position``                (3,)     platform reference point, world frame [m]
  ``orientation``             (4,)     platform quaternion [w, x, y, z]
  ``linear_velocity``         (3,)     reference point velocity, world frame [m/s]
  ``angular_velocity``        (3,)     platform angular velocity, world frame [rad/s]
  ``reference_position``      (3,)     commanded reference point [m]
  ``reference_orientation``   (4,)     commanded quaternion [w, x, y, z]
  ``cable_length``            (m,)     geometric (stretched) length L1 [m]
  ``cable_rest_length``       (m,)     unstretched length L2 [m]
  ``tension``                 (m,)     tension the cable carries [N]
  ``tension_command``         (m,)     tension the controller asked for [N]
  ``motor_angle``             (m,)     winch/pulley angle [rad] (not for force-driven cables)
  ``motor_velocity``          (m,)     winch/pulley rate [rad/s] (not for force-driven cables)
  ``motor_torque``            (m,)     motor torque [N·m] (not for force-driven cables)
  ``passive_joint_angle``     (k,)     passive joint angles [rad] (robots with passive joints)
  ``solver_status``           string   status of the tension distribution
  ==========================  =======  =====================================================

  Extra numeric fields (a number or an array of numbers) are allowed, for example
  ``task_position`` and ``task_reference``. JSON has no NaN: non-finite values are written as
  ``null`` and read back as NaN.
* **Attachments**: ``scenario.toml`` (the scenario verbatim, ``application/toml``) and
  ``model.xml`` (the MJCF as run, ``application/xml``); log and create time 0.
* **Metadata**: one record named ``cablesim``, a string map: robot, timestep, integrator,
  control_period, package versions, git revision, ...; a run's log ends with a second one,
  ``cablesim_run`` (:meth:`Recorder.add_metadata`): its status and counts.
* **Layout**: header, attachments, metadata, then chunks (the first one holds the schema and
  the channels), then the summary. Attachments and metadata therefore survive a killed writer.

Writing in the control loop costs one orjson call and a queue append per record (the compiled
loop queues a block of records at once as a :class:`MessageBlock` of flat arrays,
:meth:`Recorder.record_packed`, its payloads built in one pass per block); the MCAP writer
(:class:`~cablesim.recording.mcap_writer.McapWriter`: the layout of the ``mcap`` package's
writer byte for byte, its per-message work done once per batch, a block's message records by
one compiled call) runs on a writer thread, which
the calling thread waits for (``background=False``) or not (``"thread"``), or in a separate
writer process (``"process"``). All modes give the same bytes.
"""

from cablesim.recording.errors import RecordingError
from cablesim.recording.info import describe
from cablesim.recording.mcap_writer import McapWriter
from cablesim.recording.packed import MessageBlock
from cablesim.recording.reader import Log, read_mcap
from cablesim.recording.recorder import (
    ANALYTIC_TOPIC,
    DEFAULT_CHUNK_SIZE,
    METADATA_NAME,
    STATE_TOPIC,
    Recorder,
)
from cablesim.recording.recover import recover
from cablesim.recording.schema import SCHEMA_NAME, record_schema, state_record, validate

__all__ = [
    "ANALYTIC_TOPIC",
    "DEFAULT_CHUNK_SIZE",
    "METADATA_NAME",
    "MODEL_ATTACHMENT",
    "SCENARIO_ATTACHMENT",
    "SCHEMA_NAME",
    "STATE_TOPIC",
    "Log",
    "McapWriter",
    "MessageBlock",
    "Recorder",
    "RecordingError",
    "describe",
    "read_mcap",
    "record_schema",
    "recover",
    "state_record",
    "validate",
]

#: attachment name of the scenario file, media type application/toml
SCENARIO_ATTACHMENT = "scenario.toml"
#: attachment name of the MJCF as run, media type application/xml
MODEL_ATTACHMENT = "model.xml"
