-- 010: when a run's frames were taken, and what started it.
--
-- first_frame_utc: the UTC of the file's first frame (ISO 8601 to the
-- millisecond), and clock_source, how it was read (CLOCK_REALTIME as each
-- block arrived, each frame dated back by its place in the buffer). trigger:
-- the start condition ('manual', 'table_h>0.02g', 'dio:2/0'); for a
-- triggered run, trigger_frame (the trigger's frame in the file: the frames
-- kept before it), pre_trigger_s (the pre-trigger length asked for) and
-- trigger_utc. NULL in runs recorded before.
ALTER TABLE run ADD COLUMN first_frame_utc TEXT;
ALTER TABLE run ADD COLUMN clock_source TEXT;
ALTER TABLE run ADD COLUMN trigger TEXT;
ALTER TABLE run ADD COLUMN trigger_frame INTEGER CHECK (trigger_frame IS NULL OR trigger_frame >= 0);
ALTER TABLE run ADD COLUMN pre_trigger_s REAL CHECK (pre_trigger_s IS NULL OR pre_trigger_s >= 0);
ALTER TABLE run ADD COLUMN trigger_utc TEXT;
