-- Several service replicas on one database.
-- A running run is leased: `claimed_by` names the worker (process) that
-- claimed it and `lease_expires_ms` when its claim ends unless renewed; a run
-- whose lease has expired is queued again for any worker to take.
ALTER TABLE runs ADD COLUMN claimed_by TEXT;
ALTER TABLE runs ADD COLUMN lease_expires_ms BIGINT;
CREATE INDEX runs_lease ON runs (status, lease_expires_ms);

-- One row per asset whose fatigue has been counted. A counting transaction
-- upserts its asset's row first and so holds that row's lock until it
-- commits: two replicas never count one asset's residue concurrently.
CREATE TABLE fatigue_counters (
    asset_id TEXT PRIMARY KEY REFERENCES assets(id) ON DELETE CASCADE,
    counted_by TEXT NOT NULL,
    last_run_id TEXT NOT NULL,
    counted_ms BIGINT NOT NULL
);
