-- The Rerun recording (.rrd) of a run, in chunks of at most 1 MiB, so any
-- replica on the same database can serve it.
CREATE TABLE run_recordings (
    run_id TEXT NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
    chunk BIGINT NOT NULL,
    data BYTEA NOT NULL,
    PRIMARY KEY (run_id, chunk)
);
