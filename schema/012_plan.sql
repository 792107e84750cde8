-- 012: the test campaign as data. A plan is a named list of planned runs,
-- each a stored motion (record: 'SET', or 'SET/MOTION' for a set of more),
-- a target HPGA and k and a repetition, in the order they are to be done.
-- An imported plan's extra columns are kept as notes: plan_column names
-- them, plan_note holds each planned run's value.
CREATE TABLE plan (
    plan_id    INTEGER PRIMARY KEY,
    name       TEXT NOT NULL UNIQUE CHECK (name != ''),
    created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) STRICT;

CREATE TABLE plan_run (
    plan_run_id INTEGER PRIMARY KEY,
    plan_id     INTEGER NOT NULL REFERENCES plan(plan_id) ON DELETE CASCADE,
    idx         INTEGER NOT NULL CHECK (idx >= 0),
    record      TEXT NOT NULL,
    motion_id   INTEGER NOT NULL REFERENCES motion(motion_id),
    hpga_g      REAL NOT NULL CHECK (hpga_g > 0),
    k           REAL NOT NULL CHECK (k > -10 AND k < 10),
    rep         INTEGER NOT NULL CHECK (rep >= 1),
    UNIQUE (plan_id, idx),
    UNIQUE (plan_id, record, hpga_g, k, rep)
) STRICT;
CREATE INDEX plan_run_motion ON plan_run (motion_id);

CREATE TABLE plan_column (
    plan_id INTEGER NOT NULL REFERENCES plan(plan_id) ON DELETE CASCADE,
    col     INTEGER NOT NULL CHECK (col >= 0),
    name    TEXT NOT NULL,
    PRIMARY KEY (plan_id, col),
    UNIQUE (plan_id, name)
) STRICT;

CREATE TABLE plan_note (
    plan_run_id INTEGER NOT NULL REFERENCES plan_run(plan_run_id) ON DELETE CASCADE,
    col         INTEGER NOT NULL CHECK (col >= 0),
    value       TEXT NOT NULL,
    PRIMARY KEY (plan_run_id, col)
) STRICT;
