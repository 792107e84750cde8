-- 016: the model at each run's achieved input (lab/runmodel.h): the exact
-- solver driven by the run's own table channels, their pre-event offsets
-- taken off as the reduction takes them (kept here, SI), the vertical as
-- measured or none (no table_v), at the surface's friction-test mu_d and at
-- the run's identified mu_d, both breaking away at the friction tests' mu_s.
-- Written with the reduction, replaced with it. A row holds the mu_s and
-- mu_d it was solved at: after the friction tests change, the friction rows
-- are of the old estimate until the runs are reduced again (shakelab says
-- so where it shows them).
CREATE TABLE run_model (
    run_id          INTEGER NOT NULL REFERENCES run(run_id) ON DELETE CASCADE,
    mu_source       TEXT NOT NULL CHECK (mu_source IN ('friction', 'identified')),
    mu_s            REAL NOT NULL,
    mu_d            REAL NOT NULL CHECK (mu_d >= 0),
    vertical        TEXT NOT NULL CHECK (vertical IN ('measured', 'none')),
    offset_h_ms2    REAL NOT NULL,
    offset_v_ms2    REAL,
    peak_disp_m     REAL NOT NULL CHECK (peak_disp_m >= 0),
    acc_at_peak_ms2 REAL NOT NULL,
    residual_disp_m REAL NOT NULL,
    slide_time_s    REAL NOT NULL CHECK (slide_time_s >= 0),
    PRIMARY KEY (run_id, mu_source),
    CHECK (mu_s >= mu_d),
    CHECK ((vertical = 'none') = (offset_v_ms2 IS NULL))
) STRICT;

-- each run measured against the model at its own input, in report units,
-- with the ratio measured / model (NULL where the model slid less than
-- 0.01 in, ten of the LVDT counts a lab reads: no ratio of noise);
-- counts as run_count has it
CREATE VIEW run_compare AS
SELECT c.run_id, c.record_name, c.target_hpga_g, c.target_k, c.surface,
       c.hpga_g, c.k, c.peak_disp_in, c.acc_at_peak_g, c.residual_disp_in, c.mu_d_identified,
       f.mu_d                                      AS mu_d_friction,
       f.peak_disp_m / 0.0254                      AS model_peak_disp_in_friction,
       f.acc_at_peak_ms2 / 9.80665                 AS model_acc_at_peak_g_friction,
       f.residual_disp_m / 0.0254                  AS model_residual_disp_in_friction,
       i.peak_disp_m / 0.0254                      AS model_peak_disp_in_identified,
       i.acc_at_peak_ms2 / 9.80665                 AS model_acc_at_peak_g_identified,
       i.residual_disp_m / 0.0254                  AS model_residual_disp_in_identified,
       CASE WHEN f.peak_disp_m >= 0.000254 THEN c.peak_disp_in / (f.peak_disp_m / 0.0254) END
                                                   AS ratio_friction,
       CASE WHEN i.peak_disp_m >= 0.000254 THEN c.peak_disp_in / (i.peak_disp_m / 0.0254) END
                                                   AS ratio_identified,
       coalesce(f.vertical, i.vertical)            AS vertical,
       c.hard_reason, c.flag_reason
FROM run_count c
LEFT JOIN run_model f ON f.run_id = c.run_id AND f.mu_source = 'friction'
LEFT JOIN run_model i ON i.run_id = c.run_id AND i.mu_source = 'identified'
WHERE c.peak_disp_in IS NOT NULL;
