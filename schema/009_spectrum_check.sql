-- 009: the achieved table motion against the input it was driven with.
--
-- The 5 %-damped pseudo-acceleration spectrum of the run's table_h channel
-- over 0.1-2 s, divided period by period by that of the run's input motion
-- scaled to the target HPGA: their mean, smallest and largest ratio, and
-- which input was compared (the sim driver's motion, or the stored motion
-- named as the run's record). NULL where the run's input is not known; the
-- flag spectrum_off_target where a ratio is beyond +-20 %.
ALTER TABLE reduction ADD COLUMN spectrum_input TEXT;
ALTER TABLE reduction ADD COLUMN spectrum_ratio_mean REAL;
ALTER TABLE reduction ADD COLUMN spectrum_ratio_min REAL;
ALTER TABLE reduction ADD COLUMN spectrum_ratio_max REAL;
