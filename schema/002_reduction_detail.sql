-- 002: what a reduction also reports: the deviations from the run's targets,
-- the number of samples behind mu_d, and the pre-event window it used.
ALTER TABLE reduction ADD COLUMN hpga_deviation REAL;  -- (HPGA - target) / target
ALTER TABLE reduction ADD COLUMN k_deviation REAL;     -- k - target k
ALTER TABLE reduction ADD COLUMN mu_d_samples INTEGER;
ALTER TABLE reduction ADD COLUMN pre_event_s REAL;
