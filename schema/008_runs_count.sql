-- 008: which runs count, and runs corrected with their history.
--
-- A run counts in the experiment (run_result, cell_experiment, cell_compare,
-- compare, the fits and the report) when it is complete (a run a signal
-- stopped before its planned end is 'stopped'), is not excluded, has its
-- targets, a reduction with a peak, and no flag saying its measurement is
-- off: hpga_off_target (achieved HPGA more than the reduction's tolerance,
-- 10 %, from the target), k_off_target (achieved k more than 0.05 from the
-- target), hpga_implausible (above 2.5 g: a unit mistaken), saturated:CH (at
-- the converter's end codes), clipped:CH,
-- lvdt_stroke, nonfinite:CH. run_count says for every
-- run why it does not count; compare --include-flagged brings the flagged
-- ones back. Runs belong to a surface; a run's edits are kept in run_edit.
--
-- The run table is rebuilt for its new status; migrations run with foreign
-- keys off and are checked before they commit (store.c).
DROP VIEW cell_compare;
DROP VIEW cell_experiment;
DROP VIEW run_result;

CREATE TABLE run_new (
    run_id        INTEGER PRIMARY KEY,
    label         TEXT,
    record_name   TEXT,
    target_hpga_g REAL CHECK (target_hpga_g > 0),
    target_k      REAL CHECK (target_k BETWEEN -10 AND 10),
    rep           INTEGER,
    surface_id    INTEGER REFERENCES surface(surface_id),
    driver_uri    TEXT NOT NULL,
    rate_hz       REAL NOT NULL CHECK (rate_hz > 0),
    channel_map   TEXT,
    started_at    TEXT NOT NULL,
    ended_at      TEXT,
    status        TEXT NOT NULL
                  CHECK (status IN ('recording', 'complete', 'stopped', 'interrupted', 'aborted',
                                    'failed')),
    file_path     TEXT,
    frames        INTEGER CHECK (frames >= 0),
    sha256        TEXT,
    marker_left_m  REAL,
    marker_right_m REAL,
    message       TEXT,
    source_run_id INTEGER,
    source_store  TEXT,
    source_sha256 TEXT,
    excluded_why  TEXT CHECK (excluded_why IS NULL OR excluded_why != '')
) STRICT;
INSERT INTO run_new (run_id, label, record_name, target_hpga_g, target_k, rep, surface_id,
                     driver_uri, rate_hz, channel_map, started_at, ended_at, status, file_path,
                     frames, sha256, marker_left_m, marker_right_m, message, source_run_id,
                     source_store, source_sha256)
SELECT run_id, label, record_name, target_hpga_g, target_k, rep, surface_id, driver_uri, rate_hz,
       channel_map, started_at, ended_at, status, file_path, frames, sha256, marker_left_m,
       marker_right_m, message, source_run_id, source_store, source_sha256
FROM run;
DROP TABLE run;
ALTER TABLE run_new RENAME TO run;

-- the runs recorded before surfaces were kept were on the default surface
INSERT OR IGNORE INTO surface (name)
SELECT 'default' WHERE EXISTS (SELECT 1 FROM run WHERE surface_id IS NULL);
UPDATE run SET surface_id = (SELECT surface_id FROM surface WHERE name = 'default')
WHERE surface_id IS NULL;

-- a reduction's noise floors (SI: m/s2, the LVDT's m), from the pre-event
-- window: the rms about its mean and the largest excursion from it, per
-- tracked role; and VPGA / HPGA beside k, now the least-squares ratio
ALTER TABLE reduction ADD COLUMN noise_rms_table_h REAL;
ALTER TABLE reduction ADD COLUMN noise_rms_table_v REAL;
ALTER TABLE reduction ADD COLUMN noise_rms_block_h REAL;
ALTER TABLE reduction ADD COLUMN noise_rms_lvdt REAL;
ALTER TABLE reduction ADD COLUMN noise_peak_table_h REAL;
ALTER TABLE reduction ADD COLUMN noise_peak_table_v REAL;
ALTER TABLE reduction ADD COLUMN noise_peak_block_h REAL;
ALTER TABLE reduction ADD COLUMN noise_peak_lvdt REAL;
ALTER TABLE reduction ADD COLUMN k_peaks REAL;

-- a campaign on a sloped floor (slide --slope-deg's model): its slope
ALTER TABLE campaign ADD COLUMN slope_deg REAL NOT NULL DEFAULT 0
    CHECK (slope_deg >= 0 AND slope_deg < 90);

-- every change to a run: what, old -> new (as text), when and why. Not a
-- foreign key: the history of a deleted run stays.
CREATE TABLE run_edit (
    edit_id   INTEGER PRIMARY KEY,
    run_id    INTEGER NOT NULL,
    at        TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    field     TEXT NOT NULL,
    old_value TEXT,
    new_value TEXT,
    why       TEXT
) STRICT;
CREATE INDEX run_edit_run ON run_edit (run_id);

-- every run with its reduction and why it does not count (NULL: it does).
-- hard: a reason no option brings back; flagged: a flag that makes its
-- measurement doubtful, which --include-flagged brings back.
CREATE VIEW run_count AS
WITH x AS (
    SELECT r.run_id, r.label, r.record_name, r.target_hpga_g, r.target_k, r.rep, r.status,
           s.name AS surface, r.excluded_why, d.run_id IS NOT NULL AS reduced,
           d.hpga_ms2 / 9.80665        AS hpga_g,
           d.k                         AS k,
           d.peak_disp_m / 0.0254      AS peak_disp_in,
           d.acc_at_peak_ms2 / 9.80665 AS acc_at_peak_g,
           d.residual_disp_m / 0.0254  AS residual_disp_in,
           d.mu_d_identified,
           coalesce(d.flags, '')       AS flags,
           ',' || coalesce(d.flags, '') || ',' AS f
    FROM run r LEFT JOIN reduction d USING (run_id) LEFT JOIN surface s USING (surface_id))
SELECT run_id, label, record_name, target_hpga_g, target_k, rep, status, surface, excluded_why,
       hpga_g, k, peak_disp_in, acc_at_peak_g, residual_disp_in, mu_d_identified, flags,
       CASE WHEN status != 'complete' THEN status
            WHEN excluded_why IS NOT NULL THEN 'excluded'
            WHEN target_hpga_g IS NULL OR target_k IS NULL THEN 'no target'
            WHEN NOT reduced THEN 'not reduced'
            WHEN peak_disp_in IS NULL THEN 'no peak'
       END AS hard_reason,
       CASE WHEN f LIKE '%,hpga_implausible,%' THEN 'hpga implausible'
            WHEN f LIKE '%,hpga_off_target,%' THEN 'hpga off target'
            WHEN f LIKE '%,k_off_target,%' THEN 'k off target'
            WHEN f LIKE '%,saturated:%' THEN 'saturated'
            WHEN f LIKE '%,clipped:%' OR f LIKE '%,lvdt_stroke,%' OR f LIKE '%,nonfinite:%'
            THEN 'clipped'
       END AS flag_reason
FROM x;

-- the runs that count, as 003 named them
CREATE VIEW run_result AS
SELECT run_id, record_name, target_hpga_g, target_k, rep, status, surface, hpga_g, k,
       peak_disp_in, acc_at_peak_g, mu_d_identified, flags
FROM run_count
WHERE hard_reason IS NULL AND flag_reason IS NULL;

-- per cell, the runs that do not count and why
CREATE VIEW cell_excluded AS
SELECT target_hpga_g AS hpga_g, target_k AS k, coalesce(hard_reason, flag_reason) AS reason,
       count(*) AS n_runs
FROM run_count
WHERE (hard_reason IS NOT NULL OR flag_reason IS NOT NULL)
  AND target_hpga_g IS NOT NULL AND target_k IS NOT NULL
GROUP BY 1, 2, 3;

-- cell_experiment and cell_compare as in 004, over the runs that count
CREATE VIEW cell_experiment AS
WITH threshold_rank AS MATERIALIZED (
    SELECT threshold_in, row_number() OVER (ORDER BY threshold_in) AS j FROM threshold_set),
part AS MATERIALIZED (
    SELECT x.target_hpga_g AS hpga_g,
           x.target_k AS k,
           (SELECT count(*) FROM threshold_rank t WHERE t.threshold_in < x.peak_disp_in) AS beyond,
           count(*)               AS n,
           sum(x.peak_disp_in)    AS sum_peak_disp_in,
           sum(x.acc_at_peak_g)   AS sum_acc_at_peak_g,
           sum(x.hpga_g)          AS sum_hpga_g,
           sum(x.k)               AS sum_k,
           sum(x.flags != '')     AS n_flagged
    FROM run_result x
    GROUP BY 1, 2, 3),
cell AS (
    SELECT hpga_g, k,
           sum(n)                         AS n_runs,
           sum(sum_peak_disp_in) / sum(n) AS mean_peak_disp_in,
           sum(sum_acc_at_peak_g) / sum(n) AS mean_acc_at_peak_g,
           sum(sum_hpga_g) / sum(n)       AS mean_hpga_achieved_g,
           sum(sum_k) / sum(n)            AS mean_k_achieved,
           sum(n_flagged)                 AS n_flagged
    FROM part
    GROUP BY hpga_g, k),
counted AS (
    SELECT c.*, t.threshold_in,
           (SELECT coalesce(sum(p.n), 0) FROM part p
             WHERE p.hpga_g = c.hpga_g AND p.k = c.k AND p.beyond >= t.j) AS n_exceed
    FROM cell c CROSS JOIN threshold_rank t)
SELECT hpga_g,
       k,
       threshold_in,
       n_runs,
       mean_peak_disp_in,
       mean_acc_at_peak_g,
       CAST(n_exceed AS REAL) / n_runs AS p_exceed,
       n_exceed,
       mean_hpga_achieved_g,
       mean_k_achieved,
       n_flagged
FROM counted;

-- as in 004
CREATE VIEW cell_compare AS
SELECT p.campaign_id,
       p.mu_d,
       e.hpga_g,
       e.k,
       e.threshold_in,
       e.n_runs,
       e.mean_peak_disp_in  AS exp_mean_peak_disp_in,
       p.mean_peak_disp_in  AS model_mean_peak_disp_in,
       e.mean_acc_at_peak_g AS exp_mean_acc_at_peak_g,
       p.mean_acc_at_peak_g AS model_mean_acc_at_peak_g,
       e.p_exceed           AS exp_p,
       p.p_exceed           AS model_p,
       e.n_exceed           AS exp_n_exceed,
       p.n                  AS model_n,
       e.mean_hpga_achieved_g,
       e.mean_k_achieved
FROM cell_experiment e
JOIN cell_prediction p
  ON round(p.hpga_g, 9) = round(e.hpga_g, 9) AND round(p.k, 9) = round(e.k, 9)
 AND p.threshold_in = e.threshold_in;
