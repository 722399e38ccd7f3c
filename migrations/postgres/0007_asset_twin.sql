-- The twin of each asset (issue 18, item 4).
-- Versions of the machine description an asset is simulated with: version 1
-- is the machine file as the asset named it; a calibration adds a version
-- with its estimates written in, valid for the duty cycles from the earliest
-- one it was fitted on (valid_from_s, epoch s; NULL: from the start); a
-- change of the asset's machine or of its file adds a file version valid
-- from the start. A duty cycle is simulated with the highest version valid
-- at its start. Versions are never changed or deleted (but with the asset).
CREATE TABLE asset_machine_versions (
    asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
    version BIGINT NOT NULL,
    origin TEXT NOT NULL CHECK (origin IN ('file', 'calibration')),
    machine TEXT NOT NULL,
    calibration_id TEXT,
    valid_from_s DOUBLE PRECISION,
    format TEXT NOT NULL,
    text TEXT NOT NULL,
    text_sha256 TEXT NOT NULL,
    created_ms BIGINT NOT NULL,
    PRIMARY KEY (asset_id, version)
);
-- The version a run was simulated with (NULL: before versions were kept).
ALTER TABLE runs ADD COLUMN machine_version BIGINT;
-- Calibration jobs: queued -> running -> done | failed, claimed under a lease
-- like runs. `duty_cycle_ids` and `parameters` are JSON arrays (no
-- parameters: every one the machine lists); `report` is the JSON result.
CREATE TABLE calibrations (
    id TEXT PRIMARY KEY,
    tenant_id TEXT NOT NULL REFERENCES tenants(id) ON DELETE CASCADE,
    asset_id TEXT NOT NULL REFERENCES assets(id) ON DELETE CASCADE,
    status TEXT NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed')),
    trigger TEXT NOT NULL CHECK (trigger IN ('request', 'fit_degraded')),
    duty_cycle_ids TEXT NOT NULL,
    parameters TEXT NOT NULL,
    max_iterations BIGINT NOT NULL,
    base_version BIGINT,
    result_version BIGINT,
    progress DOUBLE PRECISION NOT NULL,
    reason TEXT,
    report TEXT,
    attempts BIGINT NOT NULL,
    claimed_by TEXT,
    lease_expires_ms BIGINT,
    created_ms BIGINT NOT NULL,
    started_ms BIGINT,
    finished_ms BIGINT
);
CREATE INDEX calibrations_status ON calibrations (status, created_ms);
CREATE INDEX calibrations_asset ON calibrations (asset_id, created_ms);
-- At most one calibration of an asset waiting or running at a time.
CREATE UNIQUE INDEX calibrations_one_open ON calibrations (asset_id) WHERE status IN ('queued', 'running');
-- Automatic recalibration of an asset: when a run's worst sensor misfit
-- (RMS over the channel's noise) exceeds fit_ratio, a calibration over the
-- asset's latest `duty_cycles` duty cycles is queued. No row: off.
CREATE TABLE recalibration_policies (
    asset_id TEXT PRIMARY KEY REFERENCES assets(id) ON DELETE CASCADE,
    fit_ratio DOUBLE PRECISION NOT NULL,
    duty_cycles BIGINT NOT NULL,
    parameters TEXT NOT NULL
);
