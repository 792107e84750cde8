-- 011: the table controller's channels, and the table against its command.
--
-- Four roles more: command_h, command_v (the drive signal as the controller
-- outputs it) and feedback_h, feedback_v (its own measure of the table,
-- displacement or acceleration). The channel table is rebuilt for its role
-- check. The reduction gains command_lag_ms, the lag of the table behind
-- the horizontal command at the peak of their cross-correlation, and
-- command_peak_ratio, the achieved peak over the commanded one; NULL where
-- a run has no command_h channel.
CREATE TABLE channel_new (
    run_id      INTEGER NOT NULL REFERENCES run(run_id) ON DELETE CASCADE,
    idx         INTEGER NOT NULL CHECK (idx >= 0),
    name        TEXT NOT NULL,
    input       INTEGER NOT NULL CHECK (input >= 0),
    role        TEXT NOT NULL CHECK (role IN ('table_h', 'table_v', 'block_h', 'block_v',
                                              'floor_h', 'floor_v', 'lvdt', 'command_h',
                                              'command_v', 'feedback_h', 'feedback_v',
                                              'other')),
    unit        TEXT NOT NULL CHECK (unit IN ('g', 'm/s2', 'in', 'mm', 'm', 'V')),
    scale       REAL,
    offset      REAL,
    poly        TEXT,
    full_scale  REAL,
    range_index INTEGER,
    aref        TEXT CHECK (aref IN ('ground', 'common', 'diff', 'other')),
    PRIMARY KEY (run_id, idx),
    UNIQUE (run_id, name)
) STRICT;
INSERT INTO channel_new SELECT run_id, idx, name, input, role, unit, scale, offset, poly,
                               full_scale, range_index, aref FROM channel;
DROP TABLE channel;
ALTER TABLE channel_new RENAME TO channel;

ALTER TABLE reduction ADD COLUMN command_lag_ms REAL;
ALTER TABLE reduction ADD COLUMN command_peak_ratio REAL;
