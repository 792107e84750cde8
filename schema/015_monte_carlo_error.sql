-- 015: every model cell carries its Monte-Carlo error. prediction_cell keeps
-- the sample standard deviation of its motions' peaks (n - 1; NULL, not
-- known, for one motion), found again here for the campaigns stored before, from their
-- solutions; cell_prediction gives the standard error of the mean peak
-- (sd / sqrt n, in inches) and the binomial one of each exceedance
-- probability, sqrt(p (1 - p) / n).
ALTER TABLE prediction_cell ADD COLUMN sd_peak_disp_m REAL;
UPDATE prediction_cell SET sd_peak_disp_m = (
    SELECT CASE WHEN count(*) > 1
                THEN sqrt(sum((p.peak_disp_m - prediction_cell.mean_peak_disp_m) *
                              (p.peak_disp_m - prediction_cell.mean_peak_disp_m)) / (count(*) - 1))
                END
    FROM prediction p WHERE p.cell_id = prediction_cell.cell_id);

DROP VIEW cell_prediction;
CREATE VIEW cell_prediction AS
SELECT c.campaign_id,
       c.mu_d,
       c.hpga_g,
       c.k,
       e.threshold_in,
       c.n,
       c.mean_peak_disp_m / 0.0254                AS mean_peak_disp_in,
       c.mean_acc_at_peak_ms2 / 9.80665           AS mean_acc_at_peak_g,
       CAST(e.n_exceed AS REAL) / c.n             AS p_exceed,
       c.sd_peak_disp_m / sqrt(c.n) / 0.0254      AS se_mean_peak_disp_in,
       sqrt((CAST(e.n_exceed AS REAL) / c.n) * (1.0 - CAST(e.n_exceed AS REAL) / c.n) / c.n)
                                                  AS se_p
FROM prediction_cell c
JOIN prediction_exceed e USING (cell_id)
WHERE c.campaign_id IN (SELECT campaign_id FROM campaign WHERE status = 'complete');
