-- 013: runs linked to their plan. A run recorded for a planned run keeps
-- its plan_run_id; a planned run may have several attempts. The accepted
-- one is the latest attempt that counts (run_count: complete, not
-- excluded, no flag that makes its measurement doubtful); plan_run_status
-- gives each planned run its attempts, the accepted run and the latest
-- attempt's flags and reason not to count.
ALTER TABLE run ADD COLUMN plan_run_id INTEGER REFERENCES plan_run(plan_run_id);
CREATE INDEX run_plan_run ON run (plan_run_id);

CREATE VIEW plan_run_status AS
SELECT p.plan_run_id, p.plan_id, p.idx, p.record, p.hpga_g, p.k, p.rep,
       (SELECT count(*) FROM run r WHERE r.plan_run_id = p.plan_run_id) AS attempts,
       (SELECT max(c.run_id) FROM run_count c JOIN run r USING (run_id)
         WHERE r.plan_run_id = p.plan_run_id AND c.hard_reason IS NULL
           AND c.flag_reason IS NULL) AS accepted_run_id,
       (SELECT max(r.run_id) FROM run r WHERE r.plan_run_id = p.plan_run_id) AS last_run_id
FROM plan_run p;
