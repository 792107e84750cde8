-- 014: the drive file written for a planned run, the latest one: where its
-- CSV and WAV are (absolute paths), at what rate, its peaks, and the
-- correction's effect (the end velocity and displacement before it, m/s
-- and m, scaled to the HPGA). 'plan next' names it; the spectrum check of
-- a run recorded for the planned run compares with it first.
CREATE TABLE plan_drive (
    plan_run_id   INTEGER PRIMARY KEY REFERENCES plan_run(plan_run_id) ON DELETE CASCADE,
    csv_path      TEXT NOT NULL,
    wav_path      TEXT NOT NULL,
    rate_hz       REAL NOT NULL CHECK (rate_hz > 0),
    samples       INTEGER NOT NULL CHECK (samples >= 2),
    peak_disp_m   REAL NOT NULL,
    peak_vel_m_s  REAL NOT NULL,
    peak_acc_h_g  REAL NOT NULL,
    peak_acc_v_g  REAL NOT NULL,
    v_end_raw_m_s REAL NOT NULL,
    d_end_raw_m   REAL NOT NULL,
    table_file    TEXT NOT NULL,
    written_at    TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) STRICT;
