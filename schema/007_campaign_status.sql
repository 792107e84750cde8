-- 007: a campaign is written in turns (a long one commits every fraction of
-- a second so that a run can always start) and is seen only when complete.
-- While its writer is alive it holds a lock on the store file (store/turns.c);
-- a 'writing' campaign whose lock no one holds was abandoned, and the next
-- predict removes it. The views show complete campaigns only.
ALTER TABLE campaign ADD COLUMN status TEXT NOT NULL DEFAULT 'complete'
    CHECK (status IN ('writing', 'complete'));

DROP VIEW threshold_set;
CREATE VIEW threshold_set AS
SELECT column1 AS threshold_in
FROM (VALUES (0.1), (0.2), (0.5), (0.75), (1.0), (2.0), (2.5), (3.0))
UNION
SELECT threshold_in FROM campaign_threshold
WHERE campaign_id IN (SELECT campaign_id FROM campaign WHERE status = 'complete');

DROP VIEW prediction_full;
CREATE VIEW prediction_full AS
SELECT c.campaign_id, c.mu_d, c.hpga_g, c.k, p.motion_id,
       p.peak_disp_m, p.acc_at_peak_ms2, p.residual_disp_m, p.slide_time_s
FROM prediction p JOIN prediction_cell c USING (cell_id)
WHERE c.campaign_id IN (SELECT campaign_id FROM campaign WHERE status = 'complete');

DROP VIEW cell_prediction;
CREATE VIEW cell_prediction AS
SELECT c.campaign_id,
       c.mu_d,
       c.hpga_g,
       c.k,
       e.threshold_in,
       c.n,
       c.mean_peak_disp_m / 0.0254       AS mean_peak_disp_in,
       c.mean_acc_at_peak_ms2 / 9.80665  AS mean_acc_at_peak_g,
       CAST(e.n_exceed AS REAL) / c.n    AS p_exceed
FROM prediction_cell c
JOIN prediction_exceed e USING (cell_id)
WHERE c.campaign_id IN (SELECT campaign_id FROM campaign WHERE status = 'complete');
