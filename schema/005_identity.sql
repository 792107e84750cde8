-- 005: the store says what it is. PRAGMA application_id marks the file as a
-- shakelab store ('SKLB'), so another application's database is told apart;
-- store_identity names this store among others (its run files carry the
-- name, so two stores never take each other's files).
PRAGMA application_id = 1397443650;

CREATE TABLE store_identity (
    uuid TEXT NOT NULL CHECK (length(uuid) = 32 AND uuid NOT GLOB '*[^0-9a-f]*')
) STRICT;
INSERT INTO store_identity VALUES (lower(hex(randomblob(16))));
CREATE TRIGGER store_identity_one BEFORE INSERT ON store_identity
WHEN (SELECT count(*) FROM store_identity) > 0
BEGIN SELECT RAISE(ABORT, 'a store has one identity'); END;
