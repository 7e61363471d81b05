<?xml version="1.0" encoding="UTF-8" ?>
<!--
  MRNAV QoS classes: one data_writer / data_reader profile pair per kind of data
  (architecture.md, "Processes and topics"). Code names these profiles (common/dds/topics.hpp);
  nothing in the code sets QoS.

  Fast DDS 2.9 facts that shape this file (platform-notes.md):
  - A profile replaces every QoS field (no inheritance): every profile states reliability,
    durability, history and resource limits explicitly instead of relying on the library
    defaults (writers default to RELIABLE + TRANSIENT_LOCAL, readers to BEST_EFFORT + VOLATILE).
  - max_instances defaults to 10: keyed (per-robot) topics would silently stop accepting robots
    beyond the 10th, so every class allows 512 instances.
  - The default heartbeat period is 3 s: reliable classes use 100-200 ms so that a lost sample
    is repaired within a planning period.
  - One invalid element rejects the whole file; tests/unit/dds/profiles_test.cpp loads every
    file of deploy/qos/ and creates every profile.
  Times are sec + nanosec.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>

    <!--
      STATE streams: clock, odometry, teammate and dynamic-obstacle shapes and states, behaviour
      predictions, separating hyperplanes. Published at a high rate; only the newest value per
      robot matters, a late repair of an old sample is worse than the next sample. Hence
      BEST_EFFORT (no retransmission, no head-of-line blocking), VOLATILE (a late joiner waits
      for the next sample) and KEEP_LAST 1 per instance (per robot on keyed topics).
    -->
    <data_writer profile_name="mrnav_state_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>512</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_state_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>512</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      COMMAND streams: motor speeds (safe_controller -> world, 50-100 Hz). Like state (newest
      wins: BEST_EFFORT, VOLATILE, KEEP_LAST 1 per robot) plus a DEADLINE: the world is told
      when a robot's commands stop arriving and falls back safely. The writer offers 50 ms, the
      reader requests 100 ms (offered <= requested, otherwise the endpoints do not match). Fast
      DDS 2.9.1 crashes on a writer deadline miss without a listener: mrnav::dds always attaches
      one.
    -->
    <data_writer profile_name="mrnav_command_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>512</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>50000000</nanosec>
          </period>
        </deadline>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>512</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </period>
        </deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      SIGNALS: planning-success signals (j, tau) between planners (Sec. 5.5.3). BEST_EFFORT: the
      signals are cumulative under the max() rule (T_ij = max(T_ij, tau)), so a lost signal is
      superseded by the robot's next one, and the DSHT safety argument needs no delivery at all
      (loss and delay cost liveness, never safety; docs/dsht.md "Signals in the stack"). Under
      RELIABLE, DDS would repair every drop over the same link, so a link's drop probability
      would not act on the signals, and the repair traffic would add to the load of a lossy
      radio. KEEP_LAST 32 per instance: a burst of signals is not overwritten before the reader
      takes it. VOLATILE: a signal is an event in time; a planner that joins late starts from
      the conservative T_ij of Sec. 5.5.3 and needs no history.
    -->
    <data_writer profile_name="mrnav_signal_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_signal_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      EVENTS: lifecycle (configured / running / stopping / stopped), collision and goal events,
      read by the recorder and the launcher. RELIABLE with a 100 ms heartbeat (the 3 s default
      would leave a lost event unrepaired for seconds), KEEP_LAST 32 per instance and
      TRANSIENT_LOCAL: a recorder that starts or rediscovers a process late
      still receives the events that process already published (the last 32 per instance), so
      a run's record never misses its "configured" or early collision events.
    -->
    <data_writer profile_name="mrnav_event_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_event_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>32</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      TRAJECTORIES: desired (long horizon -> medium horizon), reference (+ activation time,
      medium horizon -> commander) and active reference (commander -> safe controller), keyed by
      robot. A robot without its current trajectory cannot move, and a newer plan supersedes an
      older one: RELIABLE with a 100 ms heartbeat, TRANSIENT_LOCAL so that a restarted or late
      consumer receives the robot's current trajectory at once, KEEP_LAST 1 per robot.
    -->
    <data_writer profile_name="mrnav_trajectory_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>512</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>0</sec>
            <nanosec>100000000</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>100000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_trajectory_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>512</max_samples>
          <max_instances>512</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <times>
        <heartbeatResponseDelay>
          <sec>0</sec>
          <nanosec>5000000</nanosec>
        </heartbeatResponseDelay>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!--
      MAPS: static obstacles (real / prior), published rarely, possibly megabytes (thousands of
      boxes), fragmented into many datagrams. RELIABLE so that every fragment is repaired
      (heartbeat 200 ms: maps change rarely), TRANSIENT_LOCAL so that every late joiner gets the
      map, KEEP_LAST 1 (the newest map replaces the old one). ASYNCHRONOUS publication lets
      write() return while the fragments (and their repairs) go out from the publisher thread.
      DYNAMIC_REUSABLE memory: the size of a map is unbounded, so nothing is preallocated at the
      type's maximum size.
    -->
    <data_writer profile_name="mrnav_map_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time>
            <sec>1</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <times>
        <heartbeatPeriod>
          <sec>0</sec>
          <nanosec>200000000</nanosec>
        </heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_map_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>1</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!--
      PROBES of mrnav-linkcheck (docs/links.md): the check measures the link itself, so nothing
      in DDS may repair or hide what the link does. BEST_EFFORT (a reliable writer would
      retransmit dropped samples and mask the drop rate), VOLATILE, data sharing OFF (it would
      bypass the wire on one host). The reader keeps up to 10000 samples so that a slow owner
      thread does not look like link loss.
    -->
    <data_writer profile_name="mrnav_probe_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>16</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <publishMode>
          <kind>SYNCHRONOUS</kind>
        </publishMode>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <data_reader profile_name="mrnav_probe_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10000</depth>
        </historyQos>
        <resourceLimitsQos>
          <max_samples>10000</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>10000</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <data_sharing>
          <kind>OFF</kind>
        </data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

  </profiles>
</dds>
