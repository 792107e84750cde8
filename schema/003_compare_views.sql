-- 003: experiment against model, per HPGA/k cell.
--
-- Runs are binned by their target HPGA and k (the achieved values stand
-- beside); a run counts when it is complete or aborted and its reduction has
-- a peak. Thresholds are the report's eight and those of any campaign.
CREATE VIEW threshold_set AS
SELECT column1 AS threshold_in
FROM (VALUES (0.1), (0.2), (0.5), (0.75), (1.0), (2.0), (2.5), (3.0))
UNION
SELECT threshold_in FROM campaign_threshold;

CREATE VIEW run_result AS
SELECT r.run_id, r.record_name, r.target_hpga_g, r.target_k, r.rep, r.status,
       d.hpga_ms2 / 9.80665        AS hpga_g,
       d.k                         AS k,
       d.peak_disp_m / 0.0254      AS peak_disp_in,
       d.acc_at_peak_ms2 / 9.80665 AS acc_at_peak_g,
       d.mu_d_identified,
       d.flags
FROM run r JOIN reduction d USING (run_id)
WHERE r.status IN ('complete', 'aborted') AND d.peak_disp_m IS NOT NULL
  AND r.target_hpga_g IS NOT NULL AND r.target_k IS NOT NULL;

CREATE VIEW cell_experiment AS
SELECT x.target_hpga_g                                  AS hpga_g,
       x.target_k                                       AS k,
       t.threshold_in,
       count(*)                                         AS n_runs,
       avg(x.peak_disp_in)                              AS mean_peak_disp_in,
       avg(x.acc_at_peak_g)                             AS mean_acc_at_peak_g,
       avg(x.peak_disp_in > t.threshold_in)             AS p_exceed,
       sum(x.peak_disp_in > t.threshold_in)             AS n_exceed,
       avg(x.hpga_g)                                    AS mean_hpga_achieved_g,
       avg(x.k)                                         AS mean_k_achieved,
       sum(x.flags != '')                               AS n_flagged
FROM run_result x, threshold_set t
GROUP BY x.target_hpga_g, x.target_k, t.threshold_in;

-- one row per campaign x mu_d x HPGA x k x threshold where runs exist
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
