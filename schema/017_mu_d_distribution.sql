-- 017: mu_d as a distribution. A campaign may solve each motion at its own
-- mu_d, drawn (seeded) from the distribution kept with it as JSON
-- (mu_d_dist: its source, friction or identified; normal or empirical; its
-- centre, spread and how they were found; the seed); each motion's draw is
-- kept in campaign_mu_d. NULL and none: every motion at the grid's mu_d.
-- Every cell now keeps the 5 and 95 % quantiles of its motions' peaks (type
-- 7, numpy's default): the model's band, over the motions and (with a
-- distribution) their mu_d draws; NULL for campaigns stored before.
ALTER TABLE campaign ADD COLUMN mu_d_dist TEXT CHECK (mu_d_dist IS NULL OR json_valid(mu_d_dist));

CREATE TABLE campaign_mu_d (
    campaign_id INTEGER NOT NULL REFERENCES campaign(campaign_id) ON DELETE CASCADE,
    motion_id   INTEGER NOT NULL REFERENCES motion(motion_id),
    mu_d        REAL NOT NULL CHECK (mu_d >= 0),
    PRIMARY KEY (campaign_id, motion_id)
) STRICT, WITHOUT ROWID;

ALTER TABLE prediction_cell ADD COLUMN p05_peak_disp_m REAL;
ALTER TABLE prediction_cell ADD COLUMN p95_peak_disp_m REAL;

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
                                                  AS se_p,
       c.p05_peak_disp_m / 0.0254                 AS p05_peak_disp_in,
       c.p95_peak_disp_m / 0.0254                 AS p95_peak_disp_in
FROM prediction_cell c
JOIN prediction_exceed e USING (cell_id)
WHERE c.campaign_id IN (SELECT campaign_id FROM campaign WHERE status = 'complete');
