-- 006: where a replayed run came from: the run it replays, that run's store
-- (its identity) and the SHA-256 of the file it was replayed from.
ALTER TABLE run ADD COLUMN source_run_id INTEGER;
ALTER TABLE run ADD COLUMN source_store TEXT;
ALTER TABLE run ADD COLUMN source_sha256 TEXT;
