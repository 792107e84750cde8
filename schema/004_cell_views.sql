-- 004: cell_experiment, the one place runs are binned into HPGA/k cells,
-- computed in one pass over the runs.
--
-- 003 joined every run with every threshold and grouped the product (runs x
-- thresholds rows through SQLite's sorter: 0.15 s for 10,000 runs). Here
-- each run counts the thresholds it slides beyond (`beyond`, against the
-- thresholds ranked j = 1, 2, ... in ascending order), the runs are grouped
-- once by cell and that count, and a cell's runs beyond threshold j are
-- those with beyond >= j. The same rows and counts as 003's view; the means
-- are the same sums taken in another order.
DROP VIEW cell_compare;
DROP VIEW cell_experiment;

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

-- as in 003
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
